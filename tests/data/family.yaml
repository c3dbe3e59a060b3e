# A small design family for the tests (tests/design/test_parameters.py and the fuzz harness,
# tests/fuzz/): every kind of parameter, ${} in names, keys, part types, ports, turns and servo
# overrides, a repeat at the top level and two in an assembly. Members: 4 or 8 legs round the
# round body, either femur, one or two load cells in series above each foot.
name: family_${legs}
description: legs=${legs} is not substituted here (a description is kept as written)
parameters:
  legs: {type: int, default: 4, values: [4, 8], description: legs round the body}
  femur: {type: string, default: beam_80, values: [beam_40, beam_80]}
  cells: {type: int, default: 1, range: [1, 2], description: load cells in series above each foot}
  splay: {type: int, default: 180, values: [180]}
  scale: {type: float, default: 1.0, range: [0.5, 2.0], description: read by no part yet}
root: body
assemblies:
  leg:
    parts:
      hip: ax12a
      knee: ax12a
      knee_hub: hub
      femur: ${femur}
      ankle_hub: hub
      foot: foot
    connections:
      - {from: hip.horn, to: knee.left, turn: 90}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell_0.top}
      - from: cell_${cells - 1}.bottom
        to: foot.mount
    ports: {mount: hip.bottom}
    repeat:
      - for: k
        count: ${cells}
        parts:
          cell_${k}: load_cell
      - for: k
        count: ${cells - 1}
        connections:
          - from: cell_${k}.bottom
            to: cell_${k + 1}.top
parts:
  body: spine_round
repeat:
  - for: i
    count: ${legs}
    parts:
      leg_${i}: leg
    connections:
      - from: body.p${i * 8 // legs}
        to: leg_${i}.mount
        turn: ${splay}
servos:
  leg_0.hip: {role: swing}
  leg_${legs // 2}.hip: {role: swing}
