# Half-sphere rubber foot (Tango Black, Shore A50), paper section III-A.1.
# Frame: origin at the centre of the flat face, the dome towards -z.
name: foot
kind: foot
description: half-sphere rubber foot
color: [0.05, 0.05, 0.05, 1.0]
bodies:
  main:
    mass: {value: 0.006, source: "estimate: 3.6 cm3 of rubber at 1.15 g/cm3 plus a 2 g connector insert"}
    geometry:
      source: "paper: half sphere; 12 mm radius (10-15 mm plausible, estimate)"
      shapes:
        - {hemisphere: {radius: 0.012}, pos: [0, 0, 0]}
contact:
  friction: {value: [1.0, 0.005, 0.0001], source: "estimate: rubber on a hard floor 0.8-1.2; small torsional and rolling terms"}
  solref: {value: [0.01, 1.0], source: "estimate: soft Shore A50 rubber; time constant 5x the 2 ms timestep"}
  solimp: {value: [0.9, 0.95, 0.001], source: "MuJoCo default impedance"}
ports:
  mount: {body: main, pos: [0, 0, 0], normal: [0, 0, 1], ref: [1, 0, 0]}
