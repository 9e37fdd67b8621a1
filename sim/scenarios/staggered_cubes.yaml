name: staggered_cubes
description: "three tall cubes staggered across the path"
bounds: [-300, 2200, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [600, 720, -100, 30], top: 20}
  - {box: [950, 1070, -10, 120], top: 20}
  - {box: [1300, 1420, -110, 20], top: 20}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1900, y: 0, depth: 100}
duration: 2500
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: min clearance 9.3 m < the safety radius 10 m', outcome: goal, min_clearance: 9.2}
