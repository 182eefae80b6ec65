"""Corrupt, truncated and ill-typed files: a clear ValueError (CLI: exit 2) naming the file
and what is wrong, and nothing on disk overwritten (every byte compared before/after).

Each fault is made for real: a checkpoint or policy.pt cut in half, random bytes, a
model.json cut mid-way, YAML with wrong types or a key given twice.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from _support import ROOT, TINY_PPO

pytest.importorskip("stable_baselines3")

from washenv.params import MachineParams, load_yaml_text, read_yaml_mapping  # noqa: E402
from washenv_agents.ppo import load_ppo_policy  # noqa: E402
from washenv_agents.training.run import run_dir, train  # noqa: E402
from washenv_agents.training.train_config import TrainConfig  # noqa: E402

TINY = TINY_PPO


def _snapshot(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file()}


def _cut(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _cli(*args: str, timeout: int = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "washenv.cli", *args], capture_output=True,
                          text=True, timeout=timeout)


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A finished tiny run (128 steps): base/tiny_ppo/seed4, its checkpoint and exports."""
    base = tmp_path_factory.mktemp("runs")
    config = TrainConfig.from_yaml(TINY)
    train(config, 4, run_dir(base, config, 4), progress=False)
    return base


@pytest.fixture
def run_copy(finished: Path, tmp_path: Path) -> tuple[Path, Path]:
    base = tmp_path / "runs"
    shutil.copytree(finished, base)
    return base, base / "tiny_ppo" / "seed4"


# ---------------------------------------------------------------- checkpoints
def test_resume_from_a_truncated_checkpoint_names_it_and_writes_nothing(run_copy):
    base, run = run_copy
    _cut(run / "checkpoint.zip")
    before = _snapshot(run)
    done = _cli("train", "--config", str(TINY), "--seed", "4", "--out", str(base),
                "--timesteps", "256", "--resume", "--quiet")
    assert done.returncode == 2, done.stderr
    assert f"{run / 'checkpoint.zip'} is not a complete SB3 checkpoint" in done.stderr
    assert "truncated or corrupt" in done.stderr
    assert _snapshot(run) == before


@pytest.mark.parametrize("name,fault,match", [
    ("checkpoint_vecnormalize.pkl", "cut", "checkpoint_vecnormalize.pkl cannot be read"),
    ("checkpoint.zip", "garbage", "checkpoint.zip is not a complete SB3 checkpoint"),
    ("run.json", "cut", "run.json cannot be read"),
])
def test_resume_refuses_other_corrupt_run_files(run_copy, name, fault, match):
    _, run = run_copy
    if fault == "cut":
        _cut(run / name)
    else:
        (run / name).write_bytes(os.urandom(4096))
    before = _snapshot(run)
    with pytest.raises(ValueError, match=match):
        train(TrainConfig.from_yaml(TINY), 4, run, resume=True, total_timesteps=256,
              progress=False)
    assert _snapshot(run) == before


# ---------------------------------------------------------------- exported policies
def _bad_policy_pt(path: Path, fault: str) -> None:
    if fault == "truncated":
        _cut(path)
    else:
        path.write_bytes(b"garbage" + os.urandom(2000))


@pytest.mark.parametrize("fault,match", [
    ("truncated", "is truncated or corrupt"),
    ("garbage", "is not a torch weights file"),
])
def test_bad_policy_pt_is_refused_by_the_loader_and_evaluate(run_copy, tmp_path, fault, match):
    _, run = run_copy
    export = run / "best"
    _bad_policy_pt(export / "policy.pt", fault)
    before = _snapshot(export)
    with pytest.raises(ValueError, match=match) as err:
        load_ppo_policy(export, trust_model=False, name="ppo:bad")
    assert str(export / "policy.pt") in str(err.value)
    out = tmp_path / "ev"
    done = _cli("evaluate", "--policy", f"ppo:{export}", "--loads", "test", "--episodes", "1",
                "--out", str(out), "--quiet")
    assert done.returncode == 2, done.stderr
    assert str(export / "policy.pt") in done.stderr and match in done.stderr
    assert _snapshot(export) == before


@pytest.mark.parametrize("fault,match", [
    ("half", "not a readable JSON file"),
    ("bounds", "observation_bounds"),
    ("arch", "net_arch"),
])
def test_bad_model_json_is_refused_by_the_loader_and_evaluate(run_copy, tmp_path, fault, match):
    _, run = run_copy
    export = run / "final"
    meta_path = export / "model.json"
    if fault == "half":
        _cut(meta_path)  # a half-written file
    else:
        meta = json.loads(meta_path.read_text())
        if fault == "bounds":
            meta["observation_bounds"] = [1.0]
        else:
            meta["net_arch"] = {"pi": 16, "vf": [16]}
        meta_path.write_text(json.dumps(meta))
    before = _snapshot(export)
    with pytest.raises(ValueError, match=match) as err:
        load_ppo_policy(export, trust_model=False, name="ppo:bad")
    assert str(meta_path) in str(err.value)
    done = _cli("evaluate", "--policy", f"ppo:{export}", "--loads", "test", "--episodes", "1",
                "--out", str(tmp_path / "ev"), "--quiet")
    assert done.returncode == 2, done.stderr
    assert str(meta_path) in done.stderr and match in done.stderr
    assert _snapshot(export) == before


