# Boxes on and near the path, tall (above the vehicle: the horizontal behaviours) or low
# (below it: the vertical ones), as the paper's two cubes (§5.1) in many layouts.
family: cubes
description: cubes near the path, tall and low
template: cubes
parameters:
  count: {integer: [1, 4]}
  size: [80, 250]          # m, each box's side drawn from this range
  spread: {uniform: [0, 150]}   # m, lateral scatter about the path
  low_share: 0.3           # the share of low cubes
