name: sonar_noise_dropouts
description: "a tall cube on the path, sonars with 2 m noise and 5% dropouts"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {box: [700, 850, -75, 75], top: 20}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
sonar: {noise: 2.0, dropout: 0.05}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
