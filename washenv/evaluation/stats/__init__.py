"""The statistics of an evaluation: estimators with seeds as the replication unit,
summary.json, per-load and normalised scores."""
