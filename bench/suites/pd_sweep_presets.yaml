# The PD gain grid of pd_sweep.yaml on each robot preset and tool mount
# (docs/robot.md; docs/experiments.md, "Robot presets and tool mounts"): the
# paper's claim that every PD setting sticks or e-stops, asked of the exsler
# drivetrain and the bolted mount as well. 2 perturbed replicas per cell.
name: pd_sweep_presets
defaults:
  scene: peg_in_hole
  misalign_rad: [0.02, 0.02]
  time_limit_s: 10
  controller: pd_l
  perturbation: {seed: 0}
  replicas: 2
sweeps:
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.02_kd0, params: {kp: [0.02, 0.02, 0.1, 0.1], kd: [0, 0, 0, 0]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.02_kd0.002, params: {kp: [0.02, 0.02, 0.1, 0.1], kd: [0.002, 0.002, 0.012, 0.012]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.02_kd0.005, params: {kp: [0.02, 0.02, 0.1, 0.1], kd: [0.005, 0.005, 0.03, 0.03]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.02_kd0.01, params: {kp: [0.02, 0.02, 0.1, 0.1], kd: [0.01, 0.01, 0.06, 0.06]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.02_kd0.02, params: {kp: [0.02, 0.02, 0.1, 0.1], kd: [0.02, 0.02, 0.12, 0.12]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.02_kd0.05, params: {kp: [0.02, 0.02, 0.1, 0.1], kd: [0.05, 0.05, 0.3, 0.3]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.05_kd0, params: {kp: [0.05, 0.05, 0.25, 0.25], kd: [0, 0, 0, 0]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.05_kd0.002, params: {kp: [0.05, 0.05, 0.25, 0.25], kd: [0.002, 0.002, 0.012, 0.012]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.05_kd0.005, params: {kp: [0.05, 0.05, 0.25, 0.25], kd: [0.005, 0.005, 0.03, 0.03]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.05_kd0.01, params: {kp: [0.05, 0.05, 0.25, 0.25], kd: [0.01, 0.01, 0.06, 0.06]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.05_kd0.02, params: {kp: [0.05, 0.05, 0.25, 0.25], kd: [0.02, 0.02, 0.12, 0.12]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.05_kd0.05, params: {kp: [0.05, 0.05, 0.25, 0.25], kd: [0.05, 0.05, 0.3, 0.3]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.1_kd0, params: {kp: [0.1, 0.1, 0.5, 0.5], kd: [0, 0, 0, 0]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.1_kd0.002, params: {kp: [0.1, 0.1, 0.5, 0.5], kd: [0.002, 0.002, 0.012, 0.012]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.1_kd0.005, params: {kp: [0.1, 0.1, 0.5, 0.5], kd: [0.005, 0.005, 0.03, 0.03]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.1_kd0.01, params: {kp: [0.1, 0.1, 0.5, 0.5], kd: [0.01, 0.01, 0.06, 0.06]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.1_kd0.02, params: {kp: [0.1, 0.1, 0.5, 0.5], kd: [0.02, 0.02, 0.12, 0.12]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.1_kd0.05, params: {kp: [0.1, 0.1, 0.5, 0.5], kd: [0.05, 0.05, 0.3, 0.3]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.2_kd0, params: {kp: [0.2, 0.2, 1, 1], kd: [0, 0, 0, 0]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.2_kd0.002, params: {kp: [0.2, 0.2, 1, 1], kd: [0.002, 0.002, 0.012, 0.012]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.2_kd0.005, params: {kp: [0.2, 0.2, 1, 1], kd: [0.005, 0.005, 0.03, 0.03]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.2_kd0.01, params: {kp: [0.2, 0.2, 1, 1], kd: [0.01, 0.01, 0.06, 0.06]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.2_kd0.02, params: {kp: [0.2, 0.2, 1, 1], kd: [0.02, 0.02, 0.12, 0.12]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.2_kd0.05, params: {kp: [0.2, 0.2, 1, 1], kd: [0.05, 0.05, 0.3, 0.3]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.5_kd0, params: {kp: [0.5, 0.5, 2.5, 2.5], kd: [0, 0, 0, 0]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.5_kd0.002, params: {kp: [0.5, 0.5, 2.5, 2.5], kd: [0.002, 0.002, 0.012, 0.012]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.5_kd0.005, params: {kp: [0.5, 0.5, 2.5, 2.5], kd: [0.005, 0.005, 0.03, 0.03]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.5_kd0.01, params: {kp: [0.5, 0.5, 2.5, 2.5], kd: [0.01, 0.01, 0.06, 0.06]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.5_kd0.02, params: {kp: [0.5, 0.5, 2.5, 2.5], kd: [0.02, 0.02, 0.12, 0.12]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp0.5_kd0.05, params: {kp: [0.5, 0.5, 2.5, 2.5], kd: [0.05, 0.05, 0.3, 0.3]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp1_kd0, params: {kp: [1, 1, 5, 5], kd: [0, 0, 0, 0]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp1_kd0.002, params: {kp: [1, 1, 5, 5], kd: [0.002, 0.002, 0.012, 0.012]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp1_kd0.005, params: {kp: [1, 1, 5, 5], kd: [0.005, 0.005, 0.03, 0.03]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp1_kd0.01, params: {kp: [1, 1, 5, 5], kd: [0.01, 0.01, 0.06, 0.06]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp1_kd0.02, params: {kp: [1, 1, 5, 5], kd: [0.02, 0.02, 0.12, 0.12]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp1_kd0.05, params: {kp: [1, 1, 5, 5], kd: [0.05, 0.05, 0.3, 0.3]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp2_kd0, params: {kp: [2, 2, 10, 10], kd: [0, 0, 0, 0]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp2_kd0.002, params: {kp: [2, 2, 10, 10], kd: [0.002, 0.002, 0.012, 0.012]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp2_kd0.005, params: {kp: [2, 2, 10, 10], kd: [0.005, 0.005, 0.03, 0.03]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp2_kd0.01, params: {kp: [2, 2, 10, 10], kd: [0.01, 0.01, 0.06, 0.06]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp2_kd0.02, params: {kp: [2, 2, 10, 10], kd: [0.02, 0.02, 0.12, 0.12]}}
  - {group: grid, set: {compliance: [sourced, exsler], tool.mount: [grasp, bolted]}, label: kp2_kd0.05, params: {kp: [2, 2, 10, 10], kd: [0.05, 0.05, 0.3, 0.3]}}
