# Fig. 5's robust plans as a sweep: uncertain_eve.yaml's eve at (1550, -180, 0), the robust joint
# plan for each radius r (7 jobs), plus ao and best for comparison (21 jobs).
name: fig5_guarantee_vs_r
base: ../uncertain_eve.yaml
grid:
  radius_m: {from: 0, to: 300, step: 50}
set:
  eves: [{position: [1550, -180, 0], uncertainty_radius_m: $radius_m}]
modes: [joint, ao, best]
keep: [summary.json, plan.csv]
figures:
  - file: fig5_guarantee_vs_r.png
    x: radius_m
    y: avg_guaranteed_secrecy_rate_bps_hz
    title: "Guaranteed secrecy rate of the robust plan vs r"
    xlabel: "eve uncertainty radius r [m]"
    ylabel: "guaranteed secrecy rate [bps/Hz]"
