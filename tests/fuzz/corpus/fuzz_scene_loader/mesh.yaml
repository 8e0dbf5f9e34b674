surfaces:
  - kind: mesh
    path: tri.obj
    scale: 2
    texture: {kind: image, path: tiny.pgm, mapping: uv}
  - kind: mesh
    pose: [0, 0, -0.05, 0.3, 0, 0]
    path: quad.obj
    texture: {kind: procedural, width: 8, height: 8, mapping: triplanar, scale: 0.1}
