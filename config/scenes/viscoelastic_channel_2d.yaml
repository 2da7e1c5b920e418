# Start-up channel flow of an Oldroyd-B fluid at a high Weissenberg number (viscoelastic effect,
# section 5): the hard case of the log-conformation formulation (stability_viscoelastic_channel).
# A 20 mm wide channel between two walls, periodic along x (12 mm), full of fluid at rest, driven
# from t = 0 by a body force g = 0.2 m/s^2 along x.
#  - Fluid: solvent nu_s = 1e-4 m^2/s (0.1 Pa s), polymer mu0 = 0.9 Pa s with lambda = 100 s,
#    so G = mu0 / lambda = 9 mPa: over the 4 s run the polymer is an elastic network that the
#    solvent's flow shears to strains of 100 and more.
#  - Weissenberg number lambda U / h = 1000, U = g h^2 / (2 nu_s) = 0.1 m/s the solvent's
#    centreline speed, h = 10 mm.
#  - Particle shifting (Fickian, A = 0.1) on a lattice jittered by 0.02 l0: the shift's Taylor
#    step (particle_shifting.hpp) is the one place where a particle method interpolates the
#    polymer state, as an Eulerian method does every step.
# In this unidirectional flow the exact conformation keeps c_yy = 1 and det c >= 1 (so its least
# eigenvalue stays above 1 / tr c, ~1e-3 at the wall), and the velocity and c follow a 1D PDE
# that the test integrates independently. With formulation: stress the Taylor step makes c
# indefinite (least eigenvalue -18 by 4 s); with log_conformation (this file) it stays positive
# definite. docs/viscoelasticity.md has the hard case.
name: viscoelastic_channel_2d
dimension: 2
spacing: 0.001
domain: {min: [0.0, -0.016], max: [0.012, 0.016], periodic: [x]}
duration: 4.0
time_step: {mode: adaptive, max_dt: 1.0e-3, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-8}
shifting: {method: fickian, coefficient: 0.1}
materials:
  fluid: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-4}
  wall: {behaviour: fixed_wall}
bodies:
  - {name: fluid, material: fluid, shape: box, min: [0.0, -0.01], max: [0.012, 0.01],
     jitter: 0.02}
  # A fixed_wall box puts its wall and dummy layers outside the box; open in x, it is two plates.
  - {name: walls, material: wall, shape: box, min: [0.0, -0.01], max: [0.012, 0.01],
     open: [-x, +x]}
effects:
  - {type: gravity, g: [0.2, 0.0]}
  - {type: viscosity}
  - {type: viscoelasticity, model: ucm, relaxation_time: 100.0, polymer_viscosity: 0.9,
     formulation: log_conformation}
probes:
  - {type: kinetic_energy, name: kinetic_energy, material: fluid}
output: {frame_interval: 0.25, vtu: true, probe_every: 20}
