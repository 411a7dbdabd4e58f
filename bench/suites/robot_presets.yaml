# The paper's four laws at experiment 1 on each robot preset (the Franka-sourced
# robot, and the drivetrain of the paper's robot as its lab identified it:
# docs/robot.md), under the default and the mixed reading of F_ext, with the
# e-stop reading the raw wrench or the wrench through an F/T sensor's internal
# filter (100 Hz: assumed, the AFT200-D80's is not published). 8 perturbed
# replicas each (docs/statistics.md).
name: robot_presets
defaults:
  scene: peg_in_hole
  time_limit_s: 10
  misalign_rad: [0.02, 0.02]
  perturbation: {seed: 0}
  replicas: 8
sweeps:
  - {group: raw, controller: [pd_l, pd_h, cwdob, dwdob], set: {compliance: [sourced, exsler]}}
  - {group: raw, controller: [pd_l, pd_h, cwdob, dwdob], set: {compliance: [sourced, exsler]},
     params: {pd_sign: -1}, label: pd-1_obs+1}
  - {group: filtered, controller: [pd_l, pd_h, cwdob, dwdob], set: {compliance: [sourced, exsler]},
     rules: {estop_filter_hz: 100}, label: estop_100hz}
  - {group: filtered, controller: [pd_l, pd_h, cwdob, dwdob], set: {compliance: [sourced, exsler]},
     params: {pd_sign: -1}, rules: {estop_filter_hz: 100}, label: pd-1_obs+1_estop_100hz}
