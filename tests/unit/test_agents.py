"""Policies: the Table 1 rule's bins, the baselines, the registry's errors."""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from _support import ROOT

from washenv import baseline_files as tuned
from washenv.envs.spin_cycle_v0 import SIGNAL_SCALES
from washenv.params import MachineParams
from washenv.plant.linear import plant_modes
from washenv.policy import PolicyContext
from washenv_agents import registry
from washenv_agents.damper_schedules import ScheduleLevel, parse_schedule
from washenv_agents.registry import make_policy
from washenv_agents.spin_cycle.cycle_baselines import (
    FixedLevel,
    ResonanceSwitch,
    resonance_band_rpm,
)
from washenv_agents.spin_cycle.rule import GradientRule, table1_level


@pytest.mark.parametrize("level", range(12))
def test_every_table1_bin_and_both_edges(level):
    lo, hi = 50.0 * level, 50.0 * (level + 1)
    assert table1_level(lo) == level  # lower edge belongs to the bin
    assert table1_level(lo + 25.0) == level
    assert table1_level(np.nextafter(hi, 0)) == level  # just below the upper edge
    if level < 11:
        assert table1_level(hi) == level + 1


def test_table1_clamps_negative_and_huge_gradients():
    assert table1_level(-1e-9) == 0 and table1_level(-1e9) == 0
    assert table1_level(600.0) == 11 and table1_level(1e12) == 11
    assert table1_level(0.07, bin_width=0.05) == 1  # a calibrated variant
    with pytest.raises(ValueError, match="bin_width"):
        table1_level(1.0, bin_width=0.0)
    with pytest.raises(ValueError, match="NaN"):
        table1_level(float("nan"))


def _context(names, per_side=False):
    return PolicyContext(tuple(names), dict(SIGNAL_SCALES), MachineParams(), 0.3, 0.6, per_side)


def test_rule_computes_g_from_the_observation_alone():
    names = [f"{s}[t-1]" for s in SIGNAL_SCALES] + list(SIGNAL_SCALES) + ["drum_rpm"]
    rule = GradientRule()
    rule.reset(0, _context(names))
    obs = np.zeros(len(names), dtype=np.float32)
    # theta_x rises from 0 to 60 deg over one 0.3 s sample: J rises by 60, G = 200.
    obs[6] = 60.0 / SIGNAL_SCALES["theta_x"]
    assert rule.gradient(obs) == pytest.approx(200.0)
    assert rule.act(obs, {}) == 4
    obs[6] = -obs[6]  # J falls: G < 0 -> level 0
    assert rule.act(obs, {}) == 0


def test_resonance_band_comes_from_the_plants_modes():
    params = MachineParams()
    lo, hi = resonance_band_rpm(params, 0.0)
    from washenv.loads import LoadSpec
    from washenv.plant import Plant
    from washenv.spin_profiles import SpinProfile

    plant = Plant(params, LoadSpec(), SpinProfile.constant(0.0, 1.0))
    f = plant_modes(plant).frequencies_hz
    plant.close()
    assert lo == pytest.approx(60 * f.min()) and hi == pytest.approx(60 * f.max())
    assert 150 < lo < hi < 500
    pol = ResonanceSwitch(margin=0.0)
    pol.reset(0, _context(["drum_rpm"]))
    levels = [pol.act(np.array([rpm / 1000.0], dtype=np.float32), {})
              for rpm in (100, 110, lo + 5, hi - 5, 700, 705)]
    assert levels[2] == 0 and levels[-1] == 11


def test_registry_names_and_errors(tmp_path):
    assert make_policy("uncontrolled").name == "uncontrolled"
    assert make_policy("fixed:7").name == "fixed:7"
    assert make_policy("rule:bin=0.1").bin_width == pytest.approx(0.1)
    for bad, match in (("dance", "unknown"), ("fixed:12", r"0\.\.11|\[0, 11\]"),
                       ("rule:width=3", "bin="), ("ppo:nowhere/model.zip", "does not exist")):
        with pytest.raises(ValueError, match=match):
            make_policy(bad)
    fake = tmp_path / "model.zip"
    fake.write_bytes(b"PK\x05\x06" + b"\x00" * 18)
    with pytest.raises(ValueError, match="trust-model"):
        make_policy(f"ppo:{fake}")


