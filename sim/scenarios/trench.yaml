name: trench
description: "a 200 m deep trench across the path (the seabed drops away)"
bounds: [-300, 1800, -500, 500]
seabed: {heightmap: {x0: 0, y0: -600, cell: 200, depths: [[150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150]]}}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, min_altitude: 10}
  unsupervised: {outcome: goal, min_altitude: 10}
