"""The command line's policy list: `shipped` expands to the exported models."""

from __future__ import annotations

from pathlib import Path

import pytest

from washenv.cli import MODELS_DIR, build_parser, default_policies, expand_policies


def test_shipped_expands_to_every_exported_model(tmp_path):
    for name in ("ppo-b", "ppo-a"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "model.json").write_text("{}")
    (tmp_path / "notes").mkdir()  # no model.json: not a model
    got = expand_policies(["rule", "shipped", "rule"], models=str(tmp_path))
    assert got == ("rule", f"ppo:{(tmp_path / 'ppo-a').as_posix()}",
                   f"ppo:{(tmp_path / 'ppo-b').as_posix()}")
    with pytest.warns(UserWarning, match="no exported model"):
        assert expand_policies(["shipped"], models=str(tmp_path / "none")) == ()
    # The defaults are the policy plugin's: each task's baselines and its shipped models.
    assert default_policies("washenv/SpinCycle-v0")[-1] == "shipped"
    assert default_policies("washenv/SpinControl-v1") == (
        "full", "cap:best", "firmware", "firmware:vibration", "firmware:manual", "oracle",
        "shipped")
    with pytest.raises(ValueError, match="no policy plugin registers its policies"):
        default_policies("washenv/Hopper-v5")


def test_shipped_resolves_from_package_data_in_any_directory(tmp_path, monkeypatch):
    """The default models folder is package data (washenv.models), not ./models: short
    ``ppo:models/NAME`` specs in the checkout, absolute ones elsewhere, found either way."""
    import json

    def env_id(d: Path) -> str:
        config = json.loads((d / "model.json").read_text()).get("config") or {}
        return config.get("env_id", "washenv/SpinCycle-v0")

    models = [d for d in sorted(MODELS_DIR.iterdir()) if (d / "model.json").is_file()]
    names = [d.name for d in models if env_id(d) == "washenv/SpinCycle-v0"]
    spin = [d.name for d in models if env_id(d) == "washenv/SpinControl-v1"]
    # SpinControl-v1 ships no model yet: SpinControl-v1's retired with it
    assert len(names) >= 1 and len(names) + len(spin) == len(models)
    monkeypatch.chdir(MODELS_DIR.parent)
    assert expand_policies(["shipped"]) == tuple(f"ppo:models/{n}" for n in names)
    # on SpinControl's wet loads, only the models trained on it
    got = expand_policies(["shipped"], env_id="washenv/SpinControl-v1")
    assert got == tuple(f"ppo:models/{n}" for n in spin)
    monkeypatch.chdir(tmp_path)
    got = expand_policies(["shipped"])
    assert got == tuple(f"ppo:{(MODELS_DIR / n).as_posix()}" for n in names)
    assert all(Path(s[4:], "model.json").is_file() for s in got)


def test_every_subcommand_parses():
    parser = build_parser()
    for argv in (["plant"], ["evaluate"], ["rollout"], ["train"], ["ship", "runs/x"],
                 ["bench", "--json", "b.json"]):
        assert parser.parse_args(argv).func is not None
    # The command's old name, an alias for one version.
    assert parser.parse_args(["spin", "--level", "3"]).func is parser.parse_args(["plant"]).func


def test_evaluate_runs_an_episode_that_walks_away_to_the_end():
    """heavy-front-1.2kg walks away under level 0 (the cabinet moves 5 cm by about
    330 rpm); evaluation runs the whole ramp and keeps measuring the sliding, while the
    training-style termination ends the same episode early."""
    from washenv.cli import env_kwargs
    from washenv.evaluation.run.episodes import run_episode
    from washenv.evaluation.run.jobs import Job
    from washenv.loads import load_set

    load = next(ld for ld in load_set("test").loads if ld.name == "heavy-front-1.2kg")
    kwargs = env_kwargs(build_parser().parse_args(["evaluate"]))
    assert "terminate_on" not in kwargs
    job = Job("uncontrolled", load.to_dict(), 0, False, kwargs)
    whole, _ = run_episode(job)
    early, _ = run_episode(Job("uncontrolled", load.to_dict(), 0, False,
                               {**kwargs, "terminate_on": ["walked"]}))
    assert early.termination == "walked" and early.steps < 60
    assert whole.termination == "" and whole.steps == 100
    assert whole.metrics["slip_mm"] > 5 * early.metrics["slip_mm"]
