"""The command line's policy list: `shipped` expands to the exported models."""

from __future__ import annotations

from washenv.cli import DEFAULT_POLICIES, build_parser, expand_policies


def test_shipped_expands_to_every_exported_model(tmp_path):
    for name in ("ppo-b", "ppo-a"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "model.json").write_text("{}")
    (tmp_path / "notes").mkdir()  # no model.json: not a model
    got = expand_policies(["rule", "shipped", "rule"], models=str(tmp_path))
    assert got == ("rule", f"ppo:{(tmp_path / 'ppo-a').as_posix()}",
                   f"ppo:{(tmp_path / 'ppo-b').as_posix()}")
    assert expand_policies(["shipped"], models=str(tmp_path / "none")) == ()
    assert "shipped" in DEFAULT_POLICIES


def test_every_subcommand_parses():
    parser = build_parser()
    for argv in (["spin"], ["evaluate"], ["rollout"], ["train"], ["ship", "runs/x"],
                 ["bench", "--json", "b.json"]):
        assert parser.parse_args(argv).func is not None
