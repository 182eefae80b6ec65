"""Running an evaluation: its plan (jobs), where episodes run (execution), one
episode's row (episodes), the output directory and the files' schema, and the
oracle's grids."""
