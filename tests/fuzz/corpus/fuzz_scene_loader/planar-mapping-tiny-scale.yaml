surfaces:
  - kind: plane
    size: [0.4, 0.3]
    texture: {kind: procedural, width: 2, height: 2, mapping: planar, scale: 1e-90}
