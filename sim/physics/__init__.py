"""The physical world of a run: vehicle, obstacles and seabed, sonars, the scene."""
