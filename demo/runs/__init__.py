"""The demonstrations people run: one case (`phri-demo run`) or all of them paired (`compare`).

- :mod:`demo.runs.cases`: one case into its scenario folder (in a worker process);
- :mod:`demo.runs.comparison`: every scenario in both cases, then the comparison files;
- :mod:`demo.runs.pool`: the worker processes, stopped cleanly on Ctrl-C or SIGTERM;
- :mod:`demo.runs.outputs`: the output folder (refused when another run's outputs are there)
  and ``run.json``, what made it.
"""
