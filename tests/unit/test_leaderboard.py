"""docs/leaderboard.md is what the committed results give (regenerate it with
`washenv leaderboard` after adding a result)."""

from __future__ import annotations

import json
from pathlib import Path

from washenv.evaluation.report.leaderboard import (
    BLOCK_END,
    BLOCK_START,
    detail,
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
    assert "| rule |  |  | 0.6 s, IMU 0.3 s, history 2 |  |  | 1.18 [1.07, 1.35] |" in text
    assert "SpinControl-v1" not in text  # no results of that task: no table


def test_the_readmes_results_blocks_are_up_to_date() -> None:
    """Every number of the README's results tables comes from a committed summary.json."""
    text = (ROOT / "README.md").read_text()
    blocks = ["SpinCycle-v0"]
    if (ROOT / "docs" / "results" / "spin-test-id" / "summary.json").is_file():
        blocks += ["SpinControl-v1"]
    for block in blocks:
        assert BLOCK_START.format(task=block) in text
    assert readme_with_results(text, ROOT / "docs" / "results") == text
    # The detail (means, IQMs, worst loads, paired differences) is the leaderboard's.
    page = (ROOT / "docs" / "leaderboard.md").read_text()
    assert page == render(ROOT / "docs" / "results")
    for task in blocks:
        assert f"### {task}: the detail" in page


def test_a_results_block_is_rewritten_and_the_rest_kept(tmp_path: Path) -> None:
    split = tmp_path / "test-id"
    split.mkdir()
    summary = {"config": {}, "policies": {"rule": {"headline": {"mean": 1.18, "ci_low": 1.07,
                                                               "ci_high": 1.35}}}}
    (split / "summary.json").write_text(json.dumps(summary))
    start = BLOCK_START.format(task="SpinCycle-v0")
    text = f"intro\n{start}\nstale\n{BLOCK_END}\noutro\n"
    new = readme_with_results(text, tmp_path)
    assert new.startswith(f"intro\n{start}\n| policy | normalised (test-id) |")
    assert "| rule |  |  | 1.18 [1.07, 1.35] |" in new and "stale" not in new
    assert new.endswith(f"{BLOCK_END}\noutro\n")


def _detail_summary(gap_ci_low: float) -> dict:
    return {
        "config": {"env_id": "washenv/SpinControl-v1"},
        "policies": {"firmware": {"headline": {"mean": 6.3, "ci_low": 5.8, "ci_high": 7.1,
                                               "iqm": 6.0, "iqm_ci_low": 5.7,
                                               "iqm_ci_high": 6.3}},
                     "oracle": {"headline": {"mean": 5.6}}},
        "groups": {"PPO-x": {"policies": ["ppo:a", "ppo:b"], "training_seeds": [0, 1],
                             "metrics": {"headline": {"mean": 6.0, "ci_low": 5.9,
                                                      "ci_high": 6.1}},
                             "headline_iqm": {"iqm": 5.9, "iqm_ci_low": 5.8,
                                              "iqm_ci_high": 6.0},
                             "headline_minus": {"firmware": {"mean": -0.3, "ci_low": -0.5,
                                                             "ci_high": -0.1}}}},
        "per_load": {"l0": {"firmware": 8.4, "PPO-x": 6.5, "oracle": 6.2},
                     "l1": {"firmware": 4.2, "PPO-x": 6.6, "oracle": 5.0}},
        "normalized": {"entries": {
            "firmware": {"iqm": 40.0, "iqm_ci_low": 20.0, "iqm_ci_high": 60.0, "mean": 35.0},
            "oracle": {"iqm": 100.0, "iqm_ci_low": 100.0, "iqm_ci_high": 100.0,
                       "mean": 100.0},
            "PPO-x": {"iqm": 70.0, "iqm_ci_low": 65.0, "iqm_ci_high": 75.0, "mean": 68.0}}},
        "probability_of_improvement": {"PPO-x": {"firmware": {"p": 0.75}}},
        "gap_closed": {"baseline": "firmware", "baseline_mean": 6.3, "gap": 0.7,
                       "gap_ci_low": gap_ci_low, "gap_ci_high": 1.1,
                       "resolved": gap_ci_low > 0.0,
                       "entries": {"firmware": {"gap_closed": 0.0},
                                   "oracle": {"gap_closed": 1.0},
                                   "PPO-x": {"gap_closed": 0.43, "ci_low": 0.2,
                                             "ci_high": 0.6, "n_seeds": 2}}}}


def test_the_detail_table_reads_normalised_iqm_worst_load_gap_and_paired_differences(
        tmp_path: Path):
    split = tmp_path / "spin-test-id"
    split.mkdir()
    (split / "summary.json").write_text(json.dumps(_detail_summary(gap_ci_low=0.3)))
    text = detail(tmp_path, "SpinControl-v1")
    assert "| PPO-x (2 seeds) | 70.0 [65.0, 75.0] | 68.0 | 6.00 [5.90, 6.10] | " \
           "5.90 [5.80, 6.00] | l1: 6.60 | 0.43 [0.20, 0.60] |" in text
    assert "| firmware | 40.0 [20.0, 60.0] | 35.0 | 6.30 [5.80, 7.10] | 6.00 [5.70, 6.30] | " \
           "l0: 8.40 | 0.00 |" in text
    assert "| spin-test-id | -0.30 [-0.50, -0.10]; P 0.75 |" in text
    # rows by normalised IQM: the oracle, the learner, the firmware
    assert text.index("| oracle |") < text.index("| PPO-x") < text.index("| firmware |")
    assert "within noise" not in text


def test_a_gap_whose_denominator_ci_includes_zero_prints_within_noise(tmp_path: Path):
    split = tmp_path / "spin-test-id"
    split.mkdir()
    (split / "summary.json").write_text(json.dumps(_detail_summary(gap_ci_low=-0.1)))
    text = detail(tmp_path, "SpinControl-v1")
    assert "gap closed" not in text.split("within noise")[0].splitlines()[2]  # no column
    assert "| 0.43 [0.20, 0.60] |" not in text and "| 0.00 |" not in text
    assert ("Gap closed on `spin-test-id`: within noise (B - oracle = 0.7 [-0.1, 1.1], "
            "B = firmware: its CI includes zero).") in text
    page = render(tmp_path)
    assert "gap closed" not in page.split("## SpinControl-v1")[1].splitlines()[2]
    assert "within noise" in page


def test_the_committed_spin_cycle_gap_is_within_noise_and_spin_controls_resolved() -> None:
    """SpinCycle's best baseline is 0.02 % (test-id) and 0.5 % (test) from its oracle: no
    gap closed is printed there; SpinControl's 3-4 % is."""
    page = (ROOT / "docs" / "leaderboard.md").read_text()
    cycle, spin = page.split("\n## SpinControl-v1")
    assert "Gap closed on `test-id`: within noise" in cycle
    assert "Gap closed on `test`: within noise" in cycle
    assert "gap closed" not in cycle.split("## SpinCycle-v0")[1].splitlines()[2]
    # resolved: said under the table, each row's in the detail (not the main table)
    assert "Gap closed on `spin-test-id`: B - oracle = " in spin
    assert "B = firmware:vibration: resolved" in spin
    assert "gap closed" not in spin.splitlines()[2]
    assert "| gap closed |" in spin.split("### SpinControl-v1: the detail")[1]


def _two_split_summaries(tmp_path: Path, test_ci: tuple[float, float]) -> None:
    for split, ci in (("spin-test-id", (65.0, 75.0)), ("spin-test", test_ci)):
        (tmp_path / split).mkdir()
        summary = _detail_summary(gap_ci_low=0.3)
        summary["normalized"]["entries"]["PPO-x"].update(
            {"iqm": sum(ci) / 2, "iqm_ci_low": ci[0], "iqm_ci_high": ci[1]})
        (tmp_path / split / "summary.json").write_text(json.dumps(summary))


def test_the_ood_gap_is_within_noise_where_the_splits_intervals_overlap(tmp_path: Path):
    _two_split_summaries(tmp_path, test_ci=(40.0, 50.0))
    row = next(line for line in render(tmp_path).splitlines()
               if line.startswith("| PPO-x |"))
    assert row.split(" | ")[3] == "25.0"  # 70 - 45, intervals apart
    other = tmp_path / "overlap"
    other.mkdir()
    _two_split_summaries(other, test_ci=(60.0, 70.0))
    row = next(line for line in render(other).splitlines() if line.startswith("| PPO-x |"))
    assert row.split(" | ")[3] == "within noise (5.0)"
    # the oracle's exact 100 on both splits is an exact gap, not noise
    assert next(line for line in render(other).splitlines()
                if line.startswith("| oracle |")).split(" | ")[3] == "0.0"


def test_the_main_table_gives_p_of_improvement_over_the_best_baseline(tmp_path: Path):
    split = tmp_path / "spin-test-id"
    split.mkdir()
    summary = _detail_summary(gap_ci_low=0.3)
    summary["probability_of_improvement"]["PPO-x"]["firmware"].update(
        {"ci_low": 0.6, "ci_high": 0.9})
    (split / "summary.json").write_text(json.dumps(summary))
    lines = render(tmp_path).split("## SpinControl-v1")[1].splitlines()
    head = lines[2].split(" | ")
    col = head.index("P(better than firmware) (spin-test-id)")
    cells = {line.split(" | ")[0]: line.split(" | ") for line in lines[4:7]}
    assert cells["| PPO-x"][col] == "0.75 [0.60, 0.90]"
    assert cells["| firmware"][col] == "(B)"
