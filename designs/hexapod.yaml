# The paper's hexapod (Fig. 1b) as the robot was built: six two-servo limbs on the long central
# body, each with a load cell above a rubber foot. 12 servos, 6 load cells.
#
# The limbs are designs/quadruped.yaml's (the evidence for them is there and in
# hardware-data.md, "How the robots were built"): the hip on the body with its axis along the
# body, every hip turned the same way (horns backward), so that it turns the leg in the lateral
# plane and lifts and lowers the foot; the knee's axis upright, so that it swings the foot fore
# and aft. The limbs stand on the long body's six side ports, 100 mm apart. One difference from
# the robot: its firmware (changeDirs_X_6) flips the middle hips' signs against their side's
# front and rear ones, so the robot's middle hips were turned the other way (horns forward);
# turned so here, a middle leg runs into the front one, so all six are turned alike.
name: hexapod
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
  leg_ml: leg_left
  leg_mr: leg_right
  leg_rl: leg_left
  leg_rr: leg_right
connections:
  - {from: body.left_front, to: leg_fl.mount, turn: 270}
  - {from: body.right_front, to: leg_fr.mount, turn: 90}
  - {from: body.left_mid, to: leg_ml.mount, turn: 270}
  - {from: body.right_mid, to: leg_mr.mount, turn: 90}
  - {from: body.left_rear, to: leg_rl.mount, turn: 270}
  - {from: body.right_rear, to: leg_rr.mount, turn: 90}
