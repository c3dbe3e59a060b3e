# A radially symmetric octopod: eight two-servo limbs on the round central
# body, one on each radial port p0..p7, each with a load cell above a rubber
# foot. 16 servos, 8 load cells.
#
# Every limb is the quadruped's leg: a hip servo on the body (its horn faces
# down) and a lower leg hanging from the hip's horn, with an 80 mm femur
# pointing straight out. The knee's horn sticks 46 mm out along the knee axis,
# so each foot sits 46 mm (9.5 degrees) to one side of its port's radial line.
# 'leg_mirrored' is the mirror image of 'leg' (knee mounted by its other side,
# foot on the other face of the ankle hub).
#
# The hip moves its foot across the limb. On the diagonal limbs (p1, p3, p5,
# p7) the foot sits on the side of its port towards the left-right axis, so the
# hip's motion is mostly forward there; the side limbs (p2, p6) are a mirror
# pair. So the robot is mirror-symmetric about its forward axis except for the
# front and rear limbs (p0, p4), which mirror each other about the left-right
# axis: their hips move the foot mostly sideways and are their limbs' swing
# servos by the limb map's along-the-axis rule, their sideways parts opposite.
# Five feet sit left of the forward axis and three right, so the limbs are
# labelled radially, P1 (port p0) to P8 (port p7) counter-clockwise from the
# front.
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
  body: spine_round
  leg0: leg_mirrored
  leg1: leg_mirrored
  leg2: leg
  leg3: leg
  leg4: leg
  leg5: leg_mirrored
  leg6: leg_mirrored
  leg7: leg
connections:
  - {from: body.p0, to: leg0.mount, turn: 180}
  - {from: body.p1, to: leg1.mount, turn: 180}
  - {from: body.p2, to: leg2.mount, turn: 180}
  - {from: body.p3, to: leg3.mount, turn: 180}
  - {from: body.p4, to: leg4.mount, turn: 180}
  - {from: body.p5, to: leg5.mount, turn: 180}
  - {from: body.p6, to: leg6.mount, turn: 180}
  - {from: body.p7, to: leg7.mount, turn: 180}
# The front and rear hips swing their feet along the forward axis as much as any hip of a radial
# body can (46 mm/rad forward, 138 sideways): confirmed as swing servos.
servos:
  leg0.hip: {role: swing}
  leg4.hip: {role: swing}
