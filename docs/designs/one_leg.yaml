name: one_leg
root: body
assemblies:
  leg:
    parts: {hip: ax12a, knee: ax12a, knee_hub: hub, femur: beam_80, ankle_hub: hub, cell: load_cell, foot: foot}
    connections:
      - {from: hip.horn, to: knee.left, turn: 90}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {mount: hip.bottom}
parts:
  body: spine
  leg_fl: leg
connections:
  - {from: body.left_front, to: leg_fl.mount, turn: 180}
