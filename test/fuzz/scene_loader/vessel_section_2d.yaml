# A 2D cross-section of the vessel (plane strain): an elastic ring (20 mm across, 3 mm wall) full
# of blood, lying on a support tool and squeezed by a jaw tool that moves 3 mm down in 0.1 s and
# holds. The quick companion of vessel.yaml: the coupling test (test/validation/
# filled_ring_test.cpp) and the vessel hard cases (test/stability/vessel_hard_cases_test.cpp) run
# it, empty with --set bodies[1].active=false, with other tool motions by --set
# tools[1].trajectory=...
name: vessel_section_2d
dimension: 2
spacing: 0.001
duration: 0.12
time_step: {mode: adaptive, max_dt: 5.0e-4, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-8}
materials:
  blood: {behaviour: fluid, density: 1050.0, viscosity: 3.5e-6}
  wall: {behaviour: elastic_solid, density: 1100.0, youngs_modulus: 2.0e5, poisson_ratio: 0.45}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: vessel, material: wall, shape: disc, center: [0.0, 0.0], radius: 0.01, fill: hollow,
     thickness: 0.003}
  - {name: blood, material: blood, shape: disc, center: [0.0, 0.0], radius: 0.007}
tools:
  - {name: support, material: steel, shape: box, min: [-0.008, -0.004], max: [0.008, 0.0],
     pose: {position: [0.0, -0.0105]}}
  - name: jaw
    material: steel
    shape: box
    min: [-0.008, 0.0]
    max: [0.008, 0.004]
    pose: {position: [0.0, 0.0105]}
    max_speed: 2.0
    trajectory:
      - {t: 0.1, position: [0.0, 0.0075]}
      - {t: 0.12, position: [0.0, 0.0075]}
effects:
  - {type: elasticity, damping: 1.0e-3}
  - {type: contact}
  - {type: viscosity}
domain: {min: [-0.03, -0.03], max: [0.03, 0.03]}
probes:
  - {type: tool_wrench, name: jaw, tool: jaw}
  - {type: max_displacement, name: wall_deflection, material: wall}
  - {type: pressure_at, name: blood_pressure, point: [0.0, 0.0]}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.01, vtu: true, probe_every: 5}
