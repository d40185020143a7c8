#!/usr/bin/python3
"""Plots of scripts/energy_tradeoff: fig7_pareto (secrecy vs propulsion energy) and
fig8_speed_profiles (speed of each move of the best-rate, budgeted and SEE plans).
Usage: plot_energy_tradeoff.py RUN_DIR OUT_DIR UNCONSTRAINED_ENERGY_J FRACTION..."""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def summary(run, name):
    path = os.path.join(run, name, "summary.json")
    return json.load(open(path)) if os.path.exists(path) else None


def error(run, name):
    path = os.path.join(run, name + ".err")
    lines = [l.strip() for l in open(path)] if os.path.exists(path) else []
    return lines[-1] if lines else "no plan"


def speeds(run, name, start=(200.0, -100.0), end=(1800.0, -100.0)):
    """Speed of every move of the flown path (fixed start, the slots, fixed end) [m/s]."""
    rows = list(csv.DictReader(open(os.path.join(run, name, "plan.csv"))))
    pts = [start] + [(float(r["x_m"]), float(r["y_m"])) for r in rows] + [end]
    dt = float(rows[1]["t_s"]) - float(rows[0]["t_s"])
    t = [dt * (k + 0.5) for k in range(len(pts) - 1)]
    v = [math.dist(pts[k], pts[k + 1]) / dt for k in range(len(pts) - 1)]
    return t, v


def main():
    run, out, e_best = sys.argv[1], sys.argv[2], float(sys.argv[3])
    fractions = [int(f) for f in sys.argv[4:]]
    rows = []
    for name, label in [("best", "best-rate (no budget)")] + [
            (f"budget_{f}", f"budget {f} %") for f in fractions] + [
            ("see", "bits per joule (SEE)"), ("static", "static (hover)"), ("ferry", "ferry")]:
        s = summary(run, name)
        if s is None:
            rows.append((name, label, None, None, None, error(run, name)))
        elif not s.get("success"):
            rows.append((name, label, None, None, None, f"{s['status']}: {s['message']}"))
        else:
            rows.append((name, label, s["avg_secrecy_rate_bps_hz"], s["propulsion_energy_j"],
                         s["secrecy_bits_per_joule"] or s["secrecy_bits_per_hz_per_joule"], s["status"]))
    with open(os.path.join(out, "fig7_pareto.csv"), "w") as f:
        f.write("plan,avg_secrecy_rate_bps_hz,propulsion_energy_j,secrecy_bits_per_joule,status\n")
        for name, label, rate, energy, bpj, status in rows:
            f.write(f"{name},{'' if rate is None else rate},{'' if energy is None else energy},"
                    f"{'' if bpj is None else bpj},\"{status}\"\n")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    front = [(r[3], r[2]) for r in rows if r[0].startswith("budget") and r[2] is not None]
    front += [(r[3], r[2]) for r in rows if r[0] == "best" and r[2] is not None]
    front.sort()
    ax.plot([p[0] / 1e3 for p in front], [p[1] for p in front], "o-", color="C0", label="budgets 40-100 % / best-rate")
    marks = {"see": ("*", "C3"), "static": ("s", "C2"), "ferry": ("^", "C1"), "best": ("D", "C0")}
    for name, label, rate, energy, _, _ in rows:
        if name in marks and rate is not None:
            m, c = marks[name]
            ax.plot(energy / 1e3, rate, m, color=c, markersize=11 if m == "*" else 8, label=label)
    ax.set_xlabel("propulsion energy [kJ]")
    ax.set_ylabel("average secrecy rate [bps/Hz]")
    ax.set_title("Secrecy vs energy: paper scene, quadrotor at 30 m/s")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig7_pareto.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(8, 4))
    mid = f"budget_{fractions[len(fractions) // 2]}" if fractions else None
    for name, label, color in [("best", "best-rate", "C0"), (mid, mid.replace("_", " ") + " %" if mid else "", "C4"),
                               ("see", "bits per joule (SEE)", "C3")]:
        if name and summary(run, name) and summary(run, name).get("success"):
            t, v = speeds(run, name)
            ax.plot(t, v, color=color, label=label)
    ax.axhline(10.2, color="gray", ls=":", lw=1, label="least-power speed 10.2 m/s")
    ax.set_xlabel("mission time [s]")
    ax.set_ylabel("speed [m/s]")
    ax.set_title("Speed profiles")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig8_speed_profiles.png"), dpi=120)

    print(f"| plan | avg secrecy [bps/Hz] | energy [J] | secret bits per J (20 MHz) | status |")
    print("|---|---|---|---|---|")
    for name, label, rate, energy, bpj, status in rows:
        if rate is None:
            print(f"| {label} | - | - | - | {status} |")
        else:
            print(f"| {label} | {rate:.6f} | {energy:.0f} ({energy / e_best * 100:.0f} %) | {bpj:.0f} | {status} |")


if __name__ == "__main__":
    main()
