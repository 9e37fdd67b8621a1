# The library's fam_u_trap_1 before the U-trap family was turned about its mouth (c45a7f6): a deep U turned −11.7° about its bottom, its mouth's lower edge 50 m from the path.  Kept so the case G once escaped stays in the library.
name: "u_trap_mouth_edge_on_path"
description: "a U-trap whose mouth edge lies 50 m from the path (the family's old rotation about the bottom: depth 607.49, width 353.7, thickness 12.97, rotation -11.72, goal_behind 558.23)"
bounds: [-600, 2266, -773, 897]
seabed: {flat: 250}
obstacles:
  - {wall: [[1071.6, -173.2], [1143.4, 173.2]], thickness: 13.0, top: 0}
  - {wall: [[476.7, -49.8], [1071.6, -173.2]], thickness: 13.0, top: 0}
  - {wall: [[548.6, 296.6], [1143.4, 173.2]], thickness: 13.0, top: 0}
start: {x: 0, y: 0, depth: 100, heading: 90}
goal: {x: 1665.7, y: 0.0, depth: 100}
vehicle: {safety_radius: 10.0}
duration: 5000
expect:
  supervised: {outcome: goal}
  unsupervised: {outcome: time, repeats: {pattern: [s12, s24, s41], at_least: 3}}
