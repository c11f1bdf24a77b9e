"""Synthetic training data: randomized episode plans and their parallel generation."""
