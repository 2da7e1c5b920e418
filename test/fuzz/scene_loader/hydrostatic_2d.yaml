# 2D hydrostatic tank: water at rest, 0.5 m deep in a 0.5 m wide tank. The pressure at depth h must
# settle to rho g h; the free surface must stay flat and still.
name: hydrostatic_2d
dimension: 2
spacing: 0.025
duration: 2.0
time_step: {mode: fixed, dt: 0.001}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-8}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.5, 0.5]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.5, 0.7], fill: hollow,
     open: [+y]}
effects:
  - {type: gravity, g: [0.0, -9.81]}
  - {type: viscosity}
probes:
  - {type: pressure_at, name: p_depth_0.25, point: [0.25, 0.25]}
  - {type: pressure_at, name: p_depth_0.40, point: [0.25, 0.10]}
  - {type: max_coordinate, name: surface_y, material: water, axis: y}
  - {type: kinetic_energy, name: kinetic_energy, material: water}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.1, vtu: true, probe_every: 10}
