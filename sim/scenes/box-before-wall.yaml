# A textured box 0.36-0.59 m from the desired camera before the Klimt image
# on a wall at 2 m: depth jumps of 3.4-5.6x at its silhouette (issue 14).
#   histvs servo --scene sim/scenes/box-before-wall.yaml --distance 0.5 --depth exact
light:
  towards: [0.3, -0.5, -1]
  ambient: 0.3
surfaces:
  - kind: plane
    name: wall
    pose: [0, 0, 1.5, 0, 0, 0]
    size: [2.4, 1.8]
    texture: {kind: image, path: /usr/share/visp-images-data/ViSP-images/Klimt/Klimt.pgm}
  - kind: box
    name: box
    id: 1
    pose: [-0.03, 0.01, -0.025, 0, 0, 0.3]
    size: [0.2, 0.16, 0.23]
    texture: {kind: procedural, seed: 2, mapping: triplanar, scale: 1.0}
