# The README's Fig. 3 as a sweep: paper_free.yaml, slot 0.5 s, every T of scripts/figures, the
# four modes (48 jobs, about a minute with -j 2; the joint solves dominate).
name: fig3_rate_vs_T
base: ../paper_free.yaml
set:
  slot_s: 0.5
grid:
  horizon_s: [20, 40, 42, 45, 50, 60, 80, 100, 120, 140, 160, 200]
modes: [ao, joint, static, ferry]
keep: [summary.json, plan.csv]
figures:
  - file: fig3_rate_vs_T.png
    x: horizon_s
    title: "Secrecy rate vs T (free endpoints)"
    xlabel: "T [s]"
    ylabel: "average secrecy rate [bps/Hz]"
