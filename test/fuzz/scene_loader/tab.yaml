name: x
dimension: 3
spacing: 0.01
	materials: {}
