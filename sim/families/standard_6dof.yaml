# The standard campaign on the 6-DOF REMUS 100 (sim/physics/remus6dof.py) with beam-pattern
# sonars (sim/physics/beam_sonar.py): the same families and weights as standard.yaml,
# a seed of its own (a hold-out set nothing was tuned on), and in the noisy variants
# water that varies — a uniform stream, a shear with depth, a vortex near the path and a
# tidal sinusoid (sim/physics/currents.py) — on top of the sonar noise.
# `des-auv campaign run sim/families/standard_6dof.yaml --runs 1000`; docs/campaigns.md
# ("The 6-DOF vehicle") holds its results.
campaign: standard_6dof
description: all families on the 6-DOF REMUS 100 with beam sonars; noisy ones in currents
seed: 3636
modes: {supervised: 1.0, G: 0.1}
livelock_stop: 8
set: {vehicle_model: remus6dof, sonar_model: beam}
families:
  - {family: u_trap, weight: 3}
  - {family: u_trap, name: u_trap_noisy, weight: 2,
     set: &water {noise: {uniform: [1, 5]}, dropout: {uniform: [0, 0.1]},
                  current_speed: {uniform: [0, 0.25]}, current_direction: {uniform: [0, 360]},
                  shear_speed: {uniform: [0, 0.2]}, vortex_circulation: {uniform: [-200, 200]},
                  vortex_offset: {uniform: [-300, 300]}, vortex_along: {uniform: [0.2, 0.8]},
                  tidal_amplitude: {uniform: [0, 0.15]}, tidal_period: {uniform: [900, 3600]},
                  tidal_phase: {uniform: [0, 360]}}}
  - {family: cubes, weight: 2}
  - {family: cubes, name: cubes_noisy, weight: 1, set: *water}
  - {family: wall, weight: 2}
  - {family: wall, name: wall_noisy, weight: 1, set: *water}
  - {family: gap, weight: 1}
  - {family: corridor, weight: 1}
  - {family: clutter, weight: 2}
  - {family: clutter, name: clutter_noisy, weight: 1, set: *water}
  - {family: maze, weight: 1}
  - {family: seamount, weight: 1}
  - {family: current, weight: 1}
