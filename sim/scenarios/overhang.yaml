name: overhang
description: "an overhanging block: from 60 m to 90 m depth, the vehicle passes beneath it"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [700, 900, -200, 200], top: 60, bottom: 90}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, min_altitude: 10}
  unsupervised: {outcome: goal, min_altitude: 10}
