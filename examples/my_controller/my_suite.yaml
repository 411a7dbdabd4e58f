# The example controller against two of the zoo on the paper's peg (20 mm H7/h6),
# from two initial tilts. Run: ./my_fitbench run my_suite.yaml
name: my_suite
defaults:
  scene: peg_in_hole
  fit: H7/h6
  diameter_mm: 20
  time_limit_s: 3
sweep:
  controller: [ramped_feed, impedance, pd_l]
  misalign_rad: [[0.01, 0], [-0.008, 0.006]]
