# Spinnability (section 5 of the chapter, Eq. 32-38, Fig. 7-9, Table 1): a viscoelastic block
# held at both ends by two grips (square cups, config/tools/grip.urdf) that are pulled apart;
# the fluid stretches into a thread, thins until a few particles form the neck, breaks
# (thread_break: event thread_broke with the stretch length), and both halves shrink back.
# 2,744 fluid particles (a 14 mm cube, l0 = 1 mm) as in the chapter; the grips have 4,440
# particles (the chapter: 5,007). The grips separate at 0.1 m/s (each moves at 0.05 m/s, 100 mm
# apart after 1 s); scripts/figures/spinnability_table.py runs the chapter's speeds for each model
# (Table 1) by overriding the keyframes. The model is Giesekus here; a model takes only its own
# keys, so Larson is --set effects[1].model=larson --set effects[1].alpha=~ --set
# effects[1].zeta=0.01 --set effects[1].modulus=20.0 (G = mu0 / lambda), and PTT
# --set effects[1].model=ptt --set effects[1].alpha=~ --set effects[1].epsilon=0.01.
# docs/viscoelasticity.md says what each choice below is for.
# Measured (Giesekus, mps_run --stop-after thread_broke:0.03): at this file's l0 = 1 mm the thread
# necks to 1-2 particles and breaks at 85.1 mm (0.851 s); at l0 = 1.4 mm (--set spacing=0.0014)
# at 33.7 mm.
# The fluid (the chapter gives no parameters): a Boger fluid, a dilute long polymer in a viscous
# solvent (e.g. polyisobutylene in polybutene), one fluid described by three models:
#  - density 1000 kg/m^3; solvent mu_s = 2 Pa s (material viscosity is kinematic: 2e-3 m^2/s);
#  - polymer mu0 = 10 Pa s, lambda = 0.5 s, so G = mu0 / lambda = 20 Pa (mu_p / mu_s = 5) and
#    the pull's Weissenberg number lambda v / gap = 0.5 s * 0.1 m/s / 4 mm = 12;
#  - the models' nonlinear parameters, each in its usual range: Giesekus alpha = 0.5 (the
#    extensional viscosity saturates at 2 mu0 / alpha: little strain hardening), Larson
#    zeta = 0.01 with G = 20 Pa (the stress saturates at 3 G / zeta: a long, extensible chain),
#    PTT epsilon = 0.01 (saturates near 2 Wi G / epsilon);
#  - surface tension gamma = 0.04 N/m (an aqueous polymer solution).
# Numerics that a thread needs:
#  - a stretched liquid is in tension: negative pressure (clamp_negative: false), the plain
#    gradient (minimum_pressure_gradient: false), the mixed source (divergence + 0.005 density),
#    the occupancy surface detector (a stretched interior's number density swings below 0.97 n0);
#  - the traction-free surface (viscoelasticity surface_traction: pressure): the surface
#    pressure is n.tau.n, so the polymer's tension does not squeeze the neck;
#  - Monaghan's artificial stress (artificial_stress: 0.3) against the tensile instability;
#  - particle shifting (Fickian, A = 0.2) with a jitter of 0.02 l0 that breaks the lattice's
#    mirror symmetry: the particles rearrange as the thread thins instead of parting in layers;
#  - collision.wall_push_out: a fluid particle in tension drawn inside a grip particle's
#    collision distance is moved out (the slow pulls blew up without it).
# No gravity: the thread's weight (~3 mN) is small against its elastic tension.
name: spinnability
dimension: 3
spacing: 0.001
duration: 1.0
time_step: {mode: adaptive, max_dt: 0.001, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-6, surface_detector: occupancy,
           clamp_negative: false, minimum_pressure_gradient: false, source: mixed,
           relaxation: 0.005}
collision: {wall_push_out: true}
shifting: {method: fickian, coefficient: 0.2}
materials:
  polymer: {behaviour: fluid, density: 1000.0, viscosity: 2.0e-3}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: polymer, material: polymer, shape: box, min: [-0.007, -0.007, -0.007],
     max: [0.007, 0.007, 0.007], jitter: 0.02}
tools:
  - name: grip_left
    frame: grip_left_link
    material: steel
    urdf: {file: ../tools/grip.urdf, link: grip}
    layers: 3
    pose: {position: [-0.00705, 0.0, 0.0]}
    trajectory:
      - {t: 1.0, position: [-0.05705, 0.0, 0.0]}
  - name: grip_right
    frame: grip_right_link
    material: steel
    urdf: {file: ../tools/grip.urdf, link: grip}
    layers: 3
    pose: {position: [0.00705, 0.0, 0.0], orientation: [0.0, 0.0, 1.0, 0.0]}
    trajectory:
      - {t: 1.0, position: [0.05705, 0.0, 0.0], orientation: [0.0, 0.0, 1.0, 0.0]}
effects:
  - {type: viscosity}
  - {type: viscoelasticity, model: giesekus, relaxation_time: 0.5, polymer_viscosity: 10.0,
     alpha: 0.5, formulation: log_conformation,
     surface_traction: pressure, artificial_stress: 0.3}
  - {type: surface_tension, coefficient: 0.04, materials: [polymer]}
  - {type: thread_break, material: polymer, tools: [grip_left, grip_right]}
probes:
  - {type: min_coordinate, name: thread_min_x, material: polymer, axis: x}
  - {type: max_coordinate, name: thread_max_x, material: polymer, axis: x}
  - {type: tool_wrench, name: grip_right, tool: grip_right}
  - {type: neck_area, name: neck_area, material: polymer, tools: [grip_left, grip_right]}
  - {type: particle_count, name: polymer_particles, material: polymer}
output: {frame_interval: 0.01, vtu: true, probe_every: 10}
