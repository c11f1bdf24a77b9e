"""Simulated perception: keypoints through the rendered depth, gaze, observations."""
