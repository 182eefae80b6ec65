"""docs/leaderboard.md is what the committed results give (regenerate it with
`washenv leaderboard` after adding a result)."""

from __future__ import annotations

import json
from pathlib import Path

from washenv.evaluation.report.leaderboard import (
    BLOCK_END,
    BLOCK_START,
    readme_with_results,
    render,
)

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


def test_the_readmes_results_blocks_are_up_to_date() -> None:
    """Every number of the README's results tables comes from a committed summary.json."""
    text = (ROOT / "README.md").read_text()
    assert BLOCK_START.format(task="SpinCycle-v0") in text
    assert readme_with_results(text, ROOT / "docs" / "results") == text


def test_a_results_block_is_rewritten_and_the_rest_kept(tmp_path: Path) -> None:
    split = tmp_path / "test-id"
    split.mkdir()
    summary = {"config": {}, "policies": {"rule": {"headline": {"mean": 1.18, "ci_low": 1.07,
                                                               "ci_high": 1.35}}}}
    (split / "summary.json").write_text(json.dumps(summary))
    start = BLOCK_START.format(task="SpinCycle-v0")
    text = f"intro\n{start}\nstale\n{BLOCK_END}\noutro\n"
    new = readme_with_results(text, tmp_path)
    assert new.startswith(f"intro\n{start}\n| policy | test-id |")
    assert "| rule | 1.18 [1.07, 1.35] |" in new and "stale" not in new
    assert new.endswith(f"{BLOCK_END}\noutro\n")
