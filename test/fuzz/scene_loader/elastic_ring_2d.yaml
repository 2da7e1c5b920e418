name: ring
dimension: 2
spacing: 0.001
materials:
  wall: {behaviour: elastic_solid, density: 1100, youngs_modulus: 1.0e5, poisson_ratio: 0.4}
  clamp: {behaviour: fixed_wall}
  tip: {behaviour: kinematic_tool}
bodies:
  - {name: ring, material: wall, shape: disc, center: [0, 0], radius: 0.006, fill: hollow, thickness: 0.002}
  - {name: base, material: clamp, shape: box, min: [-0.004, -0.009], max: [0.004, -0.006], fill: block}
tools:
  - {name: probe, material: tip, shape: box, min: [-0.001, 0.0], max: [0.001, 0.002],
     pose: {position: [0.0, 0.007]}, trajectory: [{t: 0.1, position: [0.0, 0.004]}]}
effects:
  - {type: elasticity, anchors: [clamp]}
  - {type: contact}
  - {type: gravity, g: [0, -9.81]}
