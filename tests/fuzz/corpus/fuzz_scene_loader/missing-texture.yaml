surfaces:
  - kind: sphere
    radius: 0.1
    texture: {kind: image, path: missing.png}
