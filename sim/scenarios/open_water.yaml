name: open_water
description: "no obstacle: go-to-destination alone"
bounds: [-300, 1800, -500, 800]
seabed: {flat: 250}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 300, depth: 100}
duration: 2400
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal, visits: [S1], max_time: 900}
  unsupervised: {outcome: goal, visits: [S1], max_time: 900}
