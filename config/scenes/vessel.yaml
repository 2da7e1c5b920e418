# The vessel scene of the chapter's Fig. 10: a blood vessel lying horizontally (along x) between
# two surgical tools, a support below and a jaw above that pushes it, at the chapter's size
# (9,568 vessel, 5,852 blood and 1,365 tool particles there; l0 = 1 mm here). The vessel is a closed
# elastic tube (17 mm across, 2.9 mm wall, 67 mm long) held at its ends by clamps: 9,636 vessel,
# 5,856 blood and 1,368 tool particles (plus 1,872 clamp particles).
# Three variants (Fig. 10 b-d), run by scripts/vessel_variants.sh with the same tool motion:
#   filled with blood (this file), filled with elastic particles (--set bodies[1].material=filling)
#   and empty (--set bodies[1].active=false).
# mps_run follows the trajectory below; the ROS node takes the jaw's pose from tf or a topic
# (vessel.launch plays a recorded trajectory).
name: vessel
dimension: 3
spacing: 0.001
duration: 0.6
time_step: {mode: adaptive, max_dt: 0.001, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-6}
materials:
  blood: {behaviour: fluid, density: 1050.0, viscosity: 3.5e-6}
  # Arterial wall: E ~ 0.1-1 MPa in the literature; the soft end keeps the elastic sub-steps few.
  wall: {behaviour: elastic_solid, density: 1100.0, youngs_modulus: 1.0e5, poisson_ratio: 0.45}
  filling: {behaviour: elastic_solid, density: 1100.0, youngs_modulus: 1.0e5, poisson_ratio: 0.45}
  clamp: {behaviour: fixed_wall}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: vessel, material: wall, shape: tube, base: [0.0, 0.0, 0.0], axis: [1.0, 0.0, 0.0],
     radius: 0.0086, length: 0.067, thickness: 0.0029}
  - {name: interior, material: blood, shape: cylinder, base: [0.003, 0.0, 0.0],
     axis: [1.0, 0.0, 0.0], radius: 0.0057, length: 0.061}
  - {name: clamp_left, material: clamp, shape: box, min: [-0.003, -0.009, -0.009],
     max: [0.0, 0.009, 0.009], fill: block}
  - {name: clamp_right, material: clamp, shape: box, min: [0.067, -0.009, -0.009],
     max: [0.07, 0.009, 0.009], fill: block}
tools:
  - name: support
    frame: support_link
    material: steel
    shape: box              # in the tool frame: its top face at y = 0
    min: [-0.006, -0.003, -0.0095]
    max: [0.006, 0.0, 0.0095]
    pose: {position: [0.0335, -0.009, 0.0]}
    layers: 3
  - name: jaw
    frame: jaw_link
    material: steel
    shape: box              # in the tool frame: its bottom face at y = 0
    min: [-0.006, 0.0, -0.0095]
    max: [0.006, 0.003, 0.0095]
    pose: {position: [0.0335, 0.009, 0.0]}
    layers: 3
    max_speed: 1.0
    trajectory:             # push 6 mm (20 mm/s), hold, release
      - {t: 0.3, position: [0.0335, 0.003, 0.0]}
      - {t: 0.4, position: [0.0335, 0.003, 0.0]}
      - {t: 0.6, position: [0.0335, 0.009, 0.0]}
# No gravity: in the body the vessel lies on tissue, and the blood's weight (0.07 N) is small
# against the tools' push. (With gravity this vessel, held only at its ends, sags and sloshes in
# its 30 Hz bending mode, and blood squeezes through the staircase lattice wall at the end caps:
# a known weakness, docs/elasticity.md.)
effects:
  - {type: viscosity}
  - {type: elasticity, anchors: [clamp], damping: 2.0e-3}
  - {type: contact}
probes:
  - {type: max_displacement, name: wall_deflection, material: wall}
  - {type: max_displacement, name: wall_bulge, material: wall, axis: z}
  - {type: tool_wrench, name: jaw, tool: jaw}
  - {type: tool_wrench, name: support, tool: support}
  - {type: pressure_at, name: blood_pressure, point: [0.0335, 0.0, 0.0]}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.05, vtu: true, probe_every: 5}
