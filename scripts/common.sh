# Shared by scripts/build, scripts/test and scripts/demo (sourced, not run).
#   REPO_ROOT  the checkout (= the catkin package)
#   WS         the catkin workspace, outside the source tree:
#              $UAV_RELAY_WS if set, else ~/.cache/uav_relay_planner/ws-<name>-<hash of REPO_ROOT>
#              (one workspace per checkout, so two checkouts never share a build)
#   PKG        the package name

REPO_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)
PKG=uav_relay_planner

if [[ -n "${UAV_RELAY_WS:-}" ]]; then
  WS=$UAV_RELAY_WS
else
  _cache=${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}
  _hash=$(printf '%s' "$REPO_ROOT" | cksum | cut -d' ' -f1)
  WS="$_cache/uav_relay_planner/ws-$(basename "$REPO_ROOT")-$_hash"
  unset _cache _hash
fi
WS=$(realpath -m "$WS")
case "$WS/" in
  "$REPO_ROOT/"*)
    echo "error: workspace $WS is inside the source tree $REPO_ROOT; set UAV_RELAY_WS elsewhere" >&2
    exit 2
    ;;
esac
mkdir -p "$WS"

# Debian's ROS is under /usr; a pyenv/venv python3 on PATH lacks catkin_pkg.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
# Every ROS node here talks over loopback: naming it localhost spares the tests and the demo a
# dependency on the machine's hostname resolving (a fresh chroot's "vm" did not: rostests failed
# with "Unable to contact my own server").
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
JOBS=${UAV_RELAY_JOBS:-2}
DEVEL_BIN="$WS/devel/lib/$PKG"
