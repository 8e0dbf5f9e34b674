surfaces:
  - kind: plane
    size: [0.4, -0.3]
