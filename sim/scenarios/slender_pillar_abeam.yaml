name: slender_pillar_abeam
description: "a slender pillar (1.5 m radius) 7 m off the path to starboard: seen on a side beam 13 m off"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {cylinder: [700, -7, 1.5], top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: min clearance 7.5 m < the safety radius 10 m', outcome: goal, min_clearance: 7.4}
  supervised: {reason: 'Gc under M: min clearance 7.6 m < the safety radius 10 m', outcome: goal, min_clearance: 7.5}
