"""The Khepera II (K-Team), a differential-drive robot 70 mm across."""
