"""The intention and attention recognition method, robot-agnostic (no PyBullet here).

Data flows one way: an :class:`~pipeline.observation.Observation` per frame goes into the
feature extractor, the classifier and the smoother, which say whether the touch is intentional.
"""
