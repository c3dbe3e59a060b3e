# A three-legged robot that cannot step: the shipped example of a design the stability analysis
# refuses. The octopod's limb on three ports of the round central body, p0 (front), p3 and p5
# (rear left and rear right, 135 degrees from the front each way): 45-degree ports allow no
# three at 120 degrees. 6 servos, 3 load cells.
#
# It stands well: its centre of mass is inside the triangle of its feet. But lifting any one foot
# leaves two, and the centre of mass is far off the line between them, so the robot tips onto
# the foot it lifted: no foot can be lifted without tipping. `modkit show tripod` gives the
# margins, `modkit validate tripod` warns, and `modkit run` and `walk` refuse it before learning
# (twitch learning and the Tegotae controller start from lifting one foot while the others
# stand); `modkit walk tripod --fixed ...` still tries a hard-coded gait.
#
# p3 and p5 are a mirror pair and carry mirror-image limbs, as on the octopod; the front foot
# sits 46 mm to one side of the forward axis, so the robot has no symmetry and, with no two equal
# sides, its limbs are labelled radially, P1 (port p0) to P3, counter-clockwise.
name: tripod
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
  leg3: leg
  leg5: leg_mirrored
connections:
  - {from: body.p0, to: leg0.mount, turn: 180}
  - {from: body.p3, to: leg3.mount, turn: 180}
  - {from: body.p5, to: leg5.mount, turn: 180}
# The front hip swings its foot along the forward axis as much as a radial hip can (46 mm/rad
# forward, 138 sideways): confirmed as a swing servo.
servos:
  leg0.hip: {role: swing}
