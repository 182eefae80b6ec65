"""docs/leaderboard.md is what the committed results give (regenerate it with
`washenv leaderboard` after adding a result)."""

from __future__ import annotations

import json
from pathlib import Path

from washenv.evaluation.report.leaderboard import render

ROOT = Path(__file__).resolve().parents[2]


def test_the_committed_leaderboard_is_up_to_date() -> None:
    assert (ROOT / "docs" / "leaderboard.md").read_text() == render(ROOT / "docs" / "results")


def test_every_row_reads_its_summary(tmp_path: Path) -> None:
    split = tmp_path / "test-id"
    split.mkdir()
    summary = {"config": {"policy_env": {"rule": {"env": {}, "source": "canonical"}}},
               "policies": {"rule": {"headline": {"mean": 1.18, "ci_low": 1.07,
                                                   "ci_high": 1.35}}}}
    (split / "summary.json").write_text(json.dumps(summary))
    text = render(tmp_path)
    assert "| rule | 0.6 s, IMU 0.3 s, history 2 |  |  | 1.18 [1.07, 1.35] |" in text
    assert "SpinControl-v0" not in text  # no results of that task: no table
