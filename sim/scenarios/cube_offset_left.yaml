name: cube_offset_left
description: "a tall cube ahead, offset to the left (north) of the path"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [700, 850, -20, 130], top: 20}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
