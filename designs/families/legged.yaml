# A family of bilateral walkers: 2 to 5 pairs of two-servo limbs along a printed bar, with a
# 40 or 80 mm femur. The limbs, their turns and mirror images are modkit's earlier model of the
# paper's (designs/hexapod_yaw_hip.yaml's: a hip that swings the leg about an upright axis, a knee
# that lifts), so pairs=3 with beam_40 is that hexapod on a printed body instead of the kit's long
# spine; pairs=2 a quadruped, 4 an octopod, 5 a decapod.
#
#   modkit show designs/families/legged.yaml --set pairs=5
#   modkit sweep designs/families/legged.yaml --set pairs=2,3,4,5 --set femur=beam_40,beam_80 --seeds 3
#
# As on the hexapod, the front half of the limbs (pairs - pairs // 2 of them on each side)
# has its knees splayed one way and the rear half the other, so that the feet stand fore and
# aft of their hips and the robot is mirror-symmetric about its forward axis.
name: legged_${2 * pairs}_${femur}
parameters:
  pairs: {type: int, default: 3, values: [2, 3, 4, 5], description: pairs of limbs along the bar}
  femur: {type: string, default: beam_40, values: [beam_40, beam_80], description: the thigh beam (the leg's reach)}
forward: +x
root: body
assemblies:
  lower_leg:
    parts: &lower_leg_parts
      knee: ax12a
      knee_hub: hub
      femur: ${femur}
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
  body: printed_bar(pairs=${pairs})
repeat:
  - for: i  # the front limbs, pair 0 at the front
    count: ${pairs - pairs // 2}
    parts:
      hip_l${i}: ax12a
      hip_r${i}: ax12a
      leg_l${i}: lower_leg
      leg_r${i}: lower_leg_mirrored
    connections:
      - {from: "body.left_${i}", to: "hip_l${i}.bottom", turn: 180}
      - {from: "body.right_${i}", to: "hip_r${i}.bottom", turn: 180}
      - {from: "hip_l${i}.horn", to: "leg_l${i}.mount", turn: 90}
      - {from: "hip_r${i}.horn", to: "leg_r${i}.mount", turn: 270}
  - for: i  # the rear limbs, splayed the other way
    count: ${pairs // 2}
    parts:
      hip_l${i + pairs - pairs // 2}: ax12a
      hip_r${i + pairs - pairs // 2}: ax12a
      leg_l${i + pairs - pairs // 2}: lower_leg_mirrored
      leg_r${i + pairs - pairs // 2}: lower_leg
    connections:
      - {from: "body.left_${i + pairs - pairs // 2}", to: "hip_l${i + pairs - pairs // 2}.bottom", turn: 180}
      - {from: "body.right_${i + pairs - pairs // 2}", to: "hip_r${i + pairs - pairs // 2}.bottom", turn: 180}
      - {from: "hip_l${i + pairs - pairs // 2}.horn", to: "leg_l${i + pairs - pairs // 2}.mount", turn: 270}
      - {from: "hip_r${i + pairs - pairs // 2}.horn", to: "leg_r${i + pairs - pairs // 2}.mount", turn: 90}
