# yaml-language-server: $schema=../design.schema.json
# Worked example 2 of docs/designing.md: six legs from nested sub-assemblies.
name: sixleg
forward: +x
root: body
assemblies:
  shank:                        # below the knee's horn: femur, load cell, foot
    parts: &shank_parts {knee_hub: hub, femur: beam_80, ankle_hub: hub, cell: load_cell, foot: foot}
    connections:
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {top: knee_hub.nx}
  shank_mirrored:
    parts: *shank_parts
    connections:
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.nx, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {top: knee_hub.nx}
  leg:                          # a sub-assembly that holds another one
    parts: {hip: ax12a, knee: ax12a, shank: shank}
    connections:
      - {from: hip.horn, to: knee.left, turn: 90}
      - {from: knee.horn, to: shank.top}
    ports: {mount: hip.bottom}
  leg_mirrored:
    parts: {hip: ax12a, knee: ax12a, shank: shank_mirrored}
    connections:
      - {from: hip.horn, to: knee.right, turn: 270}
      - {from: knee.horn, to: shank.top}
    ports: {mount: hip.bottom}
parts:
  body: spine_long
  leg_l1: leg
  leg_l2: leg
  leg_l3: leg_mirrored
  leg_r1: leg_mirrored
  leg_r2: leg_mirrored
  leg_r3: leg
connections:
  - {from: body.left_front, to: leg_l1.mount, turn: 180}
  - {from: body.left_mid, to: leg_l2.mount, turn: 180}
  - {from: body.left_rear, to: leg_l3.mount, turn: 180}
  - {from: body.right_front, to: leg_r1.mount, turn: 180}
  - {from: body.right_mid, to: leg_r2.mount, turn: 180}
  - {from: body.right_rear, to: leg_r3.mount, turn: 180}
