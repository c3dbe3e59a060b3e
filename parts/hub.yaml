# A passive cube with a port on each face, for 90 degree bends and branches.
# Frame: origin at the cube centre.
name: hub
kind: structure
description: 24 mm cube, a port on each of its 6 faces
color: [0.80, 0.80, 0.82, 1.0]
bodies:
  main:
    mass: {value: 0.006, source: "estimate: scaled from Bioloid F-frames"}
    geometry:
      source: "estimate: 24 mm cube"
      shapes:
        - {box: [0.024, 0.024, 0.024], pos: [0, 0, 0]}
ports:
  px: {body: main, pos: [0.012, 0, 0], normal: [1, 0, 0], ref: [0, 0, 1]}
  nx: {body: main, pos: [-0.012, 0, 0], normal: [-1, 0, 0], ref: [0, 0, 1]}
  py: {body: main, pos: [0, 0.012, 0], normal: [0, 1, 0], ref: [0, 0, 1]}
  ny: {body: main, pos: [0, -0.012, 0], normal: [0, -1, 0], ref: [0, 0, 1]}
  pz: {body: main, pos: [0, 0, 0.012], normal: [0, 0, 1], ref: [1, 0, 0]}
  nz: {body: main, pos: [0, 0, -0.012], normal: [0, 0, -1], ref: [1, 0, 0]}
