"""des-auv tests: they mirror the modules (tests/sim/ the simulator)."""
