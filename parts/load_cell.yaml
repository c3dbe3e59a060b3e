# 3-axis load cell (LCT LAN-X1). No public datasheet was found: size and mass are
# estimates. Frame: origin at the sensing plane between the two halves, z along
# the cell axis (+z towards the 'top' port). The force site sits at the origin.
name: load_cell
kind: load_cell
description: 3-axis load cell with a force site between its two halves
color: [0.70, 0.72, 0.75, 1.0]
bodies:
  top:
    mass: {value: 0.006, source: "estimate: small aluminium 3-axis cell, 12 g in all"}
    geometry:
      source: "estimate: 20 mm diameter, 20 mm tall in all"
      shapes:
        - {cylinder: {radius: 0.010, length: 0.010}, axis: z, pos: [0, 0, 0.005]}
  bottom:
    mass: {value: 0.006, source: "estimate: small aluminium 3-axis cell, 12 g in all"}
    geometry:
      source: "estimate: 20 mm diameter, 20 mm tall in all"
      shapes:
        - {cylinder: {radius: 0.010, length: 0.010}, axis: z, pos: [0, 0, -0.005]}
sensor:
  body: bottom
  site: [0, 0, 0]
ports:
  top:    {body: top, pos: [0, 0, 0.010], normal: [0, 0, 1], ref: [1, 0, 0]}
  bottom: {body: bottom, pos: [0, 0, -0.010], normal: [0, 0, -1], ref: [1, 0, 0]}
