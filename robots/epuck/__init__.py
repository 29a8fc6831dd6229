"""The e-puck (EPFL / GCtronic), a differential-drive robot 75 mm across."""
