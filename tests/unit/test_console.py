"""Honest console output: how a rollout ended, and errors not glued to a progress bar."""

from __future__ import annotations

from washenv.cli import episode_end, main
from washenv.evaluation.run.schema import EpisodeRow


def _row(steps: int, termination: str, unstable: bool, **detail: object) -> EpisodeRow:
    return EpisodeRow(policy="rule", load="x", seed=0, metrics={}, unstable=unstable,
                      termination=termination, steps=steps, wall_s=0.0,
                      detail={"t_end_s": 19.8, "profile_s": 60.0, "unstable_reason": "",
                              **detail})


def test_episode_end_says_whether_and_why_an_episode_ended_early():
    whole = episode_end(_row(100, "", False, t_end_s=60.0))
    assert whole.startswith("ran the whole profile (100 steps")
    walked = episode_end(_row(33, "walked;lift_off", False))
    assert walked.startswith("ENDED EARLY at t = 19.80 s of 60.00 s, after 33 steps")
    assert "walked (the cabinet walked beyond max_walk)" in walked and "lift_off" in walked
    boom = episode_end(_row(1, "unstable", True, unstable_reason="tub speed 1e9 m/s"))
    assert "became unstable (tub speed 1e9 m/s)" in boom


def test_rollout_prints_how_the_episode_ended(capsys):
    base = ["rollout", "--policy", "uncontrolled", "--load", "heavy-1.0kg",
            "--profile-duration", "1.8"]
    assert main(base) == 0
    assert "ran the whole profile (3 steps" in capsys.readouterr().out
    # 1e7 N m/rad on the tub: beyond explicit stability at 1 ms, blows up in one step.
    assert main([*base, "--env", "overrides.gasket.rotational_stiffness=[1e7, 1e7, 1e7]"]) == 0
    out = capsys.readouterr().out
    assert "ENDED EARLY" in out and "the simulation became unstable (" in out


def test_rollout_lists_the_known_loads_of_an_unknown_name(capsys):
    assert main(["rollout", "--load", "heavy-9kg"]) == 2
    err = capsys.readouterr().err
    assert "'heavy-9kg'" in err and "heavy-1.4kg" in err


def _error_line(err: str) -> str:
    line = next(ln for ln in err.split("\n") if "washenv: error" in ln)
    return line.split("\r")[-1]  # what a terminal shows after the bar's carriage returns


def test_evaluate_errors_stand_on_their_own_line(tmp_path, capsys, monkeypatch):
    # A planning error: no progress bar was drawn at all.
    assert main(["evaluate", "--policy", "dance", "--out", str(tmp_path / "a")]) == 2
    err = capsys.readouterr().err
    assert _error_line(err).startswith("washenv: error: policy 'dance'")
    assert "episode" not in err
    # An error after the bar was drawn: the bar is cleared first.
    import washenv.evaluation.harness as harness

    def failing(config, out, *, overwrite, resume, progress, **_):
        progress(1, 4)
        raise ValueError("worker failed")

    monkeypatch.setattr(harness, "evaluate", failing)
    assert main(["evaluate", "--policy", "rule", "--out", str(tmp_path / "b")]) == 2
    err = capsys.readouterr().err
    assert "1/4" in err  # the bar was there
    assert _error_line(err) == "washenv: error: worker failed"
