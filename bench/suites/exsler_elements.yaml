# Which single element of the exsler preset, or the bolted mount, moves DW-DOB's
# outcome: the sourced robot with one element at a time taken from the exsler
# preset (docs/robot.md), under the mixed reading of F_ext (the one under which
# DW-DOB inserts on the sourced robot), on the loose H11/c11 fit and at
# experiment 1 (H7/h6). docs/experiments.md, "Robot presets and tool mounts".
name: exsler_elements
defaults:
  scene: peg_in_hole
  time_limit_s: 10
  misalign_rad: [0.02, 0.02]
  perturbation: {seed: 0}
  replicas: 8
  controller: dwdob
  params: {pd_sign: -1}
sweeps:
  - {fit: H11/c11, label: sourced}
  - {fit: H11/c11, label: exsler, set: {compliance: exsler}}
  - {fit: H11/c11, label: bolted, set: {tool.mount: bolted}}
  - fit: H11/c11
    label: exsler_friction
    set:
      compliance.joint.friction.coulomb_Nm: [[3.4, 3.4, 7.5, 7.5, 7.5, 7.5, 7.5]]
      compliance.joint.friction.breakaway_Nm: [[3.4, 3.4, 9.0, 9.0, 9.0, 9.0, 9.0]]
      compliance.joint.friction.viscous_Nm_s_rad: [[1.2, 25.3, 2.1875, 0.6, 0.425, 0.455, 0.455]]
      compliance.joint.friction.side: motor
  - fit: H11/c11
    label: exsler_viscous_only
    set:
      compliance.joint.friction.viscous_Nm_s_rad: [[1.2, 25.3, 2.1875, 0.6, 0.425, 0.455, 0.455]]
      compliance.joint.friction.side: motor
  - fit: H11/c11
    label: exsler_stiffness
    set:
      compliance.joint.K1_Nm_rad: [[4000, 10000, 5200, 4000, 2600, 3700, 3700]]
      compliance.joint.K2_Nm_rad: [[4000, 10000, 5200, 4000, 2600, 3700, 3700]]
      compliance.joint.K3_Nm_rad: [[4000, 10000, 5200, 4000, 2600, 3700, 3700]]
      compliance.joint.T1_Nm: [[10000, 10000, 10000, 10000, 10000, 10000, 10000]]
      compliance.joint.T2_Nm: [[20000, 20000, 20000, 20000, 20000, 20000, 20000]]
  - fit: H11/c11
    label: exsler_rotor_inertia
    set:
      compliance.joint.rotor_inertia_kg_m2: [[0.685, 1.4, 0.17625, 0.0775, 0.1105, 0.08475, 0.08475]]
  - fit: H11/c11
    label: exsler_link_damping
    set:
      compliance.joint.link_damping_Nm_s_rad: [[2.0, 0.5, 2.0, 2.1, 0.4, 0.6, 0.6]]
  - fit: H11/c11
    label: no_gear_damper
    set: {compliance.joint.damping_ratio: 0}
  - {fit: H7/h6, label: sourced}
  - {fit: H7/h6, label: exsler, set: {compliance: exsler}}
  - {fit: H7/h6, label: bolted, set: {tool.mount: bolted}}
  - fit: H7/h6
    label: exsler_friction
    set:
      compliance.joint.friction.coulomb_Nm: [[3.4, 3.4, 7.5, 7.5, 7.5, 7.5, 7.5]]
      compliance.joint.friction.breakaway_Nm: [[3.4, 3.4, 9.0, 9.0, 9.0, 9.0, 9.0]]
      compliance.joint.friction.viscous_Nm_s_rad: [[1.2, 25.3, 2.1875, 0.6, 0.425, 0.455, 0.455]]
      compliance.joint.friction.side: motor
  - fit: H7/h6
    label: exsler_viscous_only
    set:
      compliance.joint.friction.viscous_Nm_s_rad: [[1.2, 25.3, 2.1875, 0.6, 0.425, 0.455, 0.455]]
      compliance.joint.friction.side: motor
  - fit: H7/h6
    label: exsler_stiffness
    set:
      compliance.joint.K1_Nm_rad: [[4000, 10000, 5200, 4000, 2600, 3700, 3700]]
      compliance.joint.K2_Nm_rad: [[4000, 10000, 5200, 4000, 2600, 3700, 3700]]
      compliance.joint.K3_Nm_rad: [[4000, 10000, 5200, 4000, 2600, 3700, 3700]]
      compliance.joint.T1_Nm: [[10000, 10000, 10000, 10000, 10000, 10000, 10000]]
      compliance.joint.T2_Nm: [[20000, 20000, 20000, 20000, 20000, 20000, 20000]]
  - fit: H7/h6
    label: exsler_rotor_inertia
    set:
      compliance.joint.rotor_inertia_kg_m2: [[0.685, 1.4, 0.17625, 0.0775, 0.1105, 0.08475, 0.08475]]
  - fit: H7/h6
    label: exsler_link_damping
    set:
      compliance.joint.link_damping_Nm_s_rad: [[2.0, 0.5, 2.0, 2.1, 0.4, 0.6, 0.6]]
  - fit: H7/h6
    label: no_gear_damper
    set: {compliance.joint.damping_ratio: 0}
