# Robotis Dynamixel AX-12A servo. Frame: origin at the case centre; x across the
# 32 mm width, y along the 50 mm height (+y towards the horn end), z along the
# 40 mm depth (+z is the horn face). SI units throughout.
name: ax12a
kind: servo
description: Dynamixel AX-12A servo, case and horn joined by a revolute joint
color: [0.15, 0.15, 0.17, 1.0]
bodies:
  case:
    mass: {value: 0.0526, source: "Robotis e-manual: 54.6 g servo, less the 2.0 g horn (estimate)"}
    geometry:
      source: "32 x 50 x 40 mm case, Robotis e-manual; Webots BioloidDog proto"
      shapes:
        - {box: [0.032, 0.050, 0.040], pos: [0, 0, 0]}
  horn:
    mass: {value: 0.0020, source: "estimate: aluminium horn of 22 mm diameter"}
    geometry:
      source: "estimate: 22 mm horn disc, 4 mm thick, on the 13.5 mm off-centre axis"
      shapes:
        - {cylinder: {radius: 0.011, length: 0.004}, axis: z, pos: [0, 0.0135, 0.022]}
servo:
  axis: [0, 0, 1]
  point: {value: [0, 0.0135, 0], source: "horn axis 13.5 mm off the case centre along the 50 mm side (Webots proto, Roblibs model.sdf)"}
  range: {value: [-2.618, 2.618], source: "e-manual: 0-300 deg about the 150 deg centre"}
  resolution: {value: 0.005061, source: "e-manual: 1024 steps over 300 deg = 0.29 deg"}
  stall_torque: {value: 1.5, source: "e-manual: 1.5 N m at 12 V"}
  no_load_speed: {value: 6.18, source: "e-manual: 59 rpm at 12 V"}
  kp: {value: 9.2, source: "derived: 1.5 N m over the default compliance slope 32 x 0.00512 rad"}
  damping: {value: 0.24, source: "derived: stall torque / no-load speed (back-EMF); matches Menagerie OP3"}
  armature: {value: 0.002, source: "estimate: makes a 60 deg step reach 90 % in 0.16 s as the datasheet speed implies"}
  frictionloss: {value: 0.03, source: "estimate: Rhoban/bam identified XL-320 dry friction 0.030 N m"}
ports:
  horn:   {body: horn, pos: [0, 0.0135, 0.024], normal: [0, 0, 1], ref: [0, 1, 0]}
  back:   {body: case, pos: [0, 0.0135, -0.020], normal: [0, 0, -1], ref: [0, 1, 0]}
  bottom: {body: case, pos: [0, -0.025, 0], normal: [0, -1, 0], ref: [0, 0, 1]}
  left:   {body: case, pos: [-0.016, 0, 0], normal: [-1, 0, 0], ref: [0, 0, 1]}
  right:  {body: case, pos: [0.016, 0, 0], normal: [1, 0, 0], ref: [0, 0, 1]}
