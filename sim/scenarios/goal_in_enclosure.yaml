name: goal_in_enclosure
description: "the goal inside an enclosure whose opening faces away from the start"
bounds: [-300, 1900, -700, 700]
seabed: {flat: 250}
obstacles:
  - {wall: [[1000, -200], [1000, 200]], thickness: 10, top: 0}
  - {wall: [[1000, 200], [1400, 200]], thickness: 10, top: 0}
  - {wall: [[1000, -200], [1400, -200]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1200, y: 0, depth: 100}
duration: 3500
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: safe}
