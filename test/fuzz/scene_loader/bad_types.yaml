name: [1, 2]
dimension: two
spacing: -1
materials: {water: {behaviour: fluid, density: abc}}
bodies: {name: x}
effects: 3
