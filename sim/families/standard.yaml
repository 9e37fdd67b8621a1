# The standard campaign: every family, clean and with sonar noise, weighted towards the
# scenes that test the supervisor (U-traps, walls, clutter).  `des-auv campaign run
# sim/families/standard.yaml --runs 1000` samples 1,000 scenes; Gc under M runs every one,
# G alone every tenth (its runs are the long ones: they end in the time limit or a livelock).
# docs/campaigns.md holds its results (docs/build_campaigns_md.py regenerates them).
campaign: standard
description: all families, clean and noisy
seed: 2026
modes: {supervised: 1.0, G: 0.1}
livelock_stop: 8
families:
  - {family: u_trap, weight: 3}
  - {family: u_trap, name: u_trap_noisy, weight: 2,
     set: {noise: {uniform: [1, 5]}, dropout: {uniform: [0, 0.1]}, beam_width: {uniform: [0, 6]}}}
  - {family: cubes, weight: 2}
  - {family: cubes, name: cubes_noisy, weight: 1,
     set: {noise: {uniform: [1, 5]}, dropout: {uniform: [0, 0.1]}, beam_width: {uniform: [0, 6]}}}
  - {family: wall, weight: 2}
  - {family: wall, name: wall_noisy, weight: 1,
     set: {noise: {uniform: [1, 5]}, dropout: {uniform: [0, 0.1]}, beam_width: {uniform: [0, 6]}}}
  - {family: gap, weight: 1}
  - {family: corridor, weight: 1}
  - {family: clutter, weight: 2}
  - {family: clutter, name: clutter_noisy, weight: 1,
     set: {noise: {uniform: [1, 5]}, dropout: {uniform: [0, 0.1]}, beam_width: {uniform: [0, 6]}}}
  - {family: maze, weight: 1}
  - {family: seamount, weight: 1}
  - {family: current, weight: 1}
