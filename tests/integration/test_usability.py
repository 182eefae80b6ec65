"""What a new user meets first: one-line errors with suggestions, a failed run that does
not block its rerun, ``rollout`` reproducing evaluate's episode, ``ship`` that does not
overwrite a published model."""

from __future__ import annotations

import argparse
import json

import pytest

from washenv.cli import main
from washenv.evaluation.harness import evaluate
from washenv.evaluation.run.jobs import EvalConfig

SHORT = ["--profile-duration", "3"]


def _one_line_error(capsys, argv) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_an_unknown_env_key_is_one_line_naming_it_and_the_allowed_ones(capsys, tmp_path):
    err = _one_line_error(capsys, ["evaluate", "--policy", "rule", "--env",
                                   "contrl_period=0.1", "--out", str(tmp_path / "x")])
    assert "'contrl_period'" in err and "did you mean 'control_period'" in err
    assert "allowed:" in err and "history" in err
    assert not (tmp_path / "x").exists()


def test_did_you_mean_for_policy_load_and_config_names(capsys, tmp_path):
    out = str(tmp_path / "x")
    err = _one_line_error(capsys, ["evaluate", "--policy", "schedule:tunned", "--out", out])
    assert "did you mean 'schedule:tuned'" in err
    err = _one_line_error(capsys, ["evaluate", "--policy", "uncontroled", "--out", out])
    assert "did you mean 'uncontrolled'" in err
    err = _one_line_error(capsys, ["evaluate", "--policy", "rule", "--load", "heavy-1.4",
                                   "--out", out])
    assert "did you mean 'heavy-1.4kg'" in err
    err = _one_line_error(capsys, ["evaluate", "--policy", "rule", "--loads", "tset",
                                   "--out", out])
    assert "did you mean 'test'" in err
    err = _one_line_error(capsys, ["evaluate", "--policy", "rule", "--env-config", "papr",
                                   "--out", out])
    assert "did you mean 'paper'" in err
    err = _one_line_error(capsys, ["rollout", "--policy", "rule", "--load", "test-id-4",
                                   "--out", out])
    assert "did you mean 'test-id-04'" in err


def test_a_failed_run_never_blocks_its_own_rerun(tmp_path):
    config = EvalConfig(policies=("uncontrolled",), load_names=("heavy-1.0kg",),
                        env_kwargs={"profile": {"ramp": {"duration": 1.2}}})

    def broken(job, built=None):
        raise ValueError("the episode failed")

    out = tmp_path / "run"
    with pytest.raises(ValueError, match="the episode failed"):
        evaluate(config, out, episode_fn=broken)
    assert (out / "config.json").is_file() and not (out / "episodes.csv").exists()
    rows = evaluate(config, out)  # the corrected rerun: no --overwrite needed
    assert [r["load"] for r in rows] == ["heavy-1.0kg"]
    with pytest.raises(ValueError, match="not empty"):  # results exist now: refused
        evaluate(config, out)


def test_rollout_reproduces_evaluates_episode_and_finds_a_load_in_any_set(tmp_path):
    from washenv.cli import build_parser
    from washenv.cli.rollout import rollout_job
    from washenv.evaluation.run.episodes import run_episode

    rows = evaluate(EvalConfig(policies=("rule",), loads="test-id",
                               load_names=("test-id-04",),
                               env_kwargs={"profile": {"ramp": {"duration": 3.0}}}),
                    tmp_path / "eval")
    args = build_parser().parse_args(["rollout", "--policy", "rule", "--load", "test-id-04",
                                      *SHORT])
    job = rollout_job(args)  # no --loads: found in test-id, with evaluate's seed
    assert (job.load["name"], job.seed) == ("test-id-04", 4) == (rows[0]["load"],
                                                                   rows[0]["seed"])
    row, _ = run_episode(job)
    assert {k: v for k, v in row.columns().items() if k != "wall_s"} == {
        k: v for k, v in rows[0].items() if k != "wall_s"}
    draw = rollout_job(build_parser().parse_args(["rollout", "--load", "train-s5-2", *SHORT,
                                                  "--seed", "5"]))
    assert (draw.load["name"], draw.seed) == ("train-s5-2", 7)
    with pytest.raises(ValueError, match=r"--load 'nowhere': no such load in any load set"):
        rollout_job(argparse.Namespace(**{**vars(args), "load": "nowhere"}))


def test_ship_refuses_to_overwrite_a_shipped_model_without_force(tmp_path, capsys):
    run = tmp_path / "run"
    (run / "best").mkdir(parents=True)
    (run / "best" / "model.json").write_text(json.dumps({"format": "x"}))
    (run / "best" / "policy.pt").write_bytes(b"weights")
    for extra in ("curves.png", "validation.csv"):
        (run / extra).write_text("x")
    (run / "run.json").write_text(json.dumps({"finished": True, "config": {"name": "c"},
                                              "seed": 0, "timesteps": 1, "wall_s": 1.0}))
    models = tmp_path / "models"
    argv = ["ship", str(run), "--models", str(models)]
    assert main(argv) == 0
    shipped = models / "ppo-c-seed0" / "policy.pt"
    assert shipped.read_bytes() == b"weights"
    (run / "best" / "policy.pt").write_bytes(b"retrained")
    err = _one_line_error(capsys, argv)
    assert "--force" in err and shipped.read_bytes() == b"weights"
    assert main([*argv, "--force"]) == 0 and shipped.read_bytes() == b"retrained"


def test_ship_records_the_budget_the_run_finished_under(tmp_path):
    """A run resumed with a lower total keeps a best/ exported under the old one; the
    shipped model is grouped by the run's budget, so it must carry the run's total."""
    run = tmp_path / "run"
    (run / "best").mkdir(parents=True)
    (run / "best" / "model.json").write_text(json.dumps(
        {"format": "x", "config": {"name": "c", "total_timesteps": 300}}))
    (run / "best" / "policy.pt").write_bytes(b"weights")
    for extra in ("curves.png", "validation.csv"):
        (run / extra).write_text("x")
    (run / "run.json").write_text(json.dumps({
        "finished": True, "config": {"name": "c", "total_timesteps": 100}, "seed": 3,
        "timesteps": 100, "wall_s": 2.0}))
    assert main(["ship", str(run), "--models", str(tmp_path / "models")]) == 0
    meta = json.loads((tmp_path / "models" / "ppo-c-seed3" / "model.json").read_text())
    assert meta["config"]["total_timesteps"] == 100 and meta["run"]["timesteps"] == 100
