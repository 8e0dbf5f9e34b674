light:                          # optional
  towards: [0.3, -0.5, -1]
  ambient: 0.3
surfaces:
  - kind: plane
    name: floor
    size: [1.44, 1.032]
    texture: {kind: image, path: tiny.pgm}
  - kind: box
    id: 1
    pose: [0, 0, -0.125, 0, 0, 0.4]
    size: [0.25, 0.25, 0.25]
    texture: {kind: procedural, seed: 2, mapping: triplanar, scale: 0.25}
  - kind: sphere
    pose: [0.3, 0.2, -0.1, 0, 0, 0]
    radius: 0.1
  - kind: heightfield
    pose: [-0.4, 0.3, 0, 0, 0, 0]
    size: [0.4, 0.3]
    amplitude: 0.01
    frequency: 8
  - kind: mesh
    path: tri.obj
    scale: 0.001
    texture: {kind: image, path: tiny.pgm, mapping: uv}
