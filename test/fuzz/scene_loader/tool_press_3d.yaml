# 3D tool press: the URDF probe (config/tools/probe.urdf, ball tip) is pushed into a small water
# tank and pulled out again. Its geometry comes from the URDF's collision shapes.
name: tool_press_3d
dimension: 3
spacing: 0.004
duration: 0.6
time_step: {mode: adaptive, max_dt: 0.0005, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-6}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0, 0.0], max: [0.048, 0.048, 0.032]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0, 0.0], max: [0.048, 0.048, 0.06],
     fill: hollow, open: [+z]}
tools:
  - name: probe
    frame: probe_link
    material: steel
    urdf: {file: ../tools/probe.urdf, link: probe_link}
    pose: {position: [0.024, 0.024, 0.04]}
    max_speed: 1.0
    trajectory:
      - {t: 0.1, position: [0.024, 0.024, 0.034]}
      - {t: 0.3, position: [0.024, 0.024, 0.018]}
      - {t: 0.4, position: [0.024, 0.024, 0.018]}
      - {t: 0.55, position: [0.024, 0.024, 0.04]}
effects:
  - {type: gravity, g: [0.0, 0.0, -9.81]}
  - {type: viscosity}
probes:
  - {type: tool_wrench, name: probe, tool: probe}
  - {type: kinetic_energy, name: kinetic_energy, material: water}
output: {frame_interval: 0.05, vtu: true, probe_every: 20}
