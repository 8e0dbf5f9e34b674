# The box of box-before-wall.yaml with nothing behind it: about half of the
# desired view is the uniform background, whose pixels have depth +inf
# (docs/derivation.md s.8).
#   histvs servo --scene sim/scenes/box-before-nothing.yaml --distance 0.5 --depth exact
light:
  towards: [0.3, -0.5, -1]
  ambient: 0.3
surfaces:
  - kind: box
    name: box
    id: 1
    pose: [-0.03, 0.01, -0.025, 0, 0, 0.3]
    size: [0.2, 0.16, 0.23]
    texture: {kind: procedural, seed: 2, mapping: triplanar, scale: 1.0}
