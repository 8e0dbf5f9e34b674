# A sinusoidal relief of 4 cm amplitude over the Klimt image: its mean plane
# is z = 0, so the paper's constant depth is the camera's distance to it.
#   histvs servo --scene sim/scenes/relief.yaml --distance 0.8
surfaces:
  - kind: heightfield
    name: relief
    size: [1.44, 1.032]
    amplitude: 0.04
    frequency: 2.5
    texture: {kind: image, path: /usr/share/visp-images-data/ViSP-images/Klimt/Klimt.pgm}
