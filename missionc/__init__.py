"""missionc: an offline mission compiler for drone fleets installing bird flight diverters."""

__version__ = "0.1.0"
