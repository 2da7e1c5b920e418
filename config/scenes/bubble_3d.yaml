# The 3D bubble (the chapter leaves it as future work): the physics of bubble_2d.yaml in 3D, a
# bubble of air (radius 3.5 mm, 160 particles) near the bottom of a 16 x 16 mm tank of water 24 mm
# deep (5,984 water particles), l0 = 1 mm. It rises, deforms, lifts a water screen and bursts.
name: bubble_3d
dimension: 3
spacing: 0.001
duration: 0.25
time_step: {mode: adaptive, max_dt: 5.0e-4, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-8, surface_detector: occupancy}
materials:
  air: {behaviour: fluid, density: 100.0, viscosity: 1.5e-5}
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: bubble, material: air, shape: sphere, center: [0.008, 0.008, 0.006], radius: 0.0035}
  - {name: water, material: water, shape: box, min: [0.0, 0.0, 0.0], max: [0.016, 0.016, 0.024]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0, 0.0], max: [0.016, 0.016, 0.03], fill: hollow,
     open: [+z]}
effects:
  - {type: gravity, g: [0.0, 0.0, -9.81]}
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
