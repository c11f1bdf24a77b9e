"""The interactive PyBullet window (`phri-demo gui`)."""
