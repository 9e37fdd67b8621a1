# A perfect maze of square rooms (depth-first search), entrance by the start, exit by the
# goal.
family: maze
description: a maze of rooms
template: maze
parameters:
  rows: {integer: [2, 3]}
  cols: {integer: [2, 4]}
  cell: {uniform: [280, 400]}     # m, a room's side
  thickness: 10
