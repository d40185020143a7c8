# The small sweep the tests and the README use: 12 jobs, each well under 10 s (about 1 s for
# ao, 0.1 s for the baselines on this 2-core machine).
#   relay_sweep plan config/sweeps/example.yaml --out /tmp/sweep
#   relay_sweep run /tmp/sweep -j 2 && relay_sweep collect /tmp/sweep
# The paper's scene with free endpoints (paper_free.yaml), 1 s slots, the horizon T swept for AO
# and the two baselines (the shape of Fig. 3).
name: example
base: ../paper_free.yaml          # relative to this file
set:
  slot_s: 1                       # --set slot_s=1 on every job
grid:
  horizon_s: [40, 60, 80, 100]    # --set horizon_s=... (a scenario key)
modes: [ao, static, ferry]
keep: [summary.json, plan.csv]
figures:
  - file: rate_vs_T.png
    x: horizon_s
    y: avg_secrecy_rate_bps_hz
    title: "Secrecy rate vs T (paper_free, 1 s slots)"
    xlabel: "T [s]"
    ylabel: "average secrecy rate [bps/Hz]"
