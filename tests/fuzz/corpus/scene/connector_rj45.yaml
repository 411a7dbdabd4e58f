# RJ45 (8P8C) plug into its jack (meshes/connector.h: IEC 60603-7), its catch a
# massless spring latch (scenes/latch.h): success needs it latched behind the lip.
# Every key not given takes the peg-in-hole defaults (scenes/peg_in_hole.yaml).
robot:
  urdf: robots/panda_ft.urdf
fixture:
  hole_xyz: [-0.216, -0.340, 0.20]   # [m] centre of the receptacle's opening
parts:
  connector: rj45
  peg_density_kg_m3: 4000            # [kg/m³] plug: steel shell over a plastic carrier (ours, rough)
contact:
  friction: 0.3                      # tin-plated steel on steel, lubricated contacts (ours, rough)
  threshold_m: 3.0e-4
  max_contacts: 24
  sample_spacing_around_m: 0.001
  sample_spacing_along_m: 0.002
start:
  approach_m: 0.0                    # [m] tip at the opening
  misalign_rad: [0.0, 0.0]
  yaw_rad: 0.0                       # pi: the plug upside down (must not seat)
compliance: sourced                # the compliant robot (scenes/peg_in_hole.yaml lists every value)
