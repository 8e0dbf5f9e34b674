surfaces:
  - kind: plane
    size: [1, 1
