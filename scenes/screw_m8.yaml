# Screw driving: the arm holds an M8 screw (ISO 261 coarse; ISO 68-1
# profile) in a spindle over a tapped nut block on the table. The spindle starts
# once the controller takes over; success is `drive.turns` turns driven after the
# thread has engaged, without cross-threading (scenes/threading_monitor.h) and
# without e-stop. Every key not given takes the peg-in-hole defaults.
robot:
  urdf: robots/panda_ft.urdf
fixture:
  hole_xyz: [-0.216, -0.340, 0.20]   # [m] centre of the nut's top face
parts:
  thread: M8                         # M4 ... M12
contact:
  friction: 0.57                     # dry steel on steel (handbook figure)
  threshold_m: 5.0e-5
  max_contacts: 24
  sample_spacing_around_m: 0.0004    # the flanks need it: 1 mm lets 10 µm penetrations through (docs/scenes.md)
  sample_spacing_along_m: 0.0001
start:
  approach_m: 0.0                    # tip at the countersink's top
  misalign_rad: [0.0, 0.0]
spindle:
  enabled: true
  rotor_mass_kg: 0.02                # bit and chuck (ours, rough)
  reflected_inertia_kg_m2: 1.0e-4    # geared motor rotor about the axis (ours, order of magnitude)
drive:
  turns: 3                           # after the thread engages
  rate_rad_s: 6.283                  # 60 rpm, clockwise seen from behind the tool
  torque_limit_Nm: 0.1               # clutch: 12x the free run-down torque measured (8 mN m)
  max_start_turns: 2
  advance_tolerance: 0.2
  max_tilt_rad: 0.0349
physics:
  solver_iterations: 300             # a jammed, wedged screw needs them: at 30, 49 µm penetration (docs/scenes.md)
# The compliant robot (scenes/peg_in_hole.yaml lists every value), with the screw
# held by the spindle's bit rather than by finger pads: that hold is taken rigid
# (assumed; docs/compliance.md).
compliance:
  grasp: {enabled: false}
