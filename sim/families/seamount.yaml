# A seamount rising across the path, on a sloping seabed: the vertical behaviours.
family: seamount
description: a seamount on a slope
template: seamount
parameters:
  height: {uniform: [80, 190]}    # m above the seabed (250 m): up to 60 m below the surface
  sigma: {uniform: [120, 300]}    # m, its width
  slope: {uniform: [-3, 3]}       # degrees along the path