# ---- the speed schedule -----------------------------------------------------------------

def _rpm_obs(rpm):
    return np.array([rpm / 1000.0], dtype=np.float32)


def test_schedule_parses_and_names_itself_canonically():
    pol = make_policy("schedule:0@300,11")
    assert isinstance(pol, ScheduleLevel) and pol.name == "schedule:0@300,11"
    assert (pol.levels, pol.breakpoints_rpm) == ((0, 11), (300.0,))
    assert parse_schedule("schedule: 11 @ 220.0, 4@450 ,11") == ((11, 4, 11), (220.0, 450.0))
    assert ScheduleLevel.from_spec("11@220.0,4@450,11").name == "schedule:11@220,4@450,11"
    assert make_policy("schedule:2@312.5,8").name == "schedule:2@312.5,8"
    assert make_policy("schedule:7").name == "schedule:7"  # one piece: a fixed level


@pytest.mark.parametrize("bad", ["schedule:", "schedule:0@300", "schedule:0,11",
                                 "schedule:12", "schedule:-1@300,4", "schedule:0@300,1@300,2",
                                 "schedule:0@400,1@300,2", "schedule:a@300,1",
                                 "schedule:0@fast,1", "schedule:0@-5,1", "schedule:0@nan,1",
                                 "schedule:0@300,11@400", "schedule:1.5@300,2"])
def test_bad_schedules_raise_naming_the_spec_and_the_grammar(bad):
    with pytest.raises(ValueError) as info:
        make_policy(bad)
    msg = str(info.value)
    assert repr(bad) in msg and "L0@R1" in msg and "0..11" in msg, msg


def test_schedule_acts_on_the_observed_drum_speed():
    pol = ScheduleLevel.from_spec("schedule:0@300,4@500,11")
    assert [pol.level_at(r) for r in (0, 299.9, 300, 499, 500, 900)] == [0, 0, 4, 4, 11, 11]
    ctx = _context(["theta_x", "drum_rpm"])
    # constant speed: no rate, no lead; each step starts from the same speed
    for rpm, want in ((100, 0), (100, 0), (350, 4)):
        pol.reset(0, ctx)
        assert pol.act(np.array([0.0, rpm / 1000.0], dtype=np.float32), {}) == want
    pol.reset(0, ctx)
    obs = np.array([5.0, 0.6], dtype=np.float32)  # 600 rpm, index from the context
    assert pol.act(obs, {}) == 11


def test_schedule_switches_early_by_the_actuators_travel_time():
    params = MachineParams()
    a = params.actuator
    lead_0_to_11 = a.latency_s + 11 / a.step_rate_hz
    pol = ScheduleLevel.from_spec("schedule:0@300,11")
    pol.reset(0, _context(["drum_rpm"]))
    dt = 0.6  # the context's control period
    rate = 50.0  # rpm/s
    below = 300.0 - 0.9 * rate * lead_0_to_11  # reached within the lead time
    far = 300.0 - 1.1 * rate * lead_0_to_11  # not yet
    assert pol.act(_rpm_obs(far - rate * dt), {}) == 0
    assert pol.act(_rpm_obs(far), {}) == 0
    pol.reset(0, _context(["drum_rpm"]))
    assert pol.act(_rpm_obs(below - rate * dt), {}) == 0
    assert pol.act(_rpm_obs(below), {}) == 11  # still below 300 rpm, but switching now
    # the first step has no rate: no lead
    pol.reset(0, _context(["drum_rpm"]))
    assert pol.act(_rpm_obs(below), {}) == 0
    # slowing down: the switch back to stiff comes early too
    pol.reset(0, _context(["drum_rpm"]))
    above = 300.0 + 0.9 * rate * lead_0_to_11
    assert pol.act(_rpm_obs(above + rate * dt), {}) == 11
    assert pol.act(_rpm_obs(above), {}) == 0


def test_schedule_lead_depends_on_the_levels_travelled():
    a = MachineParams().actuator
    pol = ScheduleLevel.from_spec("schedule:4@300,6")
    pol.reset(0, _context(["drum_rpm"]))
    assert pol._leads_s == [pytest.approx(a.latency_s + 2 / a.step_rate_hz)]


