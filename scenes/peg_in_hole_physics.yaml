# The physics-test set-up of tests/scenes/peg_in_hole_test.cpp as a scene, for
# timing the contact (docs/contact.md, "Measured"): coaxial 20 mm H7/h6,
# no joint friction, exact encoders.
# Units are SI; paths are relative to this file.
robot:
  urdf: robots/panda_ft.urdf
  base_xyz: [0, 0, 0]              # [m] base pose in world
  base_rpy: [0, 0, 0]              # [rad]
  joint_friction: false            # off: the scripted driver assumes an exact model
  payload_known: true              # the controller model includes the peg
fixture:
  hole_xyz: [-0.216, -0.340, 0.20] # [m] centre of the hole's entry in world (paper table I: x, y)
  hole_rpy: [0, 0, 0]              # [rad] hole axis = world z
parts:
  shape: round                     # round | square
  fit: H7/h6                       # ISO 286 fit
  nominal_mm: 20
  realization: mid                 # max_material | mid | min_material | sampled
  seed: 0                          # for realization: sampled
  peg_length_m: 0.040
  hole_depth_m: 0.025
  peg_chamfer_m: 0.0005
  hole_chamfer_m: 0.0005
  block_width_m: 0.060
  block_height_m: 0.035
  peg_density_kg_m3: 7850          # steel
contact:
  friction: 0.57                   # steel on steel, dry, kinetic (docs/contact.md: source)
  restitution: 0.0
  threshold_m: 5.0e-5
  max_contacts: 24
  sample_spacing_around_m: 0.002
  sample_spacing_along_m: 0.005
start:
  approach_m: 0.0                  # tip centre at the entry plane (the tilted rim just inside the chamfer)
  offset_m: [0, 0]                 # lateral tip offset (world x, y)
  misalign_rad: [0, 0]             # coaxial
physics:
  substeps: 1                      # per 1 ms control cycle
  solver_iterations: 30
  erp: 0.5
  actuation_delay: false
  fast_contact_rows: true          # per-link unit responses for contact rows (docs/contact.md); false: Bullet's set-up
sensor:
  sample_rate_hz: 1000
  lowpass_cutoff_hz: 0             # 0: none
  noise_sigma: [0, 0, 0, 0, 0, 0]  # [N, N, N, N m, N m, N m]
  bias: [0, 0, 0, 0, 0, 0]
  resolution: [0, 0, 0, 0, 0, 0]
  seed: 1
encoders:
  counts_per_rev: 0               # exact
compliance: rigid                  # the physics tests' robot (C++ configurations are rigid)
