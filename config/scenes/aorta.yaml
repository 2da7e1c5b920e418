# The aorta of the chapter's Fig. 11 (section 6): a vessel from image data, blood flowing in at the
# top and out at the bottom, two tools pushing the wall, a broken part bleeding. The chapter used
# 15,000 vessel and 7,000 blood particles from a patient's volume (Marching Cubes -> polygons ->
# particles). Here the geometry is the shipped synthetic aorta (config/geometry/, made by
# scripts/data/make_synthetic_aorta.py: a horizontal root turning up into the ascending part, the
# arch about the origin, the descending part running down further than the root), through the same
# path: the label volume -> an iso-surface (OpenVDB volumeToMesh) -> a level set -> the lattice.
# The wall is the 3 mm shell outside the lumen; its two ends are clamped (fixed walls), the rest
# is elastic. Blood enters through the root (the higher end, x = -31 mm) at a pulsatile 0.1 m/s
# and leaves through the bottom of the descending part (y = -50 mm). The outlet only takes blood
# out: a release of the tools would draw blood back in, which it cannot give, and leave voids in
# the lumen (measured: 1,800 particles missing at 0.4 s after a release), so the tools hold.
#   the arch pusher comes down 6 mm on the top of the arch, the side pusher presses the descending
#   part 5 mm from the right, both in 0.15 s, and they hold (the keyframes below; the node takes
#   them from data/trajectories/aorta_tools_*.bag, made by scripts/data/make_trajectory_bags.py);
#   at t = 0.1 s, during the push, a cut opens the arch's outer wall beside the arch pusher (at 60
#   degrees, where the wall is then: the cut takes the current positions) and the squeezed blood
#   bleeds through it (bleeding events, the leaked_volume probe). The open outlet has no pressure
#   condition, so the blood is pressurised only while the tools push (0.4-0.9 kPa at 0.1 s,
#   measured): the bleeding follows the push.
name: aorta
dimension: 3
spacing: 0.001
duration: 0.3
time_step: {mode: adaptive, max_dt: 1.0e-3, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-6}
materials:
  blood: {behaviour: fluid, density: 1050.0, viscosity: 3.5e-6}
  wall: {behaviour: elastic_solid, density: 1100.0, youngs_modulus: 1.0e5, poisson_ratio: 0.45}
  clamp: {behaviour: fixed_wall}
  steel: {behaviour: kinematic_tool}
bodies:
  # The ends of the shell first (bodies claim lattice sites in order): 3 mm at each open end.
  - {name: root_clamp, material: clamp, shape: image, file: ../geometry/synthetic_aorta.nii.gz,
     label: 1, offset: 0.003, fill: hollow, thickness: 0.003,
     clip: {min: [-0.031, -0.05, -0.02], max: [-0.028, 0.05, 0.02]}}
  - {name: outlet_clamp, material: clamp, shape: image, file: ../geometry/synthetic_aorta.nii.gz,
     label: 1, offset: 0.003, fill: hollow, thickness: 0.003,
     clip: {min: [-0.031, -0.05, -0.02], max: [0.05, -0.047, 0.02]}}
  - {name: aorta_wall, material: wall, shape: image, file: ../geometry/synthetic_aorta.nii.gz,
     label: 1, offset: 0.003, fill: hollow, thickness: 0.003,
     clip: {min: [-0.031, -0.05, -0.02], max: [0.05, 0.05, 0.02]}}
  - {name: blood, material: blood, shape: image, file: ../geometry/synthetic_aorta.nii.gz,
     label: 1, clip: {min: [-0.031, -0.05, -0.02], max: [0.05, 0.05, 0.02]}}
tools:
  - name: arch_pusher
    frame: arch_pusher_link
    material: steel
    shape: box              # in the tool frame: its bottom face at y = 0
    min: [-0.006, 0.0, -0.008]
    max: [0.006, 0.003, 0.008]
    pose: {position: [0.0, 0.0225, 0.0]}
    max_speed: 1.0
    trajectory:
      - {t: 0.15, position: [0.0, 0.0165, 0.0]}
      - {t: 0.3, position: [0.0, 0.0165, 0.0]}
  - name: side_pusher
    frame: side_pusher_link
    material: steel
    shape: box              # in the tool frame: its left face at x = 0
    min: [0.0, -0.006, -0.008]
    max: [0.003, 0.006, 0.008]
    pose: {position: [0.0225, -0.025, 0.0]}
    max_speed: 1.0
    trajectory:
      - {t: 0.15, position: [0.0175, -0.025, 0.0]}
      - {t: 0.3, position: [0.0175, -0.025, 0.0]}
effects:
  - {type: viscosity}
  - {type: elasticity, anchors: [clamp], damping: 2.0e-3,
     cuts: [{t: 0.1, point: [0.0094, 0.0162, 0.0], radius: 0.0025}]}
  - {type: contact}
  - {type: inflow, material: blood, region: {min: [-0.031, -0.033, -0.005],
     max: [-0.028, -0.023, 0.005]}, direction: +x, speed: 0.1, amplitude: 0.5, period: 0.4}
  - {type: outflow, material: blood, region: {min: [0.005, -0.08, -0.01], max: [0.025, -0.047, 0.01]}}
  - {type: bleeding, material: blood, wall: wall, closed_by: [clamp], report_interval: 0.01,
     stop_after: 0.02}
probes:
  - {type: inflow_volume, name: volume_in}
  - {type: outflow_volume, name: volume_out}
  - {type: leaked_volume, name: leaked_volume}
  - {type: particle_count, name: blood_particles, material: blood}
  - {type: max_displacement, name: wall_displacement, material: wall}
  - {type: tool_wrench, name: arch_pusher, tool: arch_pusher}
  - {type: tool_wrench, name: side_pusher, tool: side_pusher}
  - {type: pressure_at, name: arch_pressure, point: [0.0, 0.013, 0.0]}
  - {type: max_density_error, name: max_density_error}
# The display surface of the blood (frames/surface_*.vtp, and surface/blood in the node).
output: {frame_interval: 0.02, vtu: true, probe_every: 5, surface: true}
