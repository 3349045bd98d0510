"""A build's `state/` folder: the Plan and Trajectory IR written exactly (`write`) and read
back, checked against their schemas and the mission (`read`)."""
