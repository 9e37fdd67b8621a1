name: thin_pillar
description: "a thin pillar (3 m radius) between the side beams, on the path"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {cylinder: [700, 5, 3], top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
