# The paper's male-female-male connector (section III-A.1). Not a kit part: two
# male halves lock in 90 degree steps under a female cuff held by one screw.
# Every connection between two ports is one connector: its length separates the
# two port faces and its mass is added once per connection.
name: connector
kind: connector
description: male-female-male connector, 90 degree locking steps
color: [0.85, 0.45, 0.10, 1.0]
length: {value: 0.010, source: "estimate: two 5 mm male halves under the cuff"}
bodies:
  main:
    mass: {value: 0.004, source: "estimate: 3D-printed PLA cuff and two male halves"}
    geometry:
      source: "estimate: 20 mm cuff diameter"
      shapes:
        - {cylinder: {radius: 0.010, length: 0.010}, axis: z, pos: [0, 0, 0.005]}
