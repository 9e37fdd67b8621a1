# A cube on the path in a cross current.
family: current
description: a cube in a current
template: current
parameters:
  count: 1
  size: [120, 250]
  spread: 40
  current: {uniform: [0.1, 0.4]}  # m/s
  direction: {uniform: [0, 360]}  # degrees, where it flows to
