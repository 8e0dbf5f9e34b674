surfaces:
  - kind: cube
    size: [1, 1]
