# The paper's quadruped (Fig. 1a) as the robot was built: four two-servo limbs on the central
# body, each with a load cell above a rubber foot. 8 servos, 4 load cells.
#
# A limb is "two servo motors in series, one acting as a hip and one acting as a knee"
# (II-A.4), the hip the limb's "unloading motor" (eq. 8) and the knee the one that "pushes in
# the desired locomotion direction" (eq. 4-5); the evidence is in hardware-data.md, "How the
# robots were built":
#
# - the hip sits on the body with its axis along the body, so it turns the leg in the body's
#   lateral plane (the firmware's "hip flexed inside / outside") and, the foot standing out
#   beside it, lifts and lowers the foot;
# - every hip is turned the same way (their horns all face backward): Fig. 3 has every hip
#   twitch roll the body with one sign, and a left hip's + twitch load its own foot and a right
#   hip's unload its own (the AX-12A's position rises counter-clockwise seen facing the horn,
#   Robotis e-manual; the cells read compression positive, firmware N_s), as a turn about the
#   rearward axis does; the sign correction of eq. 4-5 takes care of the sides, as the
#   firmware's changeDirs_X_4 does;
# - the knee's axis is upright (horn down, every knee turned alike) and the foot stands 84 mm
#   out from it, so the knee swings the foot fore and aft: no joint turns the body in pitch,
#   and Fig. 3 has no motor pitch it by more than 14 % of the largest roll. (The simulated body
#   still pitches, by rocking on its feet: docs/physics.md measures how much.)
#
# The body is the long central body, as on the hexapod: the paper builds both robots round
# "the main body part" (II-A.4), and on the 70 mm ports of 'spine' the feet stand 140 mm fore
# and aft of each other, so that every hip twitch rocks the body in pitch as much as in roll
# (measured: docs/physics.md). The paper gives no dimensions; the hub, the 40 mm shin and the
# knee's own case set the foot's reach (122 mm out from the hip's axis, 110 mm below it).
name: quadruped
forward: +x
root: body
assemblies:
  leg_left:
    parts: &leg_parts
      hip: ax12a
      hip_hub: hub
      knee: ax12a
      knee_hub: hub
      shin: beam_40
      ankle_hub: hub
      cell: load_cell
      foot: foot
    connections:
      - {from: hip.horn, to: hip_hub.nx, turn: 180}
      - {from: hip_hub.ny, to: knee.left, turn: 180}
      - {from: knee.horn, to: knee_hub.pz}
      - {from: knee_hub.py, to: shin.end_a}
      - {from: shin.end_b, to: ankle_hub.nx}
      - {from: ankle_hub.nz, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: hip.left
    servos:  # the hip moves the foot 122 mm/rad up and 110 sideways: the paper's unloading motor
      hip: {role: lift}
  leg_right:  # leg_left turned half round about the hip's axis, knee and shin on their other faces
    parts: *leg_parts
    connections:
      - {from: hip.horn, to: hip_hub.nx, turn: 180}
      - {from: hip_hub.py, to: knee.right, turn: 180}
      - {from: knee.horn, to: knee_hub.pz}
      - {from: knee_hub.ny, to: shin.end_a}
      - {from: shin.end_b, to: ankle_hub.nx}
      - {from: ankle_hub.nz, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports:
      mount: hip.right
    servos:
      hip: {role: lift}
parts:
  body: spine_long
  leg_fl: leg_left
  leg_fr: leg_right
  leg_rl: leg_left
  leg_rr: leg_right
connections:
  - {from: body.left_front, to: leg_fl.mount, turn: 270}
  - {from: body.right_front, to: leg_fr.mount, turn: 90}
  - {from: body.left_rear, to: leg_rl.mount, turn: 270}
  - {from: body.right_rear, to: leg_rr.mount, turn: 90}
