name: deep_u_goal_behind
description: "a deep U (800 m) with the goal right behind its bottom"
bounds: [-300, 1800, -800, 800]
seabed: {flat: 250}
obstacles:
  - {wall: [[1100, -300], [1100, 300]], thickness: 10, top: 0}
  - {wall: [[300, 300], [1100, 300]], thickness: 10, top: 0}
  - {wall: [[300, -300], [1100, -300]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1250, y: 0, depth: 100}
duration: 7000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: time, repeats: {pattern: [s12, s24, s41], at_least: 3}}
