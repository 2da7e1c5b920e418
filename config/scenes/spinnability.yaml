# Spinnability (section 5 of the chapter, Eq. 32-38, Fig. 7-9, Table 1): a viscoelastic block
# held at both ends by two grips (square cups, config/tools/grip.urdf) that are pulled apart;
# the fluid stretches into a thread, thins until a few particles form the neck, breaks
# (thread_break: event thread_broke with the stretch length), and both halves shrink back.
# 2,744 fluid particles (a 14 mm cube, l0 = 1 mm) as in the chapter; the grips have 4,440
# particles (the chapter: 5,007). The grips separate at 0.1 m/s (each moves at 0.05 m/s, 40 mm
# apart after 0.4 s); scripts/spinnability_table.py runs the chapter's speeds for each model
# (Table 1) by overriding the keyframes.
# Parameters of a spinnable polymer solution (the chapter gives none; a Boger-like solution of a
# long polymer in a viscous solvent, e.g. polyisobutylene in polybutene):
#  - density 1000 kg/m^3;
#  - solvent viscosity mu_s = 2 Pa s (material viscosity is kinematic: 2e-3 m^2/s). 0.01 Pa s
#    ejected particles from 40 ms; with tension in the pressure (below) 0.3 Pa s blew up at
#    45-70 ms and 2 Pa s is the least of those tried that is stable (1 Pa s: stable to the break);
#  - polymer (zero-shear) viscosity mu0 = 50 Pa s, relaxation time lambda = 0.5 s, so that the
#    modulus G = mu0 / lambda = 100 Pa and the Weissenberg number of the pull,
#    Wi = lambda v / gap = 0.5 s * 0.1 m/s / 4 mm = 12, is far above the coil-stretch value 0.5
#    (G = 1000 Pa, mu0 = 200 Pa s, lambda = 0.2 s blew up at 30-60 ms without the artificial
#    stress below; with it it breaks at 4.4 mm, as G = 100 Pa does, its middle still 5 mm wide);
#  - Giesekus alpha = 0.3 (0.1-0.5 is typical of polymer solutions: the larger, the more the
#    extensional stress saturates); Larson zeta = 0.05 with its modulus G = mu0 / lambda = 100 Pa
#    (zeta -> 0 is UCM; a small zeta keeps the strain hardening); PTT epsilon = 0.01;
#  - surface tension gamma = 0.04 N/m (an aqueous polymer solution).
# Numerics that a thread needs (each measured on this scene at l0 = 1.4 mm):
#  - the pressure may be negative (clamp_negative: false) and its gradient is the plain one
#    (minimum_pressure_gradient: false), with the mixed source (divergence + 0.005 density): a
#    stretched liquid column is in tension (its pressure is negative inside); with the clamp and
#    the repulsive minimum-pressure gradient the block cannot draw fluid in from its sides, its
#    interior falls below the surface threshold, and it tears between particle layers at ~10 mm
#    for every model. With the density source (relaxation 0.2) the tension blew up at 44 ms; a
#    density relaxation of 0.02 at 0.11 s of a slow pull (0.018 m/s), 0.005 lasts longer;
#  - the occupancy surface detector (pressure.surface_detector): the number density of a
#    stretched interior swings below 0.97 n0 and would hold interior particles at p = 0;
#  - the polymer stress pulls at free surfaces (viscoelasticity surface_traction: true): the
#    empty space carries no stress, so a stretched thread transmits its tension;
#  - Monaghan's artificial stress (viscoelasticity artificial_stress: 0.3): the symmetric form of
#    the stress divergence draws two particles that the tension pulls apart together the more,
#    the closer they are (the tensile instability). Without it the two middle layers of the
#    thread's free surface paired up across its middle plane (0.42 l0 apart at 0.17 s of the
#    0.018 m/s pull, while the flow was calm) and the run blew up at 0.18 s for every model, and
#    G = 1000 Pa blew up at 29 ms (a smaller step failed earlier: 20 ms at max_dt 1e-4); with it
#    both run through the break.
# Measured (README, spinnability): at l0 = 1.4 mm the block necks to a few particles and breaks
# at a stretch of 4.6-5.3 mm for every model and speed (the same for every model to within a
# time step); at l0 = 1 mm it narrows little and splits between its two middle particle layers
# at 3.9 mm; the chapter's long Larson threads are not reproduced (the break is a fracture of the
# particle lattice at a stretch ratio of about 2, before the models' nonlinear terms matter).
# Particle shifting (shifting: {method: fickian, coefficient: 0.2}, with bodies[0].jitter: 0.02
# to break the lattice's mirror symmetry) is not shipped: the block then necks to a thin thread
# and lasts longer (6.5 mm at l0 = 1.4 mm, 11 mm at 1 mm), but the models still break together
# (README, spinnability). The traction-free surface by pressure (viscoelasticity
# surface_traction: pressure, p = n.tau.n on the free surface) with the shifting lets the
# polymer lengthen the thread (28-31 mm at l0 = 1.4 mm, Newtonian 15.6 mm) but Giesekus still
# stretches 7-10 % farther than Larson, and the slow pull (0.018 m/s) blows up: not shipped.
# The model is Giesekus here; --set effects[1].model=larson or ptt.
# No gravity: the thread's weight (~3 mN) is small against its elastic tension.
name: spinnability
dimension: 3
spacing: 0.001
duration: 0.2
time_step: {mode: adaptive, max_dt: 0.001, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-6, surface_detector: occupancy,
           clamp_negative: false, minimum_pressure_gradient: false, source: mixed,
           relaxation: 0.005}
materials:
  polymer: {behaviour: fluid, density: 1000.0, viscosity: 2.0e-3}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: polymer, material: polymer, shape: box, min: [-0.007, -0.007, -0.007],
     max: [0.007, 0.007, 0.007]}
tools:
  - name: grip_left
    frame: grip_left_link
    material: steel
    urdf: {file: ../tools/grip.urdf, link: grip}
    layers: 3
    pose: {position: [-0.00705, 0.0, 0.0]}
    trajectory:
      - {t: 0.4, position: [-0.02705, 0.0, 0.0]}
  - name: grip_right
    frame: grip_right_link
    material: steel
    urdf: {file: ../tools/grip.urdf, link: grip}
    layers: 3
    pose: {position: [0.00705, 0.0, 0.0], orientation: [0.0, 0.0, 1.0, 0.0]}
    trajectory:
      - {t: 0.4, position: [0.02705, 0.0, 0.0], orientation: [0.0, 0.0, 1.0, 0.0]}
effects:
  - {type: viscosity}
  - {type: viscoelasticity, model: giesekus, relaxation_time: 0.5, polymer_viscosity: 50.0,
     alpha: 0.3, zeta: 0.05, modulus: 100.0, epsilon: 0.01, formulation: log_conformation,
     surface_traction: true, artificial_stress: 0.3}
  - {type: surface_tension, coefficient: 0.04, materials: [polymer]}
  - {type: thread_break, material: polymer, tools: [grip_left, grip_right]}
probes:
  - {type: min_coordinate, name: thread_min_x, material: polymer, axis: x}
  - {type: max_coordinate, name: thread_max_x, material: polymer, axis: x}
  - {type: tool_wrench, name: grip_right, tool: grip_right}
  - {type: particle_count, name: polymer_particles, material: polymer}
output: {frame_interval: 0.01, vtu: true, probe_every: 10}
