# The gate's suite for a change of the control path that moves results by
# rounding (docs/statistics.md, "The gate"): experiment 1 of the default suite
# under the three readings of F_ext, with enough perturbed replicas per row for
# `fitbench gate` to call "same" where it is (48 left 10 of 18 rows undecided;
# docs/statistics.md, "The gate, measured"). 18 rows, 1440 episodes, 4 min.
name: gate_exp1
defaults:
  scene: peg_in_hole
  fit: H7/h6
  diameter_mm: 20
  time_limit_s: 10
  misalign_rad: [0.02, 0.02]
  perturbation: {seed: 0}
  replicas: 80
sweeps:
  - {group: exp1, controller: [null_feed, pd_l, pd_h, cwdob, dwdob, impedance, admittance, hybrid, spiral_search, tdpc]}
  - {group: exp1_readings, controller: [pd_l, pd_h, cwdob, dwdob], params: {pd_sign: -1, observer_sign: -1}, label: pd-1_obs-1}
  - {group: exp1_readings, controller: [pd_l, pd_h, cwdob, dwdob], params: {pd_sign: -1, observer_sign: 1}, label: pd-1_obs+1}
