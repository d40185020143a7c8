#!/usr/bin/env python3
"""Fig. 5-6 of scripts/figures: an eve known only up to a disk (issue 13).

Reads the runs made by scripts/figures: robust_nominal/ (the joint plan for the eve at its
estimate), robust_r<R>/ (the robust joint plan for radius R) and <plan>.eval_r<r>.txt (relay_plan
--evaluate of each plan at radius r). Writes fig5_guarantee_vs_r.png, fig5.csv and
fig6_robust_trajectories.png.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib.pyplot as plt
import yaml


def evaluation(path):
    """The numbers of one relay_plan --evaluate report."""
    with open(path) as f:
        text = f.read()
    num = r"(-?[0-9.]+(?:e[-+]?[0-9]+)?)"
    out = {
        "nominal": float(re.search(r"nominal secrecy rate: " + num, text).group(1)),
        "guaranteed": float(re.search(r"guaranteed secrecy rate: " + num, text).group(1)),
        "fixed": float(re.search(r"fixed-position worst case: " + num, text).group(1)),
        "p5": float(re.search(r"p5 " + num, text).group(1)),
        "feasible": "feasible: yes" in text,
    }
    return out


def positions(run_dir):
    with open(os.path.join(run_dir, "plan.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return [float(r["x_m"]) for r in rows], [float(r["y_m"]) for r in rows]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", required=True)
    p.add_argument("--config", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--r-list", required=True, help='radii of the robust plans, e.g. "0 100 200"')
    args = p.parse_args()
    with open(args.config) as f:
        scenario = yaml.safe_load(f)
    eve = scenario["eves"][0]["position"]
    radii = [int(r) for r in args.r_list.split()]
    grid = list(range(0, 301, 25))
    nominal = {r: evaluation(os.path.join(args.runs, f"robust_nominal.eval_r{r}.txt")) for r in grid}
    robust = {q: evaluation(os.path.join(args.runs, f"robust_r{q}.eval_r{q}.txt")) for q in radii}
    times = {}
    for name in ["robust_nominal"] + [f"robust_r{q}" for q in radii]:
        with open(os.path.join(args.runs, name, "summary.json")) as f:
            times[name] = json.load(f)["solve_time_s"]

    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "fig5.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["plan", "planned_for_r_m", "evaluated_at_r_m", "nominal_bps_hz", "guaranteed_bps_hz",
                    "fixed_worst_bps_hz", "monte_carlo_p5_bps_hz", "feasible", "solve_time_s"])
        for r in grid:
            e = nominal[r]
            w.writerow(["nominal", 0, r, e["nominal"], e["guaranteed"], e["fixed"], e["p5"], int(e["feasible"]),
                        times["robust_nominal"]])
        for q in radii:
            e = robust[q]
            w.writerow(["robust", q, q, e["nominal"], e["guaranteed"], e["fixed"], e["p5"], int(e["feasible"]),
                        times[f"robust_r{q}"]])

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(grid, [nominal[r]["guaranteed"] for r in grid], "o-", color="tab:red", label="nominal plan: guaranteed")
    ax.plot(grid, [nominal[r]["fixed"] for r in grid], ":", color="tab:red", label="nominal plan: eve held still (worst)")
    ax.plot(radii, [robust[q]["guaranteed"] for q in radii], "s-", color="tab:blue", label="robust plan for r: guaranteed")
    ax.plot(radii, [robust[q]["fixed"] for q in radii], ":", color="tab:blue", label="robust plan: eve held still (worst)")
    ax.set_xlabel("eve uncertainty radius r [m]")
    ax.set_ylabel("average secrecy rate [bps/Hz]")
    ax.set_title("Guaranteed secrecy rate vs r (joint, T = 90 s, N = 180)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "fig5_guarantee_vs_r.png"), dpi=150)

    fig, ax = plt.subplots(figsize=(7.2, 4.6))
    alice, bob = scenario["alice"], scenario["bob"]
    ax.plot(*positions(os.path.join(args.runs, "robust_nominal")), "-", color="tab:red", lw=1.5, label="nominal plan")
    styles = {100: ("tab:blue", "--"), 200: ("tab:green", "-.")}
    for q, (color, ls) in styles.items():
        if q not in radii:
            continue
        ax.plot(*positions(os.path.join(args.runs, f"robust_r{q}")), ls, color=color, lw=1.5,
                label=f"robust plan, r = {q} m")
        t = [2 * math.pi * i / 200 for i in range(201)]
        ax.plot([eve[0] + q * math.cos(a) for a in t], [eve[1] + q * math.sin(a) for a in t], ":", color=color, lw=1)
    ax.plot(alice[0], alice[1], "k^", ms=9, label="Alice")
    ax.plot(bob[0], bob[1], "ks", ms=8, label="Bob")
    ax.plot(eve[0], eve[1], "rx", ms=9, mew=2, label="eve estimate (disks dotted)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("Trajectories for an eve known up to a disk")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "fig6_robust_trajectories.png"), dpi=150)

    print("Fig. 5: guaranteed avg secrecy rate (bps/Hz); nominal plan at r | robust plan for r [solve s]")
    for q in radii:
        print(f"  r = {q:3d} m: nominal {nominal[q]['guaranteed']:.4f} | robust {robust[q]['guaranteed']:.4f} "
              f"[{times[f'robust_r{q}']:.1f} s]  (fixed worst: {nominal[q]['fixed']:.4f} | {robust[q]['fixed']:.4f})")
    for name in ("fig5_guarantee_vs_r.png", "fig5.csv", "fig6_robust_trajectories.png"):
        print("wrote", os.path.join(args.out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
