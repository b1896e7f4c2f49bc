"""Geometry both methods share: rotations and DJI's angle conventions, UTM
and geodesy, the camera and its lens, terrain surfaces and ray casting,
measuring on the ground."""
