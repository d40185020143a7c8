#!/usr/bin/env bash
# Issue 14's adversarial checks of relay_plan, kept for the next round (not part of CI; the
# fast ones are gtests in test/cli/). Prints one PASS/FAIL line per check; exits 1 if any failed.
#
#   bash test/adversarial/cli_round2.sh [ROUNDS]     (ROUNDS of the output-set race, default 5)
#
# 1. output-set race: two runs (N = 200 and N = 400) into one --out at once, ROUNDS times; after
#    each round plan.csv's row count must match summary.json's N, and no iterates.csv may be left
#    from an earlier --save-iterates run.
# 2. SIGINT at random moments (0.1 .. 3 s) of an N = 3200 solve over a converged plan: exit 130 and
#    the converged files byte-identical.
# 3. huge finite numbers through --set: exit 2 naming the field, never 3.
set -uo pipefail
set -m  # job control: background runs get their own process group and keep SIGINT (not ignored)
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)
ws=$(bash "$repo/scripts/build" 2>/dev/null | tail -n 1)
rp="$ws/devel/lib/uav_relay_planner/relay_plan"
cfg="$repo/config/paper.yaml"
rounds=${1:-5}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/urp_adversarial.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
failed=0
check() { if [[ "$2" == ok ]]; then echo "PASS $1"; else echo "FAIL $1: $2"; failed=1; fi; }

# 1. output-set race
out="$tmp/race"
"$rp" --config "$cfg" --quiet --save-iterates --out "$out" >/dev/null 2>&1
for ((i = 0; i < rounds; i++)); do
  "$rp" --config "$cfg" --quiet --out "$out" >/dev/null 2>&1 &
  a=$!
  "$rp" --config "$cfg" --quiet --set slot_s=0.25 --out "$out" >/dev/null 2>&1 &
  b=$!
  wait $a; wait $b
  rows=$(($(wc -l <"$out/plan.csv") - 1))
  n=$(sed -n 's/^  "N": \([0-9]*\),$/\1/p' "$out/summary.json")
  [[ "$rows" == "$n" ]] || { check "race round $i" "plan.csv has $rows rows, summary.json N = $n"; continue; }
  [[ ! -e "$out/iterates.csv" ]] || { check "race round $i" "stale iterates.csv"; continue; }
  check "race round $i (N = $n)" ok
done

# 2. SIGINT over a converged plan
out="$tmp/sigint"
"$rp" --config "$cfg" --quiet --out "$out" >/dev/null 2>&1
sum_before=$(cat "$out"/* | md5sum)
for delay in 0.1 0.7 1.5 3; do
  "$rp" --config "$cfg" --quiet --set slot_s=0.03125 --out "$out" >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -INT $pid
  wait $pid
  rc=$?
  [[ $rc == 130 ]] || { check "SIGINT after $delay s" "exit $rc"; continue; }
  [[ "$(cat "$out"/* | md5sum)" == "$sum_before" ]] || { check "SIGINT after $delay s" "outputs changed"; continue; }
  check "SIGINT after $delay s" ok
done

# 3. huge finite numbers
for set in 'alice=[1e200,0,0]' 'eves=[[0,1e300,0]]' 'altitude_m=1e-300' 'horizon_s=1e300' 'max_speed_mps=1e300' \
           'clearance_m=1e300' 'no_fly_zones=[{center: [0, 1e200], radius_m: 1}]' 'start=[1e300,0]'; do
  err=$("$rp" --config "$cfg" --quiet --set start=null --set end=null --set "$set" 2>&1 >/dev/null)
  rc=$?
  key=${set%%=*}
  if [[ $rc == 2 && "$err" == *"--set $key"* ]]; then check "--set $set" ok; else check "--set $set" "exit $rc: $err"; fi
done
exit $failed
