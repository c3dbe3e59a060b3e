# Six two-servo limbs 60 degrees apart on a printed ring, printed_ring(ports=6): a hip on each
# port (its horn facing down) and the hexapod's lower leg on its horn (a knee, a 40 mm femur, a
# load cell above a rubber foot). Every limb is the same, so a sixth of a turn maps the robot
# onto itself. 12 servos, 6 load cells. The robot of tests/catalogue/test_printed_parts.py;
# `modkit render tests/data/ring_hexapod.yaml` draws it.
name: ring_hexapod
forward: +x
root: body
assemblies:
  leg:
    parts:
      hip: ax12a
      knee: ax12a
      knee_hub: hub
      femur: beam_40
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
    # a radial hip moves its foot partly sideways of the forward axis: confirmed as the swing servo
    servos:
      hip: {role: swing}
parts:
  body: printed_ring(ports=6)
  leg0: leg
  leg1: leg
  leg2: leg
  leg3: leg
  leg4: leg
  leg5: leg
connections:
  - {from: body.p0, to: leg0.mount, turn: 180}
  - {from: body.p1, to: leg1.mount, turn: 180}
  - {from: body.p2, to: leg2.mount, turn: 180}
  - {from: body.p3, to: leg3.mount, turn: 180}
  - {from: body.p4, to: leg4.mount, turn: 180}
  - {from: body.p5, to: leg5.mount, turn: 180}
