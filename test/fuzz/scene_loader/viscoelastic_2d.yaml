name: ve
dimension: 2
spacing: 0.0025
domain: {min: [0.0, 0.0], max: [0.05, 0.05], periodic: [x, y]}
materials:
  polymer: {behaviour: fluid, density: 1000, viscosity: 1.0e-4}
bodies:
  - {name: fluid, material: polymer, shape: box, min: [0.0, 0.0], max: [0.05, 0.05]}
effects:
  - {type: viscosity, no_slip: wall_velocity}
  - {type: viscoelasticity, model: giesekus, relaxation_time: 0.5, polymer_viscosity: 1.0,
     alpha: 0.3, formulation: log_conformation}
probes:
  - {type: kinetic_energy, name: ke}
