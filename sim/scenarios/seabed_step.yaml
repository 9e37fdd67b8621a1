name: seabed_step
description: "the seabed steps up from 150 m to 115 m across the path, 15 m below the vehicle"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 150}
obstacles:
  - {box: [700, 1600, -800, 800], top: 115, name: step}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, min_altitude: 10}
  unsupervised: {outcome: goal, min_altitude: 10}
