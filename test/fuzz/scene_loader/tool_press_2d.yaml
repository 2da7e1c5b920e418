# 2D tool press: a rectangular probe (a kinematic tool) is pushed down into a water tank, holds,
# and is pulled out. The tool's wrench is the reaction of the water's pressure on its particles.
# mps_run follows the trajectory below; the ROS node takes the probe's pose from tf or a topic.
name: tool_press_2d
dimension: 2
spacing: 0.01
duration: 1.5
time_step: {mode: adaptive, max_dt: 0.0005, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-8}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.3, 0.15]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.3, 0.3], fill: hollow,
     open: [+y]}
tools:
  - name: probe
    frame: probe_link
    material: steel
    shape: box            # in the tool frame: the probe's tip is at y = 0
    min: [-0.02, 0.0]
    max: [0.02, 0.1]
    pose: {position: [0.15, 0.2]}
    max_speed: 2.0
    trajectory:           # approach, press, hold, release
      - {t: 0.3, position: [0.15, 0.16]}
      - {t: 0.7, position: [0.15, 0.08]}
      - {t: 1.0, position: [0.15, 0.08]}
      - {t: 1.4, position: [0.15, 0.2]}
effects:
  - {type: gravity, g: [0.0, -9.81]}
  - {type: viscosity}
probes:
  - {type: tool_wrench, name: probe, tool: probe}
  - {type: max_coordinate, name: surface_y, material: water, axis: y}
  - {type: kinetic_energy, name: kinetic_energy, material: water}
  - {type: max_density_error, name: max_density_error}
output: {frame_interval: 0.05, vtu: true, probe_every: 20}
