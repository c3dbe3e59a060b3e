# A hexapod with three-servo limbs: the paper's hexapod (Fig. 1b) with the
# three-servo leg of quadruped_3dof, six of them on the long central body.
# 18 servos, 6 load cells.
#
# A limb is a hip servo on the body (its horn faces down: it swings the foot
# fore and aft), a knee servo hanging from the hip's horn (it lifts the foot)
# with an 80 mm femur pointing straight out, and an ankle servo mounted by its
# side on the end of the femur, its axis parallel to the knee's. The ankle's
# horn carries a hub, the shank, with the load cell and foot straight below it,
# so the ankle moves the foot sideways: its role is 'other' and it is held at 0
# while walking. Knee and ankle horns both point forward on the front and
# middle limbs and backward on the rear limbs, so each foot sits 92 mm ahead of
# or behind its hip, as the hexapod's feet splay. 'leg_mirrored' is the mirror
# image of 'leg' (knee and ankle mounted by their other sides), so the robot is
# mirror-symmetric about its forward axis.
name: hexapod_3dof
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
  body: spine_long
  leg_fl: leg
  leg_fr: leg_mirrored
  leg_ml: leg
  leg_mr: leg_mirrored
  leg_rl: leg_mirrored
  leg_rr: leg
connections:
  - {from: body.left_front, to: leg_fl.mount, turn: 180}
  - {from: body.right_front, to: leg_fr.mount, turn: 180}
  - {from: body.left_mid, to: leg_ml.mount, turn: 180}
  - {from: body.right_mid, to: leg_mr.mount, turn: 180}
  - {from: body.left_rear, to: leg_rl.mount, turn: 180}
  - {from: body.right_rear, to: leg_rr.mount, turn: 180}