# ---------------------------------------------------------------- YAML
def test_ppo_config_of_the_wrong_type_names_the_file_and_field(tmp_path: Path):
    config = tmp_path / "bad_ppo.yaml"
    config.write_text(TINY.read_text().replace("n_steps: 64", 'n_steps: "many"'))
    with pytest.raises(ValueError, match=r"bad_ppo.yaml: ppo.n_steps = 'many'"):
        TrainConfig.from_yaml(config)
    for text, match in (("ppo: [1, 2]\n", "ppo = .*must be a mapping"),
                        ("net_arch: 5\n", "net_arch = 5"), ("n_envs: '2'\n", "n_envs = '2'")):
        config.write_text(text)
        with pytest.raises(ValueError, match=f"bad_ppo.yaml: {match}"):
            TrainConfig.from_yaml(config)
    config.write_text(TINY.read_text().replace("n_steps: 64", 'n_steps: "many"'))
    done = _cli("train", "--config", str(config), "--out", str(tmp_path / "runs"), "--quiet")
    assert done.returncode == 2 and f"{config}: ppo.n_steps = 'many'" in done.stderr
    assert not (tmp_path / "runs").exists()


def test_load_set_and_env_config_of_the_wrong_type_name_the_file(tmp_path: Path):
    import gymnasium as gym

    from washenv.loads import load_set

    loads = tmp_path / "loads.yaml"
    loads.write_text("kind: fixed\nloads:\n  - {name: a, laundry_mass: [1, 2], lumps: []}\n")
    with pytest.raises(ValueError, match=r"loads.yaml: loads\[0\] \('a'\): "
                                         r"load.laundry_mass = \[1, 2\]"):
        load_set(str(loads))
    env = tmp_path / "env.yaml"
    env.write_text("history: 2.5\n")
    with pytest.raises(ValueError, match=r"env.yaml: history = 2.5: must be an integer"):
        gym.make("washenv:washenv/SpinCycle-v0", config=str(env))
    with pytest.raises(ValueError, match=r"^history = 0"):  # an argument's fault, not the file's
        gym.make("washenv:washenv/SpinCycle-v0", config=str(env), history=0)
    gym.make("washenv:washenv/SpinCycle-v0", config=str(env), history=3).close()


def test_duplicate_keys_name_the_file_the_key_and_both_lines(tmp_path: Path):
    import gymnasium as gym

    from washenv.loads import load_set

    ppo = tmp_path / "dup_ppo.yaml"
    ppo.write_text(TINY.read_text().replace("  n_steps: 64\n", "  n_steps: 64\n  n_steps: 128\n"))
    line = TINY.read_text().splitlines().index("  n_steps: 64") + 1
    with pytest.raises(ValueError, match=rf"dup_ppo.yaml: duplicate key 'n_steps' at lines "
                                         rf"{line} and {line + 1}"):
        TrainConfig.from_yaml(ppo)
    loads = tmp_path / "dup_loads.yaml"
    loads.write_text("kind: fixed\nloads:\n  - name: a\n    laundry_mass: 3.0\n    lumps: []\n"
                     "    laundry_mass: 5.0\n")
    with pytest.raises(ValueError, match="dup_loads.yaml: duplicate key 'laundry_mass' at "
                                         "lines 4 and 6"):
        load_set(str(loads))
    env = tmp_path / "dup_env.yaml"
    env.write_text("history: 2\nreward: j_v\nhistory: 4\n")
    with pytest.raises(ValueError, match="dup_env.yaml: duplicate key 'history' at lines 1 "
                                         "and 3"):
        gym.make("washenv:washenv/SpinCycle-v0", config=str(env))
    params = tmp_path / "dup_params.yaml"
    params.write_text("cabinet:\n  foot_mu: 0.4\ncabinet:\n  foot_mu: 0.5\n")
    with pytest.raises(ValueError, match="dup_params.yaml: duplicate key 'cabinet' at lines 1 "
                                         "and 3"):
        MachineParams.from_yaml(params)
    with pytest.raises(ValueError, match="duplicate key 'a' at lines 1 and 1"):
        load_yaml_text("{a: 1, a: 2}", "flow")
    before = ppo.read_bytes()
    done = _cli("train", "--config", str(ppo), "--out", str(tmp_path / "runs"), "--quiet")
    assert done.returncode == 2 and f"{ppo}: duplicate key 'n_steps'" in done.stderr
    assert ppo.read_bytes() == before and not (tmp_path / "runs").exists()
    ok = tmp_path / "ok.yaml"
    ok.write_text("base: &b {x: 1}\nother:\n  <<: *b\n  x: 2\n")  # a merge key may be overridden
    assert read_yaml_mapping(ok, "test")["other"] == {"x": 2}


def test_every_yaml_read_goes_through_the_strict_reader():
    root = ROOT
    offenders = [str(p.relative_to(root)) for d in ("washenv", "agents")
                 for p in (root / d).rglob("*.py") if "yaml.safe_load(" in p.read_text()
                 or "yaml.load(" in p.read_text()]
    assert offenders == []
