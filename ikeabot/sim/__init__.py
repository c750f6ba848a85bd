"""The pybullet world, the simulated youBots and their skills."""
