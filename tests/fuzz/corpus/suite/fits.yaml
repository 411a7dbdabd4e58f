# A tolerance sweep: the paper's four controllers, coaxial and tilted, on 20 mm
# pegs from clearance (H7/g6, H7/h6 at both realizations) to interference (H7/p6).
# The report plots success rate against the realized clearance.
name: fits
defaults:
  diameter_mm: 20
  time_limit_s: 3
sweep:
  controller: [pd_l, pd_h, cwdob, dwdob, impedance, admittance, hybrid, spiral_search, tdpc]
  fit: [H7/g6, H7/h6, H7/p6]
  realization: [max_material, min_material]
  misalign_rad: [[0, 0], [0.01, 0.01]]
