# The paper's quadruped with a second load cell in every leg: a "thigh" cell between the knee's
# hub and the femur, 104 mm above the foot, besides the cell above the foot. 8 servos, 8 load
# cells. The thigh cell lies on its side (its sensing axis along the femur), so it reads the leg's
# load on another axis than the foot's cell, and upside down on the mirrored legs.
#
# Issue 12 / the paper's future work ("any number and location of load cells"): the learner
# learns the Jacobian for all eight cells and K has a column for each (eq. (8) generalised,
# README "Load cells anywhere"); losing one cell of every limb still leaves each limb a cell.
# The thigh cell lengthens each leg by the cell's height, so this robot is not the paper's
# quadruped in its speed.
name: quadruped_2cells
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
      thigh_cell: load_cell
      foot: foot
    connections:
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: thigh_cell.top}
      - {from: thigh_cell.bottom, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: knee.left
  lower_leg_mirrored:
    parts: *lower_leg_parts
    connections:
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: thigh_cell.top}
      - {from: thigh_cell.bottom, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.nx, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: knee.right
parts:
  body: spine
  hip_fl: ax12a
  hip_fr: ax12a
  hip_rl: ax12a
  hip_rr: ax12a
  leg_fl: lower_leg
  leg_fr: lower_leg_mirrored
  leg_rl: lower_leg_mirrored
  leg_rr: lower_leg
connections:
  - {from: body.left_front, to: hip_fl.bottom, turn: 180}
  - {from: body.right_front, to: hip_fr.bottom, turn: 180}
  - {from: body.left_rear, to: hip_rl.bottom, turn: 180}
  - {from: body.right_rear, to: hip_rr.bottom, turn: 180}
  - {from: hip_fl.horn, to: leg_fl.mount, turn: 90}
  - {from: hip_fr.horn, to: leg_fr.mount, turn: 270}
  - {from: hip_rl.horn, to: leg_rl.mount, turn: 270}
  - {from: hip_rr.horn, to: leg_rr.mount, turn: 90}
