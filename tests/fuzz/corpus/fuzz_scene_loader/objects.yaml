light:
  towards: [-0.4, -0.5, -1]
  ambient: 0.4
surfaces:
  - kind: plane
    name: floor
    size: [1.44, 1.032]
    texture: {kind: image, path: tiny.pgm}
  - kind: box
    name: box
    id: 1
    pose: [0.08, -0.05, -0.06, 0, 0, 0.4]
    size: [0.12, 0.12, 0.12]
    texture: {kind: procedural, seed: 2, width: 16, height: 16, mapping: triplanar, scale: 0.25}
  - kind: sphere
    name: ball
    id: 2
    pose: [-0.12, 0.08, -0.05, 0, 0, 0]
    radius: 0.05
    texture: {kind: procedural, seed: 3, width: 16, height: 16, mapping: triplanar, scale: 0.2}
  - kind: heightfield
    name: relief
    id: 3
    pose: [-0.1, -0.1, 0, 0, 0, 0]
    size: [0.16, 0.12]
    amplitude: 0.01
    frequency: 12
    cells_per_wavelength: 8
    texture: {kind: procedural, seed: 4, width: 16, height: 16, mapping: planar, scale: 0.3}
