"""The marXbot (EPFL), a differential-drive robot 170 mm across with a rotating turret."""
