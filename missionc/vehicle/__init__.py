"""Vehicle and autopilot facts, below every stage: motion primitives, leg times, the clock,
firmware profiles, take-off and landing columns, landing spots, the autopilot path margins
and the closest approach of two drones. Stages read vehicle facts only from here."""
