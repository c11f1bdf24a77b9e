"""The simulated cell: world, Baxter and its controller, touch skin, camera, workcell."""
