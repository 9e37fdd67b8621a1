name: reduced_sonar_range
description: "a tall cube on the path, the forward sonars reduced to 70 m"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [700, 850, -75, 75], top: 20}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
sonar: {range: 70}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
