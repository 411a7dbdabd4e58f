# Connector insertion (scenes/connector_*.yaml): USB-A and RJ45 plugs into their
# receptacles, upright, from two initial tilts. Success: seated to the mating
# depth (10 mm, 15 mm) within the time limit without e-stop, and for RJ45 with
# its spring latch caught behind the jack's lip (scenes/latch.h). The plug's tip
# starts at the opening and the controller under test does the whole insertion
# (no seating push: on a connector it pushes the plug 7 mm in).
# - the paper's four controllers as the paper defines them (feed 20 N);
# - `rate_feed`: the same laws on the lateral axes and tilts, with a
#   speed-limited feed instead (z: 10 mm/s, 2000 N s/m, at most 20 N);
# - `scripted`, a reference, not a zoo controller: a stiff hold of the start
#   pose pushing 20 N (scenes/peg_in_hole.h).
name: connectors
defaults:
  time_limit_s: 5
  settle_s: 0
  trace: true
sweeps:
  - group: zero_wrench
    scene: [connector_usb_a, connector_rj45]
    controller: [pd_l, pd_h, cwdob, dwdob]
    misalign_rad: [[0, 0], [0.01, 0.01]]
  # The classic task-space laws (docs/controllers.md) with their own defaults.
  - group: zoo
    scene: [connector_usb_a, connector_rj45]
    controller: [impedance, admittance, hybrid, spiral_search, tdpc]
    misalign_rad: [[0, 0], [0.01, 0.01]]
  - group: rate_feed
    label: rate_feed
    scene: [connector_usb_a, connector_rj45]
    controller: [pd_l, pd_h, cwdob, dwdob]
    misalign_rad: [[0, 0], [0.01, 0.01]]
    params:
      roles: "regulate,regulate,rate,regulate,regulate,hold"
      rate: [0, 0, -0.01, 0, 0, 0]
      rate_gain: [2000, 2000, 2000, 2, 2, 2]
      rate_limit: [20, 20, 20, 1, 1, 1]
  # References, not zoo controllers. `scripted` is a stiff hold of the start pose
  # with a 20 N push; on flexible joints its 100 rad/s holds cross the joints'
  # resonances and it e-stops, so it runs on the rigid robot (label rigid). On the
  # compliant robot the reference is an impedance hold of the start pose (500 N/m,
  # 5 N m/rad) that feeds with the rate_feed group's speed limit (label
  # impedance_rate).
  - group: reference
    label: rigid
    scene: [connector_usb_a, connector_rj45]
    controller: scripted
    misalign_rad: [[0, 0], [0.01, 0.01]]
    params: {push_N: 20}
    set: {compliance: rigid}
  - group: reference
    label: impedance_rate
    scene: [connector_usb_a, connector_rj45]
    controller: pd_l
    misalign_rad: [[0, 0], [0.01, 0.01]]
    params:
      roles: "hold,hold,rate,hold,hold,hold"
      rate: [0, 0, -0.01, 0, 0, 0]
      rate_gain: [2000, 2000, 2000, 2, 2, 2]
      rate_limit: [20, 20, 20, 1, 1, 1]
