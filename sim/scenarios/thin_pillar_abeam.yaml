name: thin_pillar_abeam
description: "a thin pillar (3 m radius) 8 m off the path: its surface 5 m off, seen late on a side beam"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {cylinder: [700, 8, 3], top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: min clearance 8.5 m < the safety radius 10 m', outcome: goal, min_clearance: 8.4}
