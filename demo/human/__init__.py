"""The scripted person: avatar body, its inverse kinematics, builds, hand force and the script driver."""
