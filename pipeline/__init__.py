"""The intention and attention recognition method, robot-agnostic (no PyBullet here).

Data flows one way: an :class:`~pipeline.observation.Observation` per frame goes into the
feature extractor, the classifier and the smoother, which say whether the touch is intentional.

- ``observation``, ``skeleton``, ``perception_input``: the per-frame record and how perception
  fills it (skeleton plausibility by limb lengths and reach, the user's wrists as the hands).
- ``features``, ``scaling``, ``feature_sets``: the paper's equations, their [0, 1] scaling
  constants, and the feature subsets (column selections) of its ablation.
- ``models``, ``knn``: the four classifiers with the paper's settings; the robot's fast kNN.
- ``smoothing``, ``runtime``: the 1 s moving window; :class:`~pipeline.runtime.IntentionRecognizer`,
  the per-frame call the robot makes (it refuses a frame it cannot judge rather than raise).
- ``freshness``, ``decision``: inputs with identity and age (a frame seen before or too old is
  refused); when the arm yields (a touch now, intentional, inputs fresh).
- ``datasets``, ``model_io``: dataset CSV files (the paper's layout) and JSON model files.
- ``evaluation``, ``reproduction``, ``paper_results``: metrics, McNemar, and the paper's
  Tables I and II recomputed from its released data beside its published numbers.
"""
