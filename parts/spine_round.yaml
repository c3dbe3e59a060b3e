# A round central body for radially symmetric robots: the same electronics as
# 'spine' on an octagonal plate with 8 radial ports, 45 degrees apart. Frame:
# x forward (port 'p0'), y left, z up; port pK points at K x 45 degrees
# counter-clockwise from x.
name: spine_round
kind: body
description: round central body with board, IMU and battery; 8 radial ports
color: [0.20, 0.35, 0.70, 1.0]
bodies:
  main:
    mass: {value: 0.210, source: "estimate: as 'spine' with a larger 180 mm plate"}
    geometry:
      source: "estimate: 180 mm plate, 6 mm thick; battery 78 x 38 x 28 mm (vendor listings)"
      shapes:
        - {cylinder: {radius: 0.090, length: 0.006}, axis: z, pos: [0, 0, 0]}
        - {box: [0.078, 0.038, 0.028], pos: [0, 0, 0.017]}
imu: {body: main, pos: [0, 0, 0.033]}
ports:
  p0: {body: main, pos: [0.090, 0, 0], normal: [1, 0, 0], ref: [0, 0, 1]}
  p1: {body: main, pos: [0.0636396, 0.0636396, 0], normal: [0.7071068, 0.7071068, 0], ref: [0, 0, 1]}
  p2: {body: main, pos: [0, 0.090, 0], normal: [0, 1, 0], ref: [0, 0, 1]}
  p3: {body: main, pos: [-0.0636396, 0.0636396, 0], normal: [-0.7071068, 0.7071068, 0], ref: [0, 0, 1]}
  p4: {body: main, pos: [-0.090, 0, 0], normal: [-1, 0, 0], ref: [0, 0, 1]}
  p5: {body: main, pos: [-0.0636396, -0.0636396, 0], normal: [-0.7071068, -0.7071068, 0], ref: [0, 0, 1]}
  p6: {body: main, pos: [0, -0.090, 0], normal: [0, -1, 0], ref: [0, 0, 1]}
  p7: {body: main, pos: [0.0636396, -0.0636396, 0], normal: [0.7071068, -0.7071068, 0], ref: [0, 0, 1]}
