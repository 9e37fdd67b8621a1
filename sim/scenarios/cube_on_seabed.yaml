name: cube_on_seabed
description: "a low cube on the seabed, its top 20 m below the vehicle"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [700, 850, -75, 75], top: 120}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, visits: [S3], min_altitude: 10}
  unsupervised: {outcome: goal, visits: [S3], min_altitude: 10}
