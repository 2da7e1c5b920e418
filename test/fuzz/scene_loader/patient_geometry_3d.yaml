# Patient geometry (fuzz seed): the synthetic aorta's volume and its STL (paths relative to the
# repository root: the fuzzer loads every input as fuzz.yaml there), a wall shell and a blood fill.
name: patient_geometry_3d
dimension: 3
spacing: 0.002
materials:
  blood: {behaviour: fluid, density: 1050.0}
  wall: {behaviour: elastic_solid, density: 1100.0, youngs_modulus: 1.0e5, poisson_ratio: 0.45}
bodies:
  - {name: aorta_wall, material: wall, shape: image, file: config/geometry/synthetic_aorta.nii.gz,
     label: 1, voxel_size: 0.0005, offset: 0.003, fill: hollow, thickness: 0.003,
     clip: {min: [-0.031, -0.050, -0.02], max: [0.05, 0.05, 0.02]}}
  - {name: blood, material: blood, shape: mesh, file: config/geometry/synthetic_aorta_lumen.stl,
     scale: 0.001, position: [0.0, 0.0, 0.0],
     clip: {min: [-0.031, -0.050, -0.02], max: [0.05, 0.05, 0.02]}}
effects:
  - {type: elasticity}
