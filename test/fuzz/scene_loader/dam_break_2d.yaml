# 2D dam break: the classic setup of the Koshizuka-laboratory MPS sample code.
# A 0.25 m x 0.5 m water column collapses in a 1.0 m wide tank (l0 = 0.025 m, dt = 1 ms).
# Its front position compares with Martin & Moyce (1952) and with published MPS runs.
name: dam_break_2d
dimension: 2
spacing: 0.025
duration: 1.0
time_step: {mode: fixed, dt: 0.001}
pressure:
  solver: cg
  preconditioner: jacobi
  tolerance: 1.0e-8
  relaxation: 0.2
  compressibility: 0.45e-9
collision: {enabled: true, distance: 0.5, restitution: 0.2}
# A step with any particle faster than 3x the free-fall speed sqrt(2 g H) is rolled back.
stability: {max_speed: 10.0}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: column, material: water, shape: box, min: [0.0, 0.0], max: [0.25, 0.5]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [1.0, 0.6], fill: hollow,
     open: [+y], layers: 2, dummy_layers: 2}
effects:
  - {type: gravity, g: [0.0, -9.81]}
  - {type: viscosity}
probes:
  - {type: max_coordinate, name: front_x, material: water, axis: x}
  - {type: max_coordinate, name: height_y, material: water, axis: y}
  - {type: centroid, name: water_centroid, material: water}
  - {type: kinetic_energy, name: kinetic_energy, material: water}
  - {type: pressure_at, name: p_bottom_left, point: [0.0125, 0.0125]}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.02, vtu: true, probe_every: 10}
