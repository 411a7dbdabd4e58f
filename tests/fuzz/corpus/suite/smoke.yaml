# A seconds-long suite for trying the tools: each controller of the paper for
# 0.2 s after seating, no traces.
name: smoke
defaults:
  scene: peg_in_hole
  fit: H7/h6
  diameter_mm: 20
  time_limit_s: 0.2
sweep:
  controller: [pd_l, pd_h, cwdob, dwdob]
