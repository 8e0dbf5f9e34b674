surfaces:
  - kind: heightfield
    size: [1, 1]
    amplitude: 0.1
    frequency: 1000
