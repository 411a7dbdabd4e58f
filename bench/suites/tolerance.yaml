# The Monte Carlo tolerance sweep (docs/scale.md): every ISO 286 fit
# class from loose clearance to interference, at three sizes, every controller
# of the zoo, three sampled realizations of each fit (the part sizes drawn within
# their tolerance zones, one seed each), coaxial and tilted by 10 mrad. Read it
# with `fitbench leaderboard --suite tolerance --by clearance`.
name: tolerance
defaults:
  scene: peg_in_hole
  realization: sampled
  samples: 3
  time_limit_s: 3
sweep:
  fit: [H11/c11, H9/d9, H8/f7, H7/g6, H7/h6, H7/k6, H7/n6, H7/p6, H7/s6]
  diameter_mm: [10, 20, 40]
  controller: [pd_l, pd_h, cwdob, dwdob, impedance, admittance, hybrid, spiral_search, tdpc]
  misalign_rad: [[0, 0], [0.01, 0.01]]
