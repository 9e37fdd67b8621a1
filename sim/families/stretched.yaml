# The families stretched past their declared ranges: U-traps turned up to 45° and from
# 150 to 900 m deep, walls up to 80° off square, four to seven cubes, pillar fields twice
# as dense, mazes of up to 4 × 5 rooms.  Not part of the standard campaign: a check that
# the closed loop is not tuned to the ranges it was developed on.  `des-auv campaign run
# sim/families/stretched.yaml --runs 250`; docs/campaigns.md ("Beyond the declared
# ranges") holds its results.
campaign: stretched
description: the families past their declared ranges
seed: 4242
modes: {supervised: 1.0, G: 0.2}
livelock_stop: 8
families:
  - {family: u_trap, name: u_trap_stretched, weight: 3,
     set: {rotation: {uniform: [-45, 45]}, depth: {uniform: [150, 900]},
           width: {uniform: [250, 900]}, thickness: {uniform: [3, 40]}}}
  - {family: wall, name: wall_stretched, weight: 2,
     set: {angle: {uniform: [-80, 80]}, length: {uniform: [200, 1600]}}}
  - {family: cubes, name: cubes_stretched, weight: 2,
     set: {count: {integer: [4, 7]}, spread: {uniform: [0, 250]}}}
  - {family: clutter, name: clutter_stretched, weight: 2,
     set: {density: {uniform: [14, 30]}, spacing: {uniform: [50, 80]}, radius: [10, 45]}}
  - {family: maze, name: maze_stretched, weight: 1,
     set: {rows: {integer: [3, 4]}, cols: {integer: [3, 5]}, cell: {uniform: [250, 400]}}}
