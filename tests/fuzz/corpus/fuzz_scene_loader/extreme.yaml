surfaces:
  - {kind: box, size: [0.1, 0.1, 0.1], pose: [0, 0, 0, 3.14159, 0, 0], texture: {kind: procedural, seed: 4294967295, width: 2, height: 2, mapping: planar, scale: 1e-9}}
