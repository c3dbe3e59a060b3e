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
  resolution: {value: 0.005113, source: "e-manual: 1024 position units over 300 deg = 0.293 deg; also the unit of the compliance margin and slope"}
  stall_torque: {value: 1.5, source: "e-manual: 1.5 N m at 12 V"}
  no_load_speed: {value: 6.18, source: "e-manual: 59 rpm at 12 V"}
  kp: {value: 9.2, source: "derived: 1.5 N m over the default compliance slope 32 x 0.00512 rad (the exported models' gain; the simulation takes it from each period's compliance setting)"}
  load_friction: {value: 0.0, source: "identified: 0 fits the real AX-12A's step recordings best (benchmarks/identify_servo.py; arXiv 2410.08650 model M3)"}
  damping: {value: 0.192, source: "identified: the real AX-12A's step recordings (benchmarks/identify_servo.py, docs/physics.md); 1.5 N m over it is 7.8 rad/s, the recorded full-command speeds 6.3-7.5 against the datasheet's 6.2"}
  armature: {value: 0.007, source: "identified: the real AX-12A's step recordings (benchmarks/identify_servo.py; horn, rotor and whatever the horn carried, which is not documented); a rotor of about 1e-7 kg m2 through the 254:1 gearbox gives 0.0065 (estimate)"}
  frictionloss: {value: 0.054, source: "identified: the real AX-12A's step recordings (benchmarks/identify_servo.py, docs/physics.md: the rest positions inside margins 5-50 fix it); the Dynamixel MX-64/MX-106 gearboxes' 0.1 N m (Menagerie dynamixel_2r) and the XL-320's 0.030 (Rhoban/bam) on either side"}
ports:
  horn:   {body: horn, pos: [0, 0.0135, 0.024], normal: [0, 0, 1], ref: [0, 1, 0]}
  back:   {body: case, pos: [0, 0.0135, -0.020], normal: [0, 0, -1], ref: [0, 1, 0]}
  bottom: {body: case, pos: [0, -0.025, 0], normal: [0, -1, 0], ref: [0, 0, 1]}
  left:   {body: case, pos: [-0.016, 0, 0], normal: [-1, 0, 0], ref: [0, 0, 1]}
  right:  {body: case, pos: [0.016, 0, 0], normal: [1, 0, 0], ref: [0, 0, 1]}
