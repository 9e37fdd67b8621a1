# A seeded field of pillars between the start and the goal, by density.
family: clutter
description: a field of pillars
template: clutter
parameters:
  density: {uniform: [4, 14]}     # pillars per km²
  radius: [15, 45]                # m
  spacing: {uniform: [80, 140]}   # m of free water at least between two pillars
  length: 2400
  half_width: 500