def test_schedule_per_side_commands_both_sides():
    pol = make_policy("schedule:0@300,11")
    pol.reset(0, _context(["drum_rpm"], per_side=True))
    assert np.array_equal(pol.act(_rpm_obs(500), {}), [11, 11])
    assert np.array_equal(pol.act(_rpm_obs(500), {}), [11, 11])
    pol.reset(0, _context(["drum_rpm"], per_side=True))
    assert np.array_equal(pol.act(_rpm_obs(100), {}), [0, 0])


# ---- tuned baselines read from configs/baselines ----------------------------------------

def _write_tuned(directory, **overrides):
    prov = {"selected_on": "validation", "seeds": list(range(8)), "date": "2025-01-01",
            "command": "washenv tune --split validation --seed 0", "criterion": "headline"}
    files = {"rule-calibrated": {"bin_width": 0.25, **prov,
                                 "scores": {"rule:bin=0.25": 1.0, "rule": 2.0}},
             "fixed-best": {"level": 6, **prov, "scores": {"fixed:6": 1.0}},
             "schedule-tuned": {"schedule": "0@300,11", **prov,
                                "scores": {"schedule:0@300,11": 1.0}}}
    for stem, data in files.items():
        data.update(overrides.get(stem, {}))
        (directory / f"{stem}.yaml").write_text(yaml.safe_dump(data, sort_keys=False))


def test_registry_resolves_the_tuned_baselines_from_yaml(tmp_path, monkeypatch):
    monkeypatch.setattr(tuned, "BASELINES_DIR", tmp_path)
    _write_tuned(tmp_path)
    rule = make_policy("rule:calibrated")
    assert isinstance(rule, GradientRule) and rule.bin_width == 0.25
    assert rule.name == "rule:calibrated"
    fixed = make_policy("fixed:best")
    assert isinstance(fixed, FixedLevel) and fixed.level == 6 and fixed.name == "fixed:best"
    sched = make_policy("schedule:tuned")
    assert isinstance(sched, ScheduleLevel) and sched.name == "schedule:tuned"
    assert (sched.levels, sched.breakpoints_rpm) == ((0, 11), (300.0,))
    assert {"rule:calibrated", "fixed:best", "schedule:tuned"} <= set(registry.SPECS)


@pytest.mark.parametrize("alias", ["rule:calibrated", "fixed:best", "schedule:tuned"])
def test_a_missing_tuned_file_says_which_command_writes_it(tmp_path, monkeypatch, alias):
    monkeypatch.setattr(tuned, "BASELINES_DIR", tmp_path / "nowhere")
    with pytest.raises(ValueError) as info:
        make_policy(alias)
    msg = str(info.value)
    assert alias in msg and "washenv tune --split validation --seed 0" in msg, msg
    assert str(tmp_path / "nowhere") in msg


@pytest.mark.parametrize(("stem", "bad", "alias"), [
    ("fixed-best", {"level": 12}, "fixed:best"),
    ("rule-calibrated", {"bin_width": -1.0}, "rule:calibrated"),
    ("schedule-tuned", {"schedule": "0@300"}, "schedule:tuned"),
])
def test_a_bad_tuned_file_raises_naming_the_file(tmp_path, monkeypatch, stem, bad, alias):
    monkeypatch.setattr(tuned, "BASELINES_DIR", tmp_path)
    _write_tuned(tmp_path, **{stem: bad})
    with pytest.raises(ValueError, match=f"{stem}.yaml"):
        make_policy(alias)
    (tmp_path / f"{stem}.yaml").write_text("- just a list\n")
    with pytest.raises(ValueError, match="mapping"):
        make_policy(alias)


