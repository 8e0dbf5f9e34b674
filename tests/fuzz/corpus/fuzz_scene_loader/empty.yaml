surfaces: []
