# A quadruped of two bodies joined by an actuated spine: the front body carries the front legs,
# a roll servo on its rear port turns the rear body (a second central body: the kit has no
# lighter one) about the robot's long axis, and the rear body carries the hind legs. The legs
# are the quadruped's. 9 servos, 4 load cells. The spine servo moves no foot of its own: it
# belongs to no limb, gets the role "body" and is driven from the limbs' phases (README
# "An actuated spine").
name: spine_quadruped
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
  body: spine
  rear_body: spine
  spine_servo: ax12a
  hip_fl: ax12a
  hip_fr: ax12a
  hip_rl: ax12a
  hip_rr: ax12a
  leg_fl: lower_leg
  leg_fr: lower_leg_mirrored
  leg_rl: lower_leg_mirrored
  leg_rr: lower_leg
connections:
  - {from: body.rear, to: spine_servo.back, turn: 180}
  - {from: spine_servo.horn, to: rear_body.front, turn: 180}
  - {from: body.left_front, to: hip_fl.bottom, turn: 180}
  - {from: body.right_front, to: hip_fr.bottom, turn: 180}
  - {from: rear_body.left_rear, to: hip_rl.bottom, turn: 180}
  - {from: rear_body.right_rear, to: hip_rr.bottom, turn: 180}
  - {from: hip_fl.horn, to: leg_fl.mount, turn: 90}
  - {from: hip_fr.horn, to: leg_fr.mount, turn: 270}
  - {from: hip_rl.horn, to: leg_rl.mount, turn: 270}
  - {from: hip_rr.horn, to: leg_rr.mount, turn: 90}
