name: u_trap
description: "a small U-trap (400 m × 500 m) opening towards the start"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {wall: [[900, -250], [900, 250]], thickness: 10, top: 0}
  - {wall: [[600, 250], [900, 250]], thickness: 10, top: 0}
  - {wall: [[600, -250], [900, -250]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 3000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: time, repeats: {pattern: [s12, s24, s41], at_least: 3}}
