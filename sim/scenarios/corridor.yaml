name: corridor
description: "a 200 m wide corridor of walls along the path"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {wall: [[300, 100], [1300, 100]], thickness: 10, top: 0}
  - {wall: [[300, -100], [1300, -100]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
