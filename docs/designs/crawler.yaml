# yaml-language-server: $schema=../design.schema.json
# Worked example 1 of docs/designing.md: a quadruped of four two-servo legs.
name: crawler
forward: +x
root: body
assemblies:
  leg:                          # hip on the body, knee on the hip's horn, shank down to the foot
    parts: &leg_parts
      hip: ax12a
      knee: ax12a
      knee_hub: hub
      femur: beam_80
      ankle_hub: hub
      cell: load_cell
      foot: foot
    connections:
      - {from: hip.horn, to: knee.left, turn: 90}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {mount: hip.bottom}
  leg_mirrored:                 # its mirror image: knee by its other side, cell on the hub's other face
    parts: *leg_parts
    connections:
      - {from: hip.horn, to: knee.right, turn: 270}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.nx, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {mount: hip.bottom}
parts:
  body: spine
  leg_fl: leg
  leg_fr: leg_mirrored
  leg_rl: leg_mirrored
  leg_rr: leg
connections:
  - {from: body.left_front, to: leg_fl.mount, turn: 180}
  - {from: body.right_front, to: leg_fr.mount, turn: 180}
  - {from: body.left_rear, to: leg_rl.mount, turn: 180}
  - {from: body.right_rear, to: leg_rr.mount, turn: 180}
