# U-shaped traps across the path, opening towards the start: the paper's semi-closed
# area (Fig. 6) in many sizes.  G alone circles in them (Σ12 Σ24 Σ41); Gc under M must
# get out and reach the goal.
family: u_trap
description: a U-trap across the path
template: u_trap
parameters:
  depth: {uniform: [200, 700]}        # m, the arms' length
  width: {uniform: [300, 800]}        # m between the arms
  thickness: {uniform: [5, 30]}       # m
  rotation: {uniform: [-20, 20]}      # degrees off facing the start (the path enters the mouth)
  goal_behind: {uniform: [250, 600]}  # m from the U's bottom to the goal
