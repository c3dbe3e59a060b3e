# A radially symmetric starfish: four two-servo limbs at 90 degrees on the round central
# body (ports p0, p2, p4, p6), every one the same leg, so that a quarter turn maps the robot onto
# itself. Each is the octopod's leg: a hip servo on the body (its horn faces down) that moves the
# foot across the limb, a knee that lifts it, an 80 mm femur, a load cell above a rubber foot.
# 8 servos, 4 load cells. It has no front: 'forward' (+x, port p0's limb) is only where its
# headings are counted from; `modkit run starfish4 --heading 90` walks along the next limb.
name: starfish4
forward: +x
root: body
assemblies:
  leg:
    parts:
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
    ports:
      mount: hip.bottom
parts:
  body: spine_round
  leg0: leg
  leg1: leg
  leg2: leg
  leg3: leg
connections:
  - {from: body.p0, to: leg0.mount, turn: 180}
  - {from: body.p2, to: leg1.mount, turn: 180}
  - {from: body.p4, to: leg2.mount, turn: 180}
  - {from: body.p6, to: leg3.mount, turn: 180}
# The hips of the limbs on the forward axis (p0, p4) move their feet mostly across it, as the
# other two move theirs along it: each is its limb's only servo that swings the foot at all.
servos:
  leg0.hip: {role: swing}
  leg2.hip: {role: swing}
