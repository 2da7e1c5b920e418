# A rising air bubble (section 4 of the chapter, Fig. 5): a bubble of air starts near the bottom
# of a tank of water, rises by buoyancy, keeps its shape by surface tension, reaches the free
# surface, lifts a water screen, breaks through it and its air leaves. The chapter's size:
# 756 water, 60 air and 416 wall particles (here 756 + 60, and 216 wall + 232 dummy particles).
name: bubble_2d
dimension: 2
spacing: 0.001
duration: 0.5
time_step: {mode: adaptive, max_dt: 5.0e-4, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-8, surface_detector: occupancy}
materials:
  air: {behaviour: fluid, density: 100.0, viscosity: 1.5e-5}
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: bubble, material: air, shape: disc, center: [0.012, 0.0075], radius: 0.0044}
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.024, 0.034]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.024, 0.04], fill: hollow,
     open: [+y]}
effects:
  - {type: gravity, g: [0.0, -9.81]}
  - {type: viscosity}
  - {type: surface_tension, coefficient: 0.072, materials: [water]}
  - {type: bubble, air: air, liquid: water}
probes:
  - {type: centroid, name: bubble, material: air}
  - {type: mean_velocity, name: rise, material: air}
  - {type: aspect_ratio, name: aspect_ratio, material: air}
  - {type: bubble_air, name: bubble_air}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.01, vtu: true, probe_every: 10}
