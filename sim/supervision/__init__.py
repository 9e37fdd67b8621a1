"""The declared automata in the loop: events from sensors, the map and planner, G or M/Gc."""
