"""`washenv list loads|policies|configs|models`."""

from __future__ import annotations

import json

import pytest

from washenv.cli import main
from washenv.listing import LIST_WHAT, list_models


def _out(capsys, what: str) -> str:
    assert main(["list", what]) == 0
    return capsys.readouterr().out


def test_list_loads_names_every_load_of_the_fixed_sets(capsys):
    text = _out(capsys, "loads")
    assert "test: fixed, 12 loads" in text and "heavy-front-1.2kg" in text
    assert "validation: fixed, 8 loads" in text and "validation-07" in text
    assert "train: distribution" in text and "lump_mass 0.3..0.8" in text
    assert "--load NAME" in text


def test_list_policies_gives_the_grammar_and_the_tuned_choices(capsys):
    text = _out(capsys, "policies")
    for spec in ("fixed:K", "rule:bin=W", "schedule:L0@R1,L1@R2,L2", "ppo:DIR",
                 "ppo:FILE.zip", "shipped"):
        assert spec in text
    assert "fixed:best" in text and "level = " in text and "fixed-best.yaml" in text
    assert "rule:calibrated" in text and "bin_width = " in text


def test_list_configs_gives_env_and_ppo_configs(capsys):
    text = _out(capsys, "configs")
    assert "rl " in text and "control_period=0.1" in text and "window_rms=True" in text
    assert "headline     env config rl, reward headline" in text
    assert "j_v          env config paper, reward j_v_paper" in text


def test_list_models_gives_config_and_seed(tmp_path, capsys):
    d = tmp_path / "ppo-x-seed3"
    d.mkdir()
    (d / "model.json").write_text(json.dumps({"config": {"name": "x"}, "seed": 3,
                                              "observation_dim": 40,
                                              "env": {"config": "rl", "load": "train"}}))
    (tmp_path / "notes").mkdir()
    text = list_models(tmp_path)
    assert "ppo-x-seed3" in text and "config x, seed 3, obs 40" in text
    assert "config=rl" in text and "notes" not in text
    assert "no exported models" in list_models(tmp_path / "none")
    shipped = _out(capsys, "models")
    assert "ppo-j_v-seed0" in shipped and "config j_v, seed 0" in shipped


def test_list_refuses_anything_else(capsys):
    assert set(LIST_WHAT) == {"loads", "policies", "configs", "models"}
    with pytest.raises(SystemExit):
        main(["list", "everything"])
