# A five-legged radial robot: the octopod's limb on each of the five ports of a
# pentagonal body (spine_pentagon), 72 degrees apart. 10 servos, 5 load cells.
#
# Port p0 points forward; p1/p4 and p2/p3 are mirror pairs about the forward
# axis and carry mirror-image limbs, so the robot is mirror-symmetric except for
# the front limb, whose foot sits 46 mm to one side of the axis. With no two equal
# sides the limbs are labelled radially, P1 (port p0) to P5, counter-clockwise.
name: pentapod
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
    ports:
      mount: hip.bottom
  leg_mirrored:
    parts: *leg_parts
    connections:
      - {from: hip.horn, to: knee.right, turn: 270}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.nx, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: hip.bottom
parts:
  body: spine_pentagon
  leg0: leg_mirrored
  leg1: leg_mirrored
  leg2: leg
  leg3: leg_mirrored
  leg4: leg
connections:
  - {from: body.p0, to: leg0.mount, turn: 180}
  - {from: body.p1, to: leg1.mount, turn: 180}
  - {from: body.p2, to: leg2.mount, turn: 180}
  - {from: body.p3, to: leg3.mount, turn: 180}
  - {from: body.p4, to: leg4.mount, turn: 180}
# The front hip swings its foot along the forward axis as much as a radial hip can (46 mm/rad
# forward, 138 sideways): confirmed as a swing servo.
servos:
  leg0.hip: {role: swing}
