# Monte Carlo over eve positions, robust planning: 1000 jobs.
# Issue 13's scene (uncertain_eve.yaml: Alice (0,0,0), Bob (1800,0,0), free endpoints, T = 90 s)
# with the eve's estimate drawn per seed, uniform in x in [900, 1700] m, y in [-400, -100] m, and
# the uncertainty radius r swept; each job plans for the disk (the guaranteed rate). A seed is the
# same eve position for every r and mode, so the curves compare the same 125 scenes.
# 2 s slots (N = 45) keep each job near a second here; 125 seeds x 4 radii x 2 modes = 1000 jobs.
#   relay_sweep plan config/sweeps/robust_monte_carlo.yaml --out /tmp/mc
#   nice -n 19 relay_sweep run /tmp/mc -j 2        (or: relay_sweep slurm /tmp/mc; sbatch ...)
#   relay_sweep collect /tmp/mc
name: robust_monte_carlo
base: ../uncertain_eve.yaml
seeds: {from: 1, to: 125, step: 1}
random:
  eve_x: {uniform: [900, 1700], decimals: 1}
  eve_y: {uniform: [-400, -100], decimals: 1}
grid:
  radius_m: [0, 50, 100, 200]     # a variable: used as $radius_m below, not a scenario key
set:
  slot_s: 2
  eves: [{position: [$eve_x, $eve_y, 0], uncertainty_radius_m: $radius_m}]
modes: [ao, joint]
keep: [summary.json]
figures:
  - file: guarantee_vs_r.png
    x: radius_m
    y: avg_guaranteed_secrecy_rate_bps_hz
    title: "Guaranteed secrecy rate over 125 random eve positions"
    xlabel: "eve uncertainty radius r [m]"
    ylabel: "guaranteed secrecy rate [bps/Hz]"
