name: cluttered_field
description: "a random field of 14 pillars (numpy default_rng(7), at least 90 m apart)"
bounds: [-300, 2300, -500, 500]
seabed: {flat: 250}
obstacles:
  - {cylinder: [1175, 278, 38], top: 0}
  - {cylinder: [615, -140, 41], top: 0}
  - {cylinder: [307, 225, 39], top: 0}
  - {cylinder: [955, -138, 23], top: 0}
  - {cylinder: [524, 79, 16], top: 0}
  - {cylinder: [350, 10, 29], top: 0}
  - {cylinder: [1584, 90, 30], top: 0}
  - {cylinder: [817, -347, 40], top: 0}
  - {cylinder: [1014, 243, 34], top: 0}
  - {cylinder: [1338, -286, 31], top: 0}
  - {cylinder: [1137, -309, 27], top: 0}
  - {cylinder: [831, 335, 33], top: 0}
  - {cylinder: [1147, 97, 35], top: 0}
  - {cylinder: [1483, 311, 42], top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 2000, y: 0, depth: 100}
duration: 3000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
