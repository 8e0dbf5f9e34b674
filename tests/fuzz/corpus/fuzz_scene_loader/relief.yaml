# sim/scenes/relief.yaml with a small procedural texture
surfaces:
  - kind: heightfield
    name: relief
    size: [1.44, 1.032]
    amplitude: 0.04
    frequency: 2.5
    cells_per_wavelength: 16
    texture: {kind: procedural, width: 40, height: 30}
