"""The hyperparameter search (agents/training/search.py): its spec's checks, its trials,
the ranking it writes, resuming, and one real trial through ``washenv search``."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest
from _support import TINY_PPO

pytest.importorskip("stable_baselines3")

from washenv_agents.training.search import (  # noqa: E402
    SearchSpec,
    adoption,
    run_search,
    seed_spread,
)
from washenv_agents.training.train_config import TrainConfig  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def _spec(tmp_path: Path, **changes) -> Path:
    data = {"configs": ["spin"], "grid": {"learning_rate": [0.0001, 0.001],
                                          "ent_coef": [0.0, 0.01]},
            "seed": 7, "total_timesteps": 4096, "validation_every": 2048, **changes}
    path = tmp_path / "trial-spec.yaml"
    path.write_text(json.dumps(data))  # JSON is YAML
    return path


def test_the_shipped_search_has_a_trial_per_grid_point_that_changes_only_the_grid():
    spec = SearchSpec.from_yaml("spin")
    for name in spec.configs:
        config = TrainConfig.from_yaml(name)
        trials = spec.trials(config)
        assert len(trials) == 6 and len({t.name for t in trials}) == 6
        points = {(t.ppo["learning_rate"], t.ppo["ent_coef"]) for t in trials}
        assert points == {(lr, ent) for lr in (0.0001, 0.0003, 0.001) for ent in (0.0, 0.01)}
        for t in trials:
            same = {k: v for k, v in t.ppo.items() if k not in ("learning_rate", "ent_coef")}
            assert same == {k: v for k, v in config.ppo.items()
                            if k not in ("learning_rate", "ent_coef")}
            assert (t.env, t.algorithm, t.residual, t.net_arch, t.select_on,
                    t.validation_loads) == (config.env, config.algorithm, config.residual,
                                            config.net_arch, config.select_on,
                                            config.validation_loads)
            assert (t.total_timesteps, t.validation_every) == (61440, 30720)


@pytest.mark.parametrize("changes, named", [
    ({"grid": {"learning_rat": [0.001]}}, "grid.learning_rat"),
    ({"grid": {"learning_rate": [0.0, 0.001]}}, "ppo.learning_rate"),
    ({"grid": {"ent_coef": [0.01, 0.01]}}, "grid.ent_coef"),
    ({"configs": ["no-such-config"]}, "no-such-config"),
    ({"seed": -1}, "seed"),
    ({"budget": 10}, "budget"),
])
def test_a_bad_search_spec_is_refused_naming_its_field(tmp_path, changes, named):
    with pytest.raises(ValueError, match=named.replace(".", r"\.")):
        SearchSpec.from_yaml(_spec(tmp_path, **changes))


def test_a_search_over_a_test_split_is_refused(tmp_path):
    config = tmp_path / "peek.yaml"
    config.write_text((ROOT / "configs" / "ppo" / "spin.yaml").read_text()
                      .replace("validation_loads: spin-validation",
                               "validation_loads: spin-test-id"))
    with pytest.raises(ValueError, match="held out"):
        SearchSpec.from_yaml(_spec(tmp_path, configs=[str(config)]))


def test_the_search_ranks_by_the_best_validation_and_resumes(tmp_path):
    """A stand-in for training: each trial's validation headline is a known function of
    its point, so the ranking, the tables and what a rerun trains are all checked."""
    calls: list[str] = []

    def fake_train(config, seed, out, *, resume, progress):
        calls.append(out.parent.name)
        out.mkdir(parents=True, exist_ok=True)
        lr, ent = config.ppo["learning_rate"], config.ppo["ent_coef"]
        # worse at the end than at the first validation for lr 0.001: best is the first
        rows = [{"timesteps": 2048, "headline": 5.0 + 1000 * abs(lr - 0.0001) + ent},
                {"timesteps": 4096, "headline": 6.0 - 1000 * lr + 10 * ent}]
        summary = {"timesteps": 4096, "wall_s": 1.0, "finished": True, "interrupted": False,
                   "validation": rows}
        (out / "run.json").write_text(json.dumps(summary))
        return summary

    spec = SearchSpec.from_yaml(_spec(tmp_path))
    stale = tmp_path / "out" / spec.name / "spin" / "learning_rate-0.0001_ent_coef-0" / "seed7"
    stale.mkdir(parents=True)
    (stale / "leftover.txt").write_text("killed before its first checkpoint")
    rows = run_search(spec, tmp_path / "out", train_fn=fake_train)
    assert len(calls) == 4 and not (stale / "leftover.txt").exists()
    best = {r["trial"]: (r["best_headline"], r["at_steps"]) for r in rows}
    assert best["learning_rate-0.001_ent_coef-0"] == (pytest.approx(5.0), 4096)
    assert best["learning_rate-0.0001_ent_coef-0"] == (pytest.approx(5.0), 2048)
    assert best["learning_rate-0.001_ent_coef-0.01"] == (pytest.approx(5.1), 4096)
    base = tmp_path / "out" / spec.name
    with (base / "search.csv").open() as f:
        assert [r["trial"] for r in csv.DictReader(f)] == [r["trial"] for r in rows]
    table = (base / "search.md").read_text().splitlines()
    first = next(i for i, line in enumerate(table) if line.startswith("|---"))
    assert table[first + 1].startswith("| 0.0001 | 0 | 5.000 |")  # ties: the file's order
    assert table[first + 3].startswith("| 0.0001 | 0.01 | 5.010 |")

    again = run_search(spec, tmp_path / "out", train_fn=fake_train)
    assert len(calls) == 4 and again == rows  # finished trials are read back, not retrained

    (base / "spin" / "learning_rate-0.001_ent_coef-0.01" / "seed7" / "run.json").unlink()
    partial = run_search(spec, tmp_path / "out", train_fn=fake_train, train=False)
    assert len(calls) == 4 and [r["trial"] for r in partial] == [r["trial"] for r in rows[:3]]
    assert "0.001 | 0.01" not in (base / "search.md").read_text()


def test_a_winner_is_adopted_only_beyond_the_configs_seed_spread(tmp_path):
    """The seed spread comes from the shipped exports' curves within the search's budget;
    the best trial must beat the config's own point by more than 2 sqrt(2) SD."""
    config = TrainConfig.from_yaml("spin")
    for seed, curve in enumerate(([(2048, 8.0), (4096, 7.9), (8192, 1.0)],
                                  [(2048, 8.2), (4096, 8.1)], [(2048, 8.3), (4096, 8.0)])):
        export = tmp_path / f"ppo-spin-seed{seed}"
        export.mkdir()
        export.joinpath("validation.csv").write_text(
            "timesteps,return,j_v_sum,headline,wall_s\n"
            + "".join(f"{t}.0,{-h},4.2,{h},1.0\n" for t, h in curve))
    spread = seed_spread(config, tmp_path, 4096)  # 8192's 1.0 is past the budget
    assert spread == pytest.approx([7.9, 8.1, 8.0])
    bar = 2 * 2 ** 0.5 * 0.1  # SD of 7.9, 8.1, 8.0 is 0.1
    rows = [{"trial": "a", "best_headline": 8.0 - bar - 0.01},
            {"trial": "own", "best_headline": 8.0}]
    assert adoption(rows, "best_headline", False, "own", spread, 4096).endswith("adopt it.")
    rows[0]["best_headline"] = 8.0 - bar + 0.01
    assert "keep the config" in adoption(rows, "best_headline", False, "own", spread, 4096)
    assert "no seed spread" in adoption(rows, "best_headline", False, "own", spread[:1], 4096)


