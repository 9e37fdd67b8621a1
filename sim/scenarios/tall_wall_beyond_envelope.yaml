name: tall_wall_beyond_envelope
description: "a wall from the seabed to the surface: it cannot be climbed over"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {wall: [[800, -300], [800, 300]], thickness: 10, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: outcome time, expected the goal', outcome: time, min_clearance: 28.9}
