# One wall across the path, at an angle, off-centre.
family: wall
description: a wall across the path
template: wall
parameters:
  length: {uniform: [300, 1200]}
  angle: {uniform: [-60, 60]}      # degrees off square to the path
  thickness: {uniform: [5, 25]}
  offset: {uniform: [-200, 200]}   # m, the wall's centre off the path
  goal_behind: {uniform: [300, 800]}
