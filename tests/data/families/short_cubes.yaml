# A quick family for the campaign tests: one cube on a short path.
family: short_cubes
description: one cube on a 1.3 km path
template: cubes
parameters:
  count: 1
  length: 1300
  size: [100, 200]
  spread: {uniform: [0, 60]}
  low_share: 0.3
  duration: 1500
