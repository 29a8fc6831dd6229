"""The iCub humanoid, derived from the official icub-models URDF."""
