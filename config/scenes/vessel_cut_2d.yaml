# A cut in a pressurised vessel (rupture and bleeding), 2D plane strain: the blood-filled
# elastic ring of vessel_section_2d.yaml (20 mm across, 3 mm wall) on its support, squeezed by the
# jaw 2 mm in 0.04 s and held there: the incompressible blood keeps its area, so the squeeze
# pressurises it (the deeper, the higher). At t = 0.05 s, during the hold, a cut through the wall
# at its right side (where the squeezed ring bulges) opens a breach; the blood that leaves through
# it is bleeding (the bleeding detector: events, the leaked_volume probe).
# test/validation/vessel_bleeding_test.cpp runs it at several squeeze depths
# (--set tools[1].trajectory=...) and without the cut (--set effects[0].cuts=[]).
name: vessel_cut_2d
dimension: 2
spacing: 0.001
duration: 0.1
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
      - {t: 0.04, position: [0.0, 0.0085]}
      - {t: 0.1, position: [0.0, 0.0085]}
effects:
  # The cut: every wall bond passing within 2.5 mm of the wall's mid-line on the right (8.5 mm from
  # the centre), right through the 3 mm wall; the particles within it come loose.
  - {type: elasticity, damping: 1.0e-3, cuts: [{t: 0.05, point: [0.0085, 0.0], radius: 0.0025}]}
  - {type: contact}
  - {type: viscosity}
  - {type: bleeding, material: blood, wall: wall, report_interval: 0.005, stop_after: 0.01}
domain: {min: [-0.03, -0.03], max: [0.03, 0.03]}
probes:
  - {type: leaked_volume, name: leaked_volume}
  - {type: pressure_at, name: blood_pressure, point: [0.0, 0.0]}
  - {type: tool_wrench, name: jaw, tool: jaw}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.005, vtu: true, probe_every: 5}
