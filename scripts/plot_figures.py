#!/usr/bin/python3
"""Plot the paper's Fig. 1-3 from relay_plan runs (called by scripts/figures).

--runs DIR holds what scripts/figures ran:
  DIR/fig1/{iterates,history,summary}   relay_plan --mode trajectory --save-iterates (paper.yaml)
  DIR/T<T>_<mode>/summary.json          the Fig. 3 sweep (paper_free.yaml, --set horizon_s=T)
  DIR/runs.tsv                          name, exit status, wall time in s
Writes to --out: fig1_trajectory.png, fig1_iterates.csv, fig2_convergence.png, fig2_history.csv,
fig3_rate_vs_T.png, fig3.csv.

Uses only Debian's python3-matplotlib and python3-yaml (Agg backend, no display needed).
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
import yaml  # noqa: E402

MODE_STYLE = {  # label, colour, marker
    "ao": ("AO (proposed, Algorithm 2)", "tab:blue", "o"),
    "static": ("static relay (best hover point)", "tab:orange", "s"),
    "ferry": ("data ferrying", "tab:green", "^"),
    "joint": ("joint NLP from the AO plan (ours)", "tab:red", "D"),
}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def load_scenario(path):
    with open(path) as f:
        s = yaml.safe_load(f)
    return s


def fig1(runs, scenario, out):
    rows = read_csv(os.path.join(runs, "fig1", "iterates.csv"))
    iterates = {}  # iterate -> dict(stage, inner, xs, ys)
    for r in rows:
        k = int(r["iterate"])
        it = iterates.setdefault(k, {"stage": r["stage"], "inner": int(r["inner"]), "pts": []})
        it["pts"].append((int(r["n"]), float(r["x_m"]), float(r["y_m"])))
    for it in iterates.values():
        it["pts"].sort()
    start = scenario.get("start")
    end = scenario.get("end")

    def path(it):
        xs = [p[1] for p in it["pts"]]
        ys = [p[2] for p in it["pts"]]
        if start is not None:  # the fixed start/end are q[0] and q[N+1], not slot positions
            xs.insert(0, start[0]); ys.insert(0, start[1])
        if end is not None:
            xs.append(end[0]); ys.append(end[1])
        return xs, ys

    # SCP iterates (stage "trajectory"), numbered 1, 2, ... in order; a "restore" row (the initial
    # trajectory with the relay power scaled down) has the initial trajectory and is not drawn.
    scp = [iterates[k] for k in sorted(iterates) if iterates[k]["stage"] == "trajectory"]
    initial = iterates[min(iterates)]
    last = len(scp)
    wanted = [k for k in (1, 2, 3, 5) if k < last] + ([last] if last else [])

    fig, ax = plt.subplots(figsize=(9.0, 4.6))
    xs, ys = path(initial)
    ax.plot(xs, ys, "--", color="0.45", lw=1.6, label="initial (straight line)")
    cmap = plt.get_cmap("viridis")
    for i, k in enumerate(wanted):
        xs, ys = path(scp[k - 1])
        c = cmap(0.15 + 0.75 * i / max(1, len(wanted) - 1))
        lab = f"iteration {k}" + (" (final)" if k == last else "")
        ax.plot(xs, ys, "-", color=c, lw=2.2 if k == last else 1.4, label=lab)

    a, b = scenario["alice"], scenario["bob"]
    ms = 11
    ax.plot(a[0], a[1], "^", color="tab:green", ms=ms, mec="k", ls="none", label="Alice")
    for j, e in enumerate(scenario["eves"]):
        ax.plot(e[0], e[1], "D", color="tab:red", ms=ms - 2, mec="k", ls="none",
                label="Eve" if j == 0 else None)
    ax.plot(b[0], b[1], "*", color="tab:blue", ms=ms + 5, mec="k", ls="none", label="Bob")
    if start is not None:
        ax.plot(start[0], start[1], "s", color="w", mec="k", mew=1.5, ms=ms - 1, ls="none",
                label="initial location")
    if end is not None:
        ax.plot(end[0], end[1], "o", color="w", mec="k", mew=1.5, ms=ms - 1, ls="none",
                label="final location")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    T = scenario["horizon_s"]
    ax.set_title(f"Fig. 1: UAV trajectory evolution of the SCP (Algorithm 1), T = {T:g} s,\n"
                 f"equal power, slot {scenario['slot_s']:g} s, H = {scenario['altitude_m']:g} m")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig1_trajectory.png"), dpi=150)
    plt.close(fig)
    shutil.copyfile(os.path.join(runs, "fig1", "iterates.csv"), os.path.join(out, "fig1_iterates.csv"))
    return wanted, last


def fig2(runs, out):
    hist = read_csv(os.path.join(runs, "fig1", "history.csv"))
    init = hist[0]
    pts = []  # (iteration, rate, stage)
    k = 0
    for r in hist[1:]:
        if r["stage"] == "trajectory":
            k += 1
        if r["feasible"] != "1":
            continue
        pts.append((k if r["stage"] == "trajectory" else 0, float(r["avg_secrecy_rate_bps_hz"]), r["stage"]))
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    scp = [(i, v) for i, v, s in pts if s == "trajectory"]
    ax.plot([p[0] for p in scp], [p[1] for p in scp], "o-", color="tab:blue", ms=5,
            label="SCP iterate (feasible)")
    other = [(i, v, s) for i, v, s in pts if s != "trajectory"]
    for i, v, s in other:
        ax.plot(i, v, "s", color="tab:orange", ms=7, ls="none", label=f"{s} (initial trajectory)")
    if scp:
        ax.axhline(scp[-1][1], color="0.5", ls=":", lw=1)
        ax.annotate(f"{scp[0][1]:.3f}", (scp[0][0], scp[0][1]), textcoords="offset points",
                    xytext=(8, -4), fontsize=9)
        ax.annotate(f"{scp[-1][1]:.3f} bps/Hz after {scp[-1][0]} iterations", (scp[-1][0], scp[-1][1]),
                    textcoords="offset points", xytext=(-10, -16), ha="right", fontsize=9)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("SCP iteration")
    ax.set_ylabel("average secrecy rate (bps/Hz)")
    ax.grid(True, alpha=0.3)
    ax.set_title("Fig. 2: convergence of the SCP (Algorithm 1), equal power, T = 100 s")
    note = (f"initial straight line (iteration 0) not shown: {float(init['avg_secrecy_rate_bps_hz']):.3f} bps/Hz, "
            f"{'feasible' if init['feasible'] == '1' else 'infeasible'} (max violation {float(init['max_violation']):.2g})")
    ax.text(0.99, 0.04, note, transform=ax.transAxes, ha="right", va="bottom", fontsize=8, color="0.3")
    ax.legend(loc="center right", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig2_convergence.png"), dpi=150)
    plt.close(fig)
    shutil.copyfile(os.path.join(runs, "fig1", "history.csv"), os.path.join(out, "fig2_history.csv"))
    return init, scp


def fig3(runs, scenario, out, t_list, modes, slot_s):
    table = []
    for T in t_list:
        for m in modes:
            name = f"T{T:g}_{m}"
            with open(os.path.join(runs, name, "summary.json")) as f:
                s = json.load(f)
            rate = s.get("avg_secrecy_rate_bps_hz")
            table.append({"T_s": T, "mode": m,
                          "avg_secrecy_rate_bps_hz": rate if rate is not None else float("nan"),
                          "feasible": 1 if s.get("feasible") else 0,
                          "status": s.get("status", ""),
                          "solve_time_s": s.get("solve_time_s"),
                          "message": s.get("message", "")})
    with open(os.path.join(out, "fig3.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["T_s", "mode", "avg_secrecy_rate_bps_hz", "feasible", "status", "solve_time_s"])
        for r in table:
            w.writerow([f"{r['T_s']:g}", r["mode"], repr(float(r["avg_secrecy_rate_bps_hz"])),
                        r["feasible"], r["status"],
                        "" if r["solve_time_s"] is None else repr(float(r["solve_time_s"]))])

    fig, ax = plt.subplots(figsize=(7.4, 4.8))
    for m in modes:
        label, colour, marker = MODE_STYLE.get(m, (m, None, "o"))
        rs = [r for r in table if r["mode"] == m]
        ax.plot([r["T_s"] for r in rs], [r["avg_secrecy_rate_bps_hz"] for r in rs], "-",
                marker=marker, color=colour, label=label)
        bad = [r for r in rs if not r["feasible"]]
        if bad:
            ax.plot([r["T_s"] for r in bad], [r["avg_secrecy_rate_bps_hz"] for r in bad], "x",
                    color="k", ms=10, mew=2, ls="none", label=f"{m}: infeasible")
    a, b, v = scenario["alice"], scenario["bob"], scenario["max_speed_mps"]
    t_trip = math.hypot(b[0] - a[0], b[1] - a[1]) / v
    ax.axvline(t_trip, color="0.5", ls=":", lw=1.2,
               label=f"Alice→Bob flight time |AB|/Vmax = {t_trip:g} s")
    ax.set_xlabel("T (s)")
    ax.set_ylabel("average secrecy rate (bps/Hz)")
    ax.set_xlim(0, max(t_list) * 1.04)
    ax.set_xticks([t for t in range(0, int(max(t_list)) + 1, 20)])
    top = max([r["avg_secrecy_rate_bps_hz"] for r in table if math.isfinite(r["avg_secrecy_rate_bps_hz"])] + [0.1])
    ax.set_ylim(min(0.0, ax.get_ylim()[0]), 1.3 * top)  # head room for the legend
    ax.grid(True, alpha=0.3)
    ax.set_title(f"Fig. 3: average secrecy rate vs T, free endpoints, slot {slot_s:g} s", fontsize=11)
    ax.legend(loc="upper left", fontsize=9, framealpha=0.95)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig3_rate_vs_T.png"), dpi=150)
    plt.close(fig)
    return table


def fig4(runs, scenario, out):
    """The zones, the OMPL initial path (iterate 0), AO around the zones, AO in open airspace."""
    import matplotlib.patches as mpatches

    def positions(rows):
        pts = sorted((int(r["n"]), float(r["x_m"]), float(r["y_m"])) for r in rows)
        return [p[1] for p in pts], [p[2] for p in pts]

    it_rows = read_csv(os.path.join(runs, "fig4_zones", "iterates.csv"))
    first = min(int(r["iterate"]) for r in it_rows)
    initial = positions([r for r in it_rows if int(r["iterate"]) == first])
    zoned = positions(read_csv(os.path.join(runs, "fig4_zones", "plan.csv")))
    open_air = positions(read_csv(os.path.join(runs, "fig4_open", "plan.csv")))
    with open(os.path.join(runs, "fig4_zones", "summary.json")) as f:
        s_zoned = json.load(f)
    with open(os.path.join(runs, "fig4_open", "summary.json")) as f:
        s_open = json.load(f)
    start, end = scenario.get("start"), scenario.get("end")

    def with_ends(xy):
        xs, ys = list(xy[0]), list(xy[1])
        if start is not None:
            xs.insert(0, start[0]); ys.insert(0, start[1])
        if end is not None:
            xs.append(end[0]); ys.append(end[1])
        return xs, ys

    fig, ax = plt.subplots(figsize=(9.5, 5.0))
    clearance = float(scenario.get("clearance_m", 0.0))
    for i, z in enumerate(scenario.get("no_fly_zones", [])):
        lab = "no-fly zone" if i == 0 else None
        if "center" in z:
            c, r = z["center"], float(z["radius_m"])
            ax.add_patch(mpatches.Circle(c, r, color="tab:red", alpha=0.35, label=lab))
            ax.add_patch(mpatches.Circle(c, r + clearance, fill=False, ls=":", color="tab:red"))
        else:
            ax.add_patch(mpatches.Polygon(z["vertices"], closed=True, color="tab:red", alpha=0.35, label=lab))
            # The clearance margin: the polygon inflated by a disc (its support function).
            import math
            vs = z["vertices"]
            ring = []
            for k in range(145):
                a = 2 * math.pi * k / 144
                u = (math.cos(a), math.sin(a))
                v = max(vs, key=lambda p: p[0] * u[0] + p[1] * u[1])
                ring.append((v[0] + clearance * u[0], v[1] + clearance * u[1]))
            ax.plot([p[0] for p in ring], [p[1] for p in ring], ":", color="tab:red", lw=1)
    xs, ys = with_ends(initial)
    ax.plot(xs, ys, "--", color="0.4", lw=1.5, label="OMPL initial path (RRT*, time-parameterised)")
    xs, ys = with_ends(open_air)
    ax.plot(xs, ys, "-", color="tab:blue", lw=1.2, alpha=0.7,
            label=f"AO, open airspace ({s_open['avg_secrecy_rate_bps_hz']:.3f} bps/Hz)")
    xs, ys = with_ends(zoned)
    ax.plot(xs, ys, "-o", color="tab:purple", lw=2.0, ms=2.5,
            label=f"AO with zones ({s_zoned['avg_secrecy_rate_bps_hz']:.3f} bps/Hz)")
    a, b = scenario["alice"], scenario["bob"]
    ax.plot(a[0], a[1], "^", color="tab:green", ms=11, mec="k", ls="none", label="Alice")
    for j, e in enumerate(scenario["eves"]):
        ax.plot(e[0], e[1], "D", color="tab:red", ms=9, mec="k", ls="none", label="Eve" if j == 0 else None)
    ax.plot(b[0], b[1], "*", color="tab:blue", ms=16, mec="k", ls="none", label="Bob")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    ax.set_title(f"Fig. 4: no-fly zones (config/paper_obstacles.yaml), clearance {clearance:g} m, "
                 f"slot {scenario['slot_s']:g} s\nincursion {s_zoned['no_fly_violation_m']:g} m, "
                 f"feasible {s_zoned['feasible']}")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig4_no_fly_zones.png"), dpi=150)
    plt.close(fig)
    with open(os.path.join(out, "fig4_paths.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["path", "n", "x_m", "y_m"])
        for name, (px, py) in (("ompl_initial", initial), ("ao_zones", zoned), ("ao_open", open_air)):
            for n, (x, y) in enumerate(zip(px, py), start=1):
                w.writerow([name, n, repr(x), repr(y)])
    return s_zoned, s_open


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", required=True)
    p.add_argument("--config", required=True, help="Fig. 1 scenario (config/paper.yaml)")
    p.add_argument("--out", required=True)
    p.add_argument("--T-list", required=True, help='e.g. "20 40 60"')
    p.add_argument("--modes", default="ao static ferry")
    p.add_argument("--slot-s", type=float, default=0.5)
    p.add_argument("--zones-config", help="Fig. 4 scenario (config/paper_obstacles.yaml)")
    p.add_argument("--only", default="", help='"4": Fig. 4 alone')
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    scenario = load_scenario(args.config)
    t_list = [float(t) for t in args.T_list.split()]
    modes = args.modes.split()

    if args.zones_config:
        s_zoned, s_open = fig4(args.runs, load_scenario(args.zones_config), args.out)
        print(f"Fig. 4: AO with zones {s_zoned['avg_secrecy_rate_bps_hz']:.4f} bps/Hz "
              f"(incursion {s_zoned['no_fly_violation_m']:g} m, {s_zoned['status']}), "
              f"open airspace {s_open['avg_secrecy_rate_bps_hz']:.4f} bps/Hz")
        print("wrote", os.path.join(args.out, "fig4_no_fly_zones.png"))
    if args.only == "4":
        return 0
    wanted, last = fig1(args.runs, scenario, args.out)
    init, scp = fig2(args.runs, args.out)
    table = fig3(args.runs, scenario, args.out, t_list, modes, args.slot_s)

    print(f"Fig. 1: iterations drawn {wanted} of {last}")
    if scp:
        print(f"Fig. 2: initial {float(init['avg_secrecy_rate_bps_hz']):.4f} bps/Hz "
              f"({'feasible' if init['feasible'] == '1' else 'infeasible'}), iteration 1 {scp[0][1]:.4f}, "
              f"final {scp[-1][1]:.4f} after {scp[-1][0]} SCP iterations")
    print("Fig. 3: avg secrecy rate (bps/Hz) [feasible, status, solve s]")
    print("  T_s  " + "".join(f"{m:>28s}" for m in modes))
    for T in t_list:
        cells = []
        for m in modes:
            r = next(r for r in table if r["T_s"] == T and r["mode"] == m)
            st = "" if r["feasible"] else " INFEASIBLE"
            cells.append(f"{r['avg_secrecy_rate_bps_hz']:.4f} [{r['status']}{st}, {r['solve_time_s'] or 0:.1f}]")
        print(f"  {T:4g} " + "".join(f"{c:>28s}" for c in cells))
    for r in table:
        if r["mode"] == "static" or (r["mode"] == "ferry" and r["avg_secrecy_rate_bps_hz"] == 0):
            print(f"  T={r['T_s']:g} {r['mode']}: {r['message']}")
    for name in ("fig1_trajectory.png", "fig1_iterates.csv", "fig2_convergence.png", "fig2_history.csv",
                 "fig3_rate_vs_T.png", "fig3.csv"):
        print("wrote", os.path.join(args.out, name))


if __name__ == "__main__":
    sys.exit(main())
