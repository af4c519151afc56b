"""Skeletons, motions (struct of arrays), rotations and kinematics."""
