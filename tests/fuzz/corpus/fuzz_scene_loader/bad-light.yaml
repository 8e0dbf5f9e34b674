light: {towards: [0, 0, 0]}
surfaces: [{kind: plane, size: [1, 1], colour: red}]
