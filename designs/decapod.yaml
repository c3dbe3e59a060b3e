# A decapod in the paper's body plan: ten two-servo limbs in five pairs, each a
# load cell above a rubber foot. 20 servos, 10 load cells.
#
# No shipped body has five pairs of side ports (spine_xl, the longest, has four
# and no front or rear port), so the long body (spine_long: three pairs 100 mm
# apart, a front and a rear port) is lengthened with an 80 mm beam on its front
# and one on its rear port; each beam carries a pair of hips on the side ports
# at its middle, 170 mm ahead of or behind the body's centre and 30 mm nearer
# the midline than the body's own ports. The legs are the bilateral octopod's
# (80 mm femur). Limbs 1 to 3 of each side splay their feet forward, limbs 4
# and 5 backward, as the hexapod's front, middle and rear limbs do.
name: decapod
forward: +x
root: body
assemblies:
  lower_leg:
    parts: &lower_leg_parts
      knee: ax12a
      knee_hub: hub
      femur: beam_80
      ankle_hub: hub
      cell: load_cell
      foot: foot
    connections:
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: knee.left
  lower_leg_mirrored:
    parts: *lower_leg_parts
    connections:
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.nx, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: knee.right
parts:
  body: spine_long
  bow: beam_80
  stern: beam_80
  hip_l1: ax12a
  hip_l2: ax12a
  hip_l3: ax12a
  hip_l4: ax12a
  hip_l5: ax12a
  hip_r1: ax12a
  hip_r2: ax12a
  hip_r3: ax12a
  hip_r4: ax12a
  hip_r5: ax12a
  leg_l1: lower_leg
  leg_r1: lower_leg_mirrored
  leg_l2: lower_leg
  leg_r2: lower_leg_mirrored
  leg_l3: lower_leg
  leg_r3: lower_leg_mirrored
  leg_l4: lower_leg_mirrored
  leg_r4: lower_leg
  leg_l5: lower_leg_mirrored
  leg_r5: lower_leg
connections:
  - {from: body.front, to: bow.end_a}
  - {from: body.rear, to: stern.end_a}
  # a beam's side ports are turned a quarter from the body's (their reference points along the
  # beam, not up); the stern beam points backwards, so its side_py faces left where the bow's
  # side_ny does, and its hips turn the other way
  - {from: bow.side_ny, to: hip_l1.bottom, turn: 90}
  - {from: bow.side_py, to: hip_r1.bottom, turn: 270}
  - {from: body.left_front, to: hip_l2.bottom, turn: 180}
  - {from: body.right_front, to: hip_r2.bottom, turn: 180}
  - {from: body.left_mid, to: hip_l3.bottom, turn: 180}
  - {from: body.right_mid, to: hip_r3.bottom, turn: 180}
  - {from: body.left_rear, to: hip_l4.bottom, turn: 180}
  - {from: body.right_rear, to: hip_r4.bottom, turn: 180}
  - {from: stern.side_py, to: hip_l5.bottom, turn: 270}
  - {from: stern.side_ny, to: hip_r5.bottom, turn: 90}
  - {from: hip_l1.horn, to: leg_l1.mount, turn: 90}
  - {from: hip_r1.horn, to: leg_r1.mount, turn: 270}
  - {from: hip_l2.horn, to: leg_l2.mount, turn: 90}
  - {from: hip_r2.horn, to: leg_r2.mount, turn: 270}
  - {from: hip_l3.horn, to: leg_l3.mount, turn: 90}
  - {from: hip_r3.horn, to: leg_r3.mount, turn: 270}
  - {from: hip_l4.horn, to: leg_l4.mount, turn: 270}
  - {from: hip_r4.horn, to: leg_r4.mount, turn: 90}
  - {from: hip_l5.horn, to: leg_l5.mount, turn: 270}
  - {from: hip_r5.horn, to: leg_r5.mount, turn: 90}
