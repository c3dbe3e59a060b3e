name: octopod
forward: +x
root: body
assemblies:
  leg:
    parts: &leg_parts
      hip: ax12a
      knee: ax12a
      knee_hub: hub
      femur: beam_80
      ankle: ax12a
      ankle_hub: hub
      cell: load_cell
      foot: foot
    connections:
      - {from: hip.horn, to: knee.left, turn: 90}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle.left}
      - {from: ankle.horn, to: ankle_hub.nx}
      - {from: ankle_hub.nz, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: hip.bottom
  leg_mirrored:
    parts: *leg_parts
    connections:
      - {from: hip.horn, to: knee.right, turn: 270}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle.right}
      - {from: ankle.horn, to: ankle_hub.nx}
      - {from: ankle_hub.nz, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: hip.bottom
parts:
  body: spine_round
  leg0: leg
  leg1: leg
  leg2: leg
  leg3: leg_mirrored
  leg4: leg_mirrored
  leg5: leg
  leg6: leg_mirrored
  leg7: leg_mirrored
connections:
  - {from: body.p0, to: leg0.mount, turn: 180}
  - {from: body.p1, to: leg1.mount, turn: 180}
  - {from: body.p2, to: leg2.mount, turn: 180}
  - {from: body.p3, to: leg3.mount, turn: 180}
  - {from: body.p4, to: leg4.mount, turn: 180}
  - {from: body.p5, to: leg5.mount, turn: 180}
  - {from: body.p6, to: leg6.mount, turn: 180}
  - {from: body.p7, to: leg7.mount, turn: 180}
