"""The PyBullet demonstrator: the simulated cell, the avatars, simulated perception and the CLI."""
