"""`phri-demo sweep`: the safety stop on and off over many random episodes and sensor faults.

- :mod:`~demo.sweep.config`: the options, checked before any work;
- :mod:`~demo.sweep.episodes`: the episodes (drawn like the training episodes) and fault windows;
- :mod:`~demo.sweep.truth`: what the script meant, as intervals and onsets;
- :mod:`~demo.sweep.metrics`: one case's figures from its frames;
- :mod:`~demo.sweep.contact`: peak contact force by body region (ISO/TS 15066);
- :mod:`~demo.sweep.worker`: one pair (Case 1 and Case 2 of an episode under a fault);
- :mod:`~demo.sweep.backends`: in this process, joblib/loky processes or Ray tasks;
- :mod:`~demo.sweep.files`: sweep.csv, sweep_details.jsonl, sweep.json;
- :mod:`~demo.sweep.summary`, :mod:`~demo.sweep.report`: summary.json and report.png;
- :mod:`~demo.sweep.runner`, :mod:`~demo.sweep.console`: the run and what it prints.
"""
