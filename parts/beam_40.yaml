# A straight passive beam, 40 mm long, with ports at both ends and on its four
# sides at mid-length. Frame: origin at the centre, z along the beam.
name: beam_40
kind: structure
description: straight beam, 40 mm, 6 ports
color: [0.80, 0.80, 0.82, 1.0]
bodies:
  main:
    mass: {value: 0.005, source: "estimate: scaled from Bioloid F3 (3.2 g) and F2 (7.3 g) frames"}
    geometry:
      source: "estimate: 20 x 20 mm section, 40 mm long"
      shapes:
        - {box: [0.020, 0.020, 0.040], pos: [0, 0, 0]}
ports:
  end_a: {body: main, pos: [0, 0, -0.02], normal: [0, 0, -1], ref: [1, 0, 0]}
  end_b: {body: main, pos: [0, 0, 0.02], normal: [0, 0, 1], ref: [1, 0, 0]}
  side_px: {body: main, pos: [0.010, 0, 0], normal: [1, 0, 0], ref: [0, 0, 1]}
  side_nx: {body: main, pos: [-0.010, 0, 0], normal: [-1, 0, 0], ref: [0, 0, 1]}
  side_py: {body: main, pos: [0, 0.010, 0], normal: [0, 1, 0], ref: [0, 0, 1]}
  side_ny: {body: main, pos: [0, -0.010, 0], normal: [0, -1, 0], ref: [0, 0, 1]}
