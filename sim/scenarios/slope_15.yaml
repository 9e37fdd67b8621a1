name: slope_15
description: "a 15° seabed slope rising along the path, above the mission depth before the goal"
bounds: [-300, 1600, -500, 500]
seabed: {slope: {depth0: 400, gx: -0.268, gy: 0}}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1300, y: 0, depth: 100}
duration: 1800
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, visits: [S3], min_altitude: 10}
  unsupervised: {outcome: goal, visits: [S3], min_altitude: 10}