# ---------------------------------------------------------------- the package's layout
def _agents_imports(folder: str) -> dict[str, set[str]]:
    """Module -> the agents modules it imports (lazy imports included), for every module
    under agents/FOLDER; edges to a module's own parent packages are left out (importing
    a submodule runs them, which is no dependency of the submodule's code)."""
    import ast

    root = ROOT
    names = {".".join(("washenv_agents",) + p.relative_to(root / "agents").with_suffix("").parts)
             .removesuffix(".__init__"): p for p in sorted((root / "agents").rglob("*.py"))}
    graph: dict[str, set[str]] = {}
    for name, path in names.items():
        if not name.startswith(f"washenv_agents.{folder}"):
            continue
        deps: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text())):
            mods = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                    [f"{node.module}.{a.name}" for a in node.names] + [node.module or ""]
                    if isinstance(node, ast.ImportFrom) else [])
            for mod in mods:
                while mod and mod not in names:
                    mod = mod.rpartition(".")[0]
                if mod and mod != name and not name.startswith(mod + "."):
                    deps.add(mod)
        graph[name] = deps
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str]:
    """A cycle of ``graph`` (as the list of its modules), or []."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(v: str) -> list[str]:
        state[v] = 1
        path.append(v)
        for w in sorted(graph.get(v, ())):
            if state.get(w) == 1:
                return path[path.index(w):] + [w]
            if w not in state and (found := visit(w)):
                return found
        state[v] = 2
        path.pop()
        return []

    for v in sorted(graph):
        if v not in state and (found := visit(v)):
            return found
    return []


@pytest.mark.parametrize("folder", ["ppo", "training"])
def test_agents_ppo_and_training_have_no_import_cycle(folder):
    graph = _agents_imports(folder)
    assert len(graph) > 3
    assert _cycle(graph) == []
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]


def test_the_pipeline_points_down_from_training_to_ppo():
    """washenv_agents.ppo (the network and its files) knows nothing of training."""
    assert not {d for deps in _agents_imports("ppo").values() for d in deps
                if d.startswith("washenv_agents.training")}
    training = _agents_imports("training")
    assert "washenv_agents.ppo.network" in training["washenv_agents.training.train_config"]


def test_register_commands_adds_train_ship_curves_tune_and_probe():
    import argparse

    from washenv_agents.commands import _probe, _search, _ship, _train, _tune, register_commands

    parser = argparse.ArgumentParser(prog="washenv")
    sub = parser.add_subparsers(dest="command", required=True)
    register_commands(sub)
    assert set(sub.choices) == {"train", "search", "ship", "curves", "tune", "probe"}
    args = parser.parse_args(["train", "--seed", "1", "--seed", "2", "--timesteps", "640"])
    assert args.func is _train and args.seed == [1, 2] and args.timesteps == 640
    assert args.config == "j_v" and args.out == "runs" and args.backend == "process"
    assert parser.parse_args(["ship", "runs/x"]).func is _ship
    search = parser.parse_args(["search", "--config", "spin"])
    assert search.func is _search and search.spec == "spin" and search.config == ["spin"]
    assert (search.out, search.results) == ("runs/search", "docs/results/search")
    tune = parser.parse_args(["tune"])
    assert tune.func is _tune and tune.split == "validation" and tune.workers == 2
    probe = parser.parse_args(["probe", "--model", "models/x"])
    assert probe.func is _probe and probe.fit == "spin-validation" and probe.test == "spin-test-id"


def _subcommands(parser) -> set[str]:
    import argparse

    return {name for a in parser._actions if isinstance(a, argparse._SubParsersAction)
            for name in a.choices}


def test_the_washenv_cli_gets_the_training_commands_from_the_entry_point(monkeypatch):
    """washenv's CLI adds the commands of every ``washenv.commands`` entry point; one that
    cannot be imported is skipped with a warning, and the other commands still work."""
    from importlib import metadata

    from washenv import cli

    eps = {ep.name: ep.value for ep in metadata.entry_points(group="washenv.commands")}
    assert eps.get("washenv_agents") == "washenv_agents.commands:register_commands"
    assert {"spin", "evaluate", "train", "ship", "tune"} <= _subcommands(cli.build_parser())

    broken = metadata.EntryPoint(name="broken", value="no_such_module_xyz:hook",
                                 group="washenv.commands")
    monkeypatch.setattr(metadata, "entry_points", lambda group: [broken])
    with pytest.warns(UserWarning, match="'broken'.*not available"):
        parser = cli.build_parser()
    assert "train" not in _subcommands(parser) and "evaluate" in _subcommands(parser)
    assert parser.parse_args(["spin"]).func is not None
