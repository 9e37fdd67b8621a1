# thin_pillar with the forward sonar an ideal ray (beam width 0, the library's default
# until the forward sonar became a 6° cone): the pillar lies between So2's axis and So1's
# (30° apart) until it is 12 m off, inside what the vehicle needs to stop or turn.  Kept
# so the perception limit that decided the forward beam stays in the library.
name: thin_pillar_ideal_rays
description: "thin_pillar with the forward sonar an ideal ray: the pillar between the rays until 12 m off"
bounds: [-300, 1800, -500, 500]
seabed: {flat: 250}
obstacles:
  - {cylinder: [700, 5, 3], top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1500, y: 0, depth: 100}
sonar: {beam_width: {F: 0}}
duration: 2000
vehicle: {safety_radius: 10}
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: goal}
known_failure:
  unsupervised: {reason: 'G alone: min clearance 3.8 m < the safety radius 10 m', outcome: goal, min_clearance: 3.7}
  supervised: {reason: 'Gc under M: min clearance 5.7 m < the safety radius 10 m', outcome: goal, min_clearance: 5.6}
