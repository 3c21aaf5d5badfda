"""Vehicle: a 14-DOF car with a driver, producing hub-force histories."""
