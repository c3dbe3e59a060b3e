# yaml-language-server: $schema=../design.schema.json
# Worked example 3 of docs/designing.md: six legs round a round body, two roles confirmed.
name: starfish
forward: +x
root: body
assemblies:
  leg:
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
  leg_mirrored:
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
  body: spine_round
  leg_p0: leg_mirrored
  leg_p1: leg_mirrored
  leg_p3: leg
  leg_p4: leg
  leg_p5: leg_mirrored
  leg_p7: leg
connections:
  - {from: body.p0, to: leg_p0.mount, turn: 180}
  - {from: body.p1, to: leg_p1.mount, turn: 180}
  - {from: body.p3, to: leg_p3.mount, turn: 180}
  - {from: body.p4, to: leg_p4.mount, turn: 180}
  - {from: body.p5, to: leg_p5.mount, turn: 180}
  - {from: body.p7, to: leg_p7.mount, turn: 180}
servos:                         # the front and rear hips swing their feet mostly sideways: keep them
  leg_p0.hip: {role: swing}
  leg_p4.hip: {role: swing}
