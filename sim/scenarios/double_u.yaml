name: double_u
description: "a U-trap inside a larger U-trap, both opening towards the start"
bounds: [-300, 2100, -900, 900]
seabed: {flat: 250}
obstacles:
  - {wall: [[1300, -450], [1300, 450]], thickness: 10, top: 0}
  - {wall: [[500, 450], [1300, 450]], thickness: 10, top: 0}
  - {wall: [[500, -450], [1300, -450]], thickness: 10, top: 0}
  - {wall: [[900, -180], [900, 180]], thickness: 10, top: 0}
  - {wall: [[650, 180], [900, 180]], thickness: 10, top: 0}
  - {wall: [[650, -180], [900, -180]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1700, y: 0, depth: 100}
duration: 10000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: time, repeats: {pattern: [s12, s24, s41], at_least: 3}}
