# 3D dam break: the 2D sample-code column extruded to 0.15 m depth in a 1.0 m x 0.15 m tank.
name: dam_break_3d
dimension: 3
spacing: 0.025
duration: 1.0
# The step at the flow's own limit (Courant 0.2 on the fastest particle): at l0 = 25 mm it averages
# 1.6 ms, and the front over the first 0.3 s moves 0.6 cm RMS from the fixed 1 ms step's.
time_step: {mode: adaptive, max_dt: 0.005, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-8}
collision: {enabled: true, distance: 0.5, restitution: 0.2}
# A step with any particle faster than 3x the free-fall speed sqrt(2 g H) is rolled back.
stability: {max_speed: 10.0}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: column, material: water, shape: box, min: [0.0, 0.0, 0.0], max: [0.25, 0.15, 0.5]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0, 0.0], max: [1.0, 0.15, 0.6],
     fill: hollow, open: [+z]}
effects:
  - {type: gravity, g: [0.0, 0.0, -9.81]}
  - {type: viscosity}
  # The tank's surface holds the water: in 3D a wall layer's holes are wider than the collision
  # distance, and at l0 = 12.5 mm the leading floor particles slipped through the far corner.
  - {type: no_penetration, material: water, wall: tank}
probes:
  - {type: max_coordinate, name: front_x, material: water, axis: x}
  - {type: max_coordinate, name: height_z, material: water, axis: z}
  - {type: kinetic_energy, name: kinetic_energy, material: water}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.02, vtu: true, probe_every: 10}
