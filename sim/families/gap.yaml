# A wall across the path with a gap in it, wide enough for the vehicle or not.
family: gap
description: a wall with a gap
template: wall
parameters:
  length: {uniform: [800, 1600]}
  angle: {uniform: [-30, 30]}
  thickness: 10
  offset: {uniform: [-100, 100]}
  gap: {uniform: [80, 250]}        # m
  goal_behind: {uniform: [300, 700]}
