# Screw driving (scenes/screw_*.yaml): M4, M6 and M8 screws in a tool spindle over
# tapped nut blocks; the spindle turns at 60 rpm with a 0.1 N m clutch; success
# is 3 turns driven after the thread engages, without cross-threading or e-stop
# (docs/scenes.md, "Screw driving"). Starts: coaxial, and tilted 0.5° and 1.5° about x
# (a scripted stiff hold threads the first and jams on the second, tests).
# The controllers feed 5 N along the screw axis (per-task feed, `params`) and
# hold yaw against the drive's reaction (the default role of Tz):
# - as the paper defines them, the lateral force and the tilt torques
#   regulated to zero;
# - `lateral_hold`: the same laws on Tx, Ty, with the lateral axes held by a
#   500 N/m stiffness (roles hold, hold, feed, regulate, regulate, hold);
# - `scripted`, a reference, not a zoo controller: a stiff hold of the start pose
#   (its tilt included) pushing 5 N (scenes/peg_in_hole.h).
name: screws
defaults:
  time_limit_s: 8
sweeps:
  - group: zero_wrench
    trace: true
    scene: [screw_m4, screw_m6, screw_m8]
    controller: [pd_l, pd_h, cwdob, dwdob]
    misalign_rad: [[0, 0], [0.0087, 0], [0.026, 0]]
    params: {feed: [0, 0, -5, 0, 0, 0]}
  # The classic task-space laws with their own defaults and the 5 N feed (the
  # spindle turns the screw; the controller holds and feeds).
  - group: zoo
    trace: true
    scene: [screw_m4, screw_m6, screw_m8]
    controller: [impedance, admittance, hybrid, spiral_search, tdpc]
    misalign_rad: [[0, 0], [0.0087, 0], [0.026, 0]]
    params: {feed: [0, 0, -5, 0, 0, 0]}
  - group: lateral_hold
    label: lateral_hold
    trace: true
    scene: [screw_m4, screw_m6, screw_m8]
    controller: [pd_l, pd_h, cwdob, dwdob]
    misalign_rad: [[0, 0], [0.0087, 0], [0.026, 0]]
    params: {feed: [0, 0, -5, 0, 0, 0], roles: "hold,hold,feed,regulate,regulate,hold"}
  # References, not zoo controllers: the scripted stiff hold with a 5 N push on
  # the rigid robot (it e-stops on flexible joints: connectors.yaml), and on the
  # compliant robot an impedance hold of the start pose with a 5 N feed.
  - group: reference
    label: rigid
    scene: [screw_m4, screw_m6, screw_m8]
    controller: scripted
    misalign_rad: [[0, 0], [0.0087, 0], [0.026, 0]]
    params: {push_N: 5}
    set: {compliance: rigid}
  - group: reference
    label: impedance
    scene: [screw_m4, screw_m6, screw_m8]
    controller: pd_l
    misalign_rad: [[0, 0], [0.0087, 0], [0.026, 0]]
    params: {roles: "hold,hold,feed,hold,hold,hold", feed: [0, 0, -5, 0, 0, 0]}
