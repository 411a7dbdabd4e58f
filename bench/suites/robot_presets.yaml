# The paper's experiments on each robot preset and tool mount (docs/robot.md):
# the Franka-sourced robot and the drivetrain of the paper's robot as its lab
# identified it (exsler); the peg in finger pads (grasp, assumed elastomer) or
# bolted through a steel adapter (its stiffness from its geometry). Under the
# default and the mixed reading of F_ext, with the e-stop on the raw wrench or
# through an F/T sensor's filter (100 Hz: assumed, the AFT200-D80's is not
# published). Perturbed replicas (docs/statistics.md). docs/experiments.md,
# "Robot presets and tool mounts", reports it.
name: robot_presets
defaults:
  scene: peg_in_hole
  time_limit_s: 10
  misalign_rad: [0.02, 0.02]
  perturbation: {seed: 0}
  replicas: 8
sweeps:
  # Experiment 1: the four laws from table I's start.
  - {group: exp1, controller: [pd_l, pd_h, cwdob, dwdob],
     set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}}
  - {group: exp1, controller: [pd_l, pd_h, cwdob, dwdob],
     set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]},
     params: {pd_sign: -1}, label: pd-1_obs+1}
  - {group: exp1_estop_filtered, controller: [pd_l, pd_h, cwdob, dwdob],
     set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]},
     rules: {estop_filter_hz: 100}, label: estop_100hz}
  - {group: exp1_estop_filtered, controller: [pd_l, pd_h, cwdob, dwdob],
     set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]},
     params: {pd_sign: -1}, rules: {estop_filter_hz: 100}, label: pd-1_obs+1_estop_100hz}
  # Which reading the PD baselines imply, on a loose fit as well (H11/c11: a
  # fraction of a millimetre of clearance), where a zero-wrench law should drop in.
  - {group: loose, controller: [pd_l, pd_h, cwdob, dwdob], fit: H11/c11, replicas: 4,
     set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}}
  - {group: loose, controller: [pd_l, pd_h, cwdob, dwdob], fit: H11/c11, replicas: 4,
     set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]},
     params: {pd_sign: -1}, label: pd-1_obs+1}
  # Experiment 2: DW-DOB from the 15 misalignments of the default suite, 2
  # replicas each.
  - group: exp2
    controller: dwdob
    replicas: 2
    set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}
    misalign_rad: &exp2_starts
      - [0.0100, 0.0000]
      - [0.0031, 0.0095]
      - [-0.0081, 0.0059]
      - [-0.0081, -0.0059]
      - [0.0031, -0.0095]
      - [0.0162, 0.0118]
      - [-0.0062, 0.0190]
      - [-0.0200, 0.0000]
      - [-0.0062, -0.0190]
      - [0.0162, -0.0118]
      - [0.0300, 0.0000]
      - [0.0093, 0.0285]
      - [-0.0243, 0.0176]
      - [-0.0243, -0.0176]
      - [0.0093, -0.0285]
  - group: exp2
    controller: dwdob
    replicas: 2
    set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}
    params: {pd_sign: -1}
    label: pd-1_obs+1
    misalign_rad: *exp2_starts
  # The exsler drivetrain with a damper across each gear spring over the damping
  # ratios its lab fitted (0.03–0.7; the preset itself has none, as the lab's
  # two-mass model), experiment 1, 4 replicas.
  - {group: exsler_damping, controller: [pd_l, pd_h, cwdob, dwdob], replicas: 4,
     set: {compliance: exsler, compliance.joint.damping_ratio: [0.05, 0.3, 0.7]}}
  - {group: exsler_damping, controller: [pd_l, pd_h, cwdob, dwdob], replicas: 4,
     set: {compliance: exsler, compliance.joint.damping_ratio: [0.05, 0.3, 0.7]},
     params: {pd_sign: -1}, label: pd-1_obs+1}
