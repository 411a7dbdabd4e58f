# PD plus damping against the paper's PD_l, and inside tdpc, on the 20 mm H7/h6
# peg: the damping swept over two values, from 8 tilts drawn per seed from the
# uniform distribution of experiment 2's range (+-0.03 rad on each axis).
# Run: fitbench --plugin build/libpd_damping.so run pd_damping_suite.yaml
name: pd_damping_suite
defaults:
  scene: peg_in_hole
  fit: H7/h6
  diameter_mm: 20
  time_limit_s: 3
  misalign_rad: {uniform: [[-0.03, 0.03], [-0.03, 0.03]], n: 8, seed: 7}
sweeps:
  - controller: pd_damping
    params: {damping: [[50, 50, 0, 2, 2, 0], [200, 200, 0, 5, 5, 0]]}
  - {controller: tdpc, params: {inner: pd_damping}}
  - {controller: pd_l}
