"""The vehicle's own control: fuzzy inference, the five behaviours, the run loop."""
