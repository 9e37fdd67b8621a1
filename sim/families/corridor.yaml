# Two walls along the path: a corridor the vehicle enters, maybe off its axis.
family: corridor
description: a corridor along the path
template: corridor
parameters:
  width: {uniform: [120, 400]}
  length: {uniform: [600, 1500]}
  offset: {uniform: [-80, 80]}
  thickness: 10
