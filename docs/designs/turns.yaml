name: turns
root: body
assemblies:
  lower_leg:
    parts: {knee: ax12a, knee_hub: hub, femur: beam_80, ankle_hub: hub, cell: load_cell, foot: foot}
    connections:
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {mount: knee.left}
parts:
  body: spine_long
  hip_0: ax12a
  hip_90: ax12a
  hip_180: ax12a
  hip_270: ax12a
  leg_0: lower_leg
  leg_90: lower_leg
  leg_180: lower_leg
  leg_270: lower_leg
connections:
  - {from: body.left_rear, to: hip_0.bottom, turn: 180}
  - {from: body.left_front, to: hip_90.bottom, turn: 180}
  - {from: body.right_rear, to: hip_180.bottom, turn: 180}
  - {from: body.right_front, to: hip_270.bottom, turn: 180}
  - {from: hip_0.horn, to: leg_0.mount, turn: 0}
  - {from: hip_90.horn, to: leg_90.mount, turn: 90}
  - {from: hip_180.horn, to: leg_180.mount, turn: 180}
  - {from: hip_270.horn, to: leg_270.mount, turn: 270}
