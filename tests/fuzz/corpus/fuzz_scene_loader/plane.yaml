surfaces:
  - kind: plane
    name: floor
    size: [0.4, 0.3]
    texture: {kind: procedural, seed: 3, width: 32, height: 24}
