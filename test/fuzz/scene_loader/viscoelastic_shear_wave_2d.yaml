# A decaying shear wave of an Oldroyd-B fluid (viscoelastic effect, section 5): a periodic 10 cm
# box of polymer solution, solvent nu_s = 1e-4 m^2/s (0.1 Pa s), UCM polymer stress with
# lambda = 0.5 s and mu0 = 1 Pa s. Started with u_x = A0 sin(2 pi y / L) (mps_accuracy and
# validation_viscoelastic_shear_wave set it; the file alone starts at rest), the wave swings
# back as an elastic shear wave (period 2.3 s) instead of decaying as a Newtonian fluid would;
# its amplitude follows a 2x2 ODE exactly (see the test). The reference problem of the
# viscoelastic rows in the accuracy report.
name: viscoelastic_shear_wave_2d
dimension: 2
spacing: 0.0025
duration: 2.0
time_step: {mode: fixed, dt: 0.005}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-10}
materials:
  polymer: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-4}
bodies:
  - {name: fluid, material: polymer, shape: box, min: [0.0, 0.0], max: [0.1, 0.1]}
domain: {min: [0.0, 0.0], max: [0.1, 0.1], periodic: [x, y]}
effects:
  - {type: viscosity, no_slip: wall_velocity}
  - {type: viscoelasticity, model: ucm, relaxation_time: 0.5, polymer_viscosity: 1.0,
     formulation: stress}
probes:
  - {type: kinetic_energy, name: kinetic_energy, material: polymer}
output: {frame_interval: 0.1, vtu: true, probe_every: 10}
