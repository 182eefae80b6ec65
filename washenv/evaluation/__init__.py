"""The evaluation: every policy on the same loads and seeds, the same metrics.

- :mod:`~washenv.evaluation.run`: the plan (jobs), where episodes run (execution), one
  episode's row (episodes), the output directory, the files' schema, the oracle's grids.
- :mod:`~washenv.evaluation.stats`: estimators with seeds as the replication unit,
  summary.json, per-load and normalised scores.
- :mod:`~washenv.evaluation.report`: report.md's tables, the figures, the leaderboard.
- :mod:`~washenv.evaluation.harness` sits on top: plan, run, summarise, then the figures
  and report (``washenv evaluate``); the same from a finished run's files (``washenv
  report``).
"""