def test_an_interrupted_trial_stops_the_search_for_a_rerun(tmp_path):
    def interrupted(config, seed, out, *, resume, progress):
        return {"timesteps": 0, "interrupted": True, "finished": False, "validation": []}

    with pytest.raises(KeyboardInterrupt, match="rerun to resume"):
        run_search(SearchSpec.from_yaml(_spec(tmp_path)), tmp_path / "out",
                   train_fn=interrupted)


def test_one_real_trial_through_the_command_line(tmp_path):
    spec = _spec(tmp_path, configs=[str(TINY_PPO)], grid={"learning_rate": [0.001]},
                 total_timesteps=64, validation_every=64)
    out = tmp_path / "runs"
    cmd = [sys.executable, "-m", "washenv.cli", "search", "--spec", str(spec), "--out",
           str(out), "--results", str(tmp_path / "tables"), "--quiet"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    trial = out / spec.stem / "tiny_ppo" / "learning_rate-0.001" / "seed7"
    summary = json.loads((trial / "run.json").read_text())
    assert summary["finished"] and summary["config"]["ppo"]["learning_rate"] == 0.001
    assert "1 trials in" in done.stdout and (trial / "best" / "policy.pt").exists()
    assert (tmp_path / "tables" / spec.stem / "search.md").read_text() in done.stdout
