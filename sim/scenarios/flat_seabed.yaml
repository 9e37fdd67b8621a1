name: flat_seabed
description: "cruising 40 m above a flat seabed (holding-altitude stays idle)"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 140}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, min_altitude: 20}
  unsupervised: {outcome: goal, min_altitude: 20}
