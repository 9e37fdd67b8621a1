name: box_canyon
description: "a narrow box canyon (140 m wide, 600 m long: longer than the sonar range)"
bounds: [-300, 1800, -700, 700]
seabed: {flat: 250}
obstacles:
  - {wall: [[900, -70], [900, 70]], thickness: 10, top: 0}
  - {wall: [[300, 70], [900, 70]], thickness: 10, top: 0}
  - {wall: [[300, -70], [900, -70]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1400, y: 0, depth: 100}
duration: 4000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: time, repeats: {pattern: [s12, s24, s41], at_least: 3}}
