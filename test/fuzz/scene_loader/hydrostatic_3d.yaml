# 3D hydrostatic tank: water 0.3 m deep in a 0.3 m x 0.3 m tank; p(depth h) -> rho g h.
name: hydrostatic_3d
dimension: 3
spacing: 0.025
duration: 1.0
time_step: {mode: fixed, dt: 0.001}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-8}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0, 0.0], max: [0.3, 0.3, 0.3]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0, 0.0], max: [0.3, 0.3, 0.4],
     fill: hollow, open: [+z]}
effects:
  - {type: gravity, g: [0.0, 0.0, -9.81]}
  - {type: viscosity}
probes:
  - {type: pressure_at, name: p_depth_0.15, point: [0.15, 0.15, 0.15]}
  - {type: pressure_at, name: p_depth_0.25, point: [0.15, 0.15, 0.05]}
  - {type: max_coordinate, name: surface_z, material: water, axis: z}
  - {type: kinetic_energy, name: kinetic_energy, material: water}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.1, vtu: true, probe_every: 10}
