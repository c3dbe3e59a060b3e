# modkit's earlier model of the paper's hexapod, kept for comparison with designs/hexapod.yaml:
# the hip turns the leg fore and aft about a vertical axis and the knee lifts the foot, where
# the robot's hip lifts in the lateral plane and its knee propels (hardware-data.md, "How the
# robots were built"; docs/physics.md compares what the two learn).
#
# Six two-servo limbs on the long central body (the paper's Fig. 1b),
# each with a load cell above a rubber foot. 12 servos, 6 load cells.
#
# A limb is a hip servo on the body (its horn faces down) and a lower leg
# hanging from the hip's horn. The knee's horn sticks 46 mm out along the knee
# axis, so each foot sits 46 mm ahead of or behind its hip: the feet splay
# fore and aft. 'lower_leg_mirrored' is the mirror image of 'lower_leg' (knee
# mounted by its other side, shank on the other face of the ankle hub), so the
# robot is mirror-symmetric about its forward axis.
#
# The femur is the shortest beam with which the knee still lifts the foot
# (40 mm; without one the knee moves the foot sideways, not up): the paper's
# limbs are servos in series with the foot as their end effector (II-A), and it
# gives no dimensions; the robots' Table I speeds measure the legs' reach, and
# the 80 mm femur walked 80 % faster than the robots (benchmarks/calibrate.py).
name: hexapod_yaw_hip
forward: +x
root: body
assemblies:
  lower_leg:
    parts: &lower_leg_parts
      knee: ax12a
      knee_hub: hub
      femur: beam_40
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
  hip_fl: ax12a
  hip_fr: ax12a
  hip_ml: ax12a
  hip_mr: ax12a
  hip_rl: ax12a
  hip_rr: ax12a
  leg_fl: lower_leg
  leg_fr: lower_leg_mirrored
  leg_ml: lower_leg
  leg_mr: lower_leg_mirrored
  leg_rl: lower_leg_mirrored
  leg_rr: lower_leg
connections:
  - {from: body.left_front, to: hip_fl.bottom, turn: 180}
  - {from: body.right_front, to: hip_fr.bottom, turn: 180}
  - {from: body.left_mid, to: hip_ml.bottom, turn: 180}
  - {from: body.right_mid, to: hip_mr.bottom, turn: 180}
  - {from: body.left_rear, to: hip_rl.bottom, turn: 180}
  - {from: body.right_rear, to: hip_rr.bottom, turn: 180}
  - {from: hip_fl.horn, to: leg_fl.mount, turn: 90}
  - {from: hip_fr.horn, to: leg_fr.mount, turn: 270}
  - {from: hip_ml.horn, to: leg_ml.mount, turn: 90}
  - {from: hip_mr.horn, to: leg_mr.mount, turn: 270}
  - {from: hip_rl.horn, to: leg_rl.mount, turn: 270}
  - {from: hip_rr.horn, to: leg_rr.mount, turn: 90}
