# The long central body for hexapods (paper Fig. 1b; the "spinal cord", III-A.4):
# OpenCM9.04 board, IMU, Bluetooth module and a 3S LiPo on a frame plate. Frame: x forward, y left,
# z up, origin at the plate centre. Side ports face straight out, 100 mm apart.
name: spine_long
kind: body
description: long central body for six legs, with board, IMU and battery; 8 ports
color: [0.20, 0.35, 0.70, 1.0]
bodies:
  main:
    mass: {value: 0.235, source: "estimate: as spine, with 35 g more frame plate"}
    geometry:
      source: "estimate: 240 x 80 x 6 mm plate; battery 78 x 38 x 28 mm (vendor listings); board 66.5 x 27 mm (e-manual)"
      shapes:
        - {box: [0.240, 0.080, 0.006], pos: [0, 0, 0]}
        - {box: [0.078, 0.038, 0.028], pos: [0, 0, 0.017]}
        - {box: [0.0665, 0.027, 0.004], pos: [0, 0, -0.005]}
imu: {body: main, pos: [0, 0, 0.033]}
ports:
  front:       {body: main, pos: [0.120, 0, 0], normal: [1, 0, 0], ref: [0, 0, 1]}
  rear:        {body: main, pos: [-0.120, 0, 0], normal: [-1, 0, 0], ref: [0, 0, 1]}
  left_front:  {body: main, pos: [0.100, 0.040, 0], normal: [0, 1, 0], ref: [0, 0, 1]}
  left_mid:    {body: main, pos: [0, 0.040, 0], normal: [0, 1, 0], ref: [0, 0, 1]}
  left_rear:   {body: main, pos: [-0.100, 0.040, 0], normal: [0, 1, 0], ref: [0, 0, 1]}
  right_front: {body: main, pos: [0.100, -0.040, 0], normal: [0, -1, 0], ref: [0, 0, 1]}
  right_mid:   {body: main, pos: [0, -0.040, 0], normal: [0, -1, 0], ref: [0, 0, 1]}
  right_rear:  {body: main, pos: [-0.100, -0.040, 0], normal: [0, -1, 0], ref: [0, 0, 1]}
