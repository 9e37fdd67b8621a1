name: simple_maze
description: "three staggered walls: a zig-zag maze"
bounds: [-300, 2000, -600, 600]
seabed: {flat: 250}
obstacles:
  - {wall: [[500, -500], [500, 250]], thickness: 10, top: 0}
  - {wall: [[900, -250], [900, 500]], thickness: 10, top: 0}
  - {wall: [[1300, -500], [1300, 250]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1700, y: 0, depth: 100}
duration: 4000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: safe}
