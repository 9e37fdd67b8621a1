# A quick U-trap for the campaign tests: G alone livelocks in it.
family: short_u
description: a small U-trap
template: u_trap
parameters:
  depth: {uniform: [200, 260]}
  width: {uniform: [350, 420]}
  thickness: 10
  rotation: 0
  goal_behind: 300
  duration: 4000
