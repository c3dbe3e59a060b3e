# A quadruped with legs of unequal length: the paper's quadruped (Fig. 1a) with
# a 40 mm femur on the front legs and an 80 mm femur on the hind legs. 8 servos,
# 4 load cells.
#
# A limb is a hip servo on the body (its horn faces down) and a lower leg
# hanging from the hip's horn: a knee servo, a femur pointing straight out and
# an ankle hub with a load cell above a rubber foot. The femurs are level, so
# the front feet reach 40 mm less far out to the side (186 mm from the middle
# against 226 mm) while all four feet stand at the same height; the front knees
# carry their load on a 84 mm lever instead of 124 mm. The knee's horn sticks
# 46 mm out along the knee axis, so each foot sits 46 mm ahead of or behind its
# hip. The '_mirrored' legs are the mirror images (knee mounted by its other
# side, foot on the other face of the ankle hub), so the robot is
# mirror-symmetric about its forward axis; front and hind legs share their
# connections and differ only in the femur.
name: quadruped_unequal
forward: +x
root: body
assemblies:
  front_leg:
    parts: &front_leg_parts
      hip: ax12a
      knee: ax12a
      knee_hub: hub
      femur: beam_40
      ankle_hub: hub
      cell: load_cell
      foot: foot
    connections: &leg_connections
      - {from: hip.horn, to: knee.left, turn: 90}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {mount: hip.bottom}
  front_leg_mirrored:
    parts: *front_leg_parts
    connections: &leg_mirrored_connections
      - {from: hip.horn, to: knee.right, turn: 270}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.nx, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {mount: hip.bottom}
  hind_leg:
    parts: &hind_leg_parts
      hip: ax12a
      knee: ax12a
      knee_hub: hub
      femur: beam_80
      ankle_hub: hub
      cell: load_cell
      foot: foot
    connections: *leg_connections
    ports: {mount: hip.bottom}
  hind_leg_mirrored:
    parts: *hind_leg_parts
    connections: *leg_mirrored_connections
    ports: {mount: hip.bottom}
parts:
  body: spine
  leg_fl: front_leg
  leg_fr: front_leg_mirrored
  leg_rl: hind_leg_mirrored
  leg_rr: hind_leg
connections:
  - {from: body.left_front, to: leg_fl.mount, turn: 180}
  - {from: body.right_front, to: leg_fr.mount, turn: 180}
  - {from: body.left_rear, to: leg_rl.mount, turn: 180}
  - {from: body.right_rear, to: leg_rr.mount, turn: 180}
