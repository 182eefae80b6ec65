"""Load distributions and load sets: reproducible sampling, bad features and bad YAML."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from _support import ROOT

from washenv.loads import (
    ChoiceFeature,
    LoadDistribution,
    LoadSet,
    LoadSpec,
    UniformFeature,
    load_set,
)
from washenv.params import CONFIG_DIR

TRAIN = load_set("train")
TEST = load_set("test")
VALIDATION = load_set("validation")


# ---- reproducibility ------------------------------------------------------------------

def test_sampling_is_reproducible_and_seed_dependent():
    a = TRAIN.loads_for(20, seed=7)
    assert a == TRAIN.loads_for(20, seed=7)
    assert a != TRAIN.loads_for(20, seed=8)
    assert a[:5] == TRAIN.loads_for(5, seed=7)


def test_sampling_never_touches_the_global_rng():
    np.random.seed(123)
    state = np.random.get_state()
    np.random.seed(1)
    a = TRAIN.loads_for(10, seed=4)
    np.random.seed(2)
    b = TRAIN.loads_for(10, seed=4)
    assert a == b
    np.random.seed(123)
    TRAIN.loads_for(10, seed=4)
    after = np.random.get_state()
    assert state[0] == after[0] and np.array_equal(state[1], after[1]) and state[2] == after[2]


def test_sampling_is_the_same_in_another_process():
    code = ("from washenv.loads import load_set\n"
            "print(repr([s.to_dict() for s in load_set('train').loads_for(3, seed=11)]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT).stdout
    assert out.strip() == repr([s.to_dict() for s in TRAIN.loads_for(3, seed=11)])


def test_every_draw_has_its_own_name_the_same_in_any_process():
    a = TRAIN.loads_for(200, seed=3)
    names = [s.name for s in a]
    assert len(set(names)) == 200 and names[:2] == ["train-s3-0", "train-s3-1"]
    assert not set(names) & {s.name for s in TRAIN.loads_for(200, seed=4)}
    assert TRAIN.loads_for(1, seed=3)[0].name == "train-s3-0"  # the same draw, same name
    # one draw per seed (the env's reset): different seeds, different names
    assert len({TRAIN.loads_for(1, seed=s)[0].name for s in range(50)}) == 50
    assert TRAIN.distribution.sample(np.random.default_rng(0), 7).name == "train-000007"
    # fixed sets keep the names written in their files
    assert [s.name for s in TEST.loads_for(len(TEST), seed=5)] == [s.name for s in TEST.loads]
    assert VALIDATION.loads[0].name == "validation-00"


def test_env_draws_from_a_load_set_are_named_apart_and_reproducibly():
    from washenv.envs.spin_cycle_v0 import SpinCycleEnv

    def names(seed: int) -> list[str]:
        env = SpinCycleEnv(load="train", profile={"ramp": {"duration": 0.6}})
        try:
            out = [env.reset(seed=seed)[1]["load"]]
            out += [env.reset()[1]["load"] for _ in range(2)]
        finally:
            env.close()
        return out

    first = names(0)
    assert len(set(first)) == 3 and all(n.startswith("train-s") for n in first)
    assert names(0) == first and names(1) != first


def test_fixed_sets_cycle_their_loads_in_order_whatever_the_seed():
    loads = TEST.loads_for(len(TEST) + 3, seed=0)
    assert loads[:len(TEST)] == list(TEST.loads)
    assert loads[len(TEST):] == list(TEST.loads[:3])
    assert TEST.loads_for(5, seed=99) == loads[:5]
    with pytest.raises(TypeError):
        len(TRAIN)


@pytest.mark.parametrize(("n", "seed"), [(-1, 0), (2, -1), (2, 1.5), (True, 0)])
def test_loads_for_rejects_bad_arguments(n, seed):
    with pytest.raises(ValueError):
        TRAIN.loads_for(n, seed)


def test_features_sample_within_bounds():
    rng = np.random.default_rng(0)
    f = UniformFeature("lump_radius", 0.16, 0.24, 0.2)
    xs = [f.sample(rng) for _ in range(300)]
    assert all(f.contains(x) for x in xs) and min(xs) >= 0.16 and max(xs) <= 0.24
    c = ChoiceFeature("n_lumps", (1, 2, 3), 1)
    ks = {c.sample(rng) for _ in range(100)}
    assert ks == {1, 2, 3}
    assert UniformFeature("x", 2.0, 2.0, 2.0).sample(rng) == 2.0
    with pytest.raises(TypeError):
        f.sample(None)  # type: ignore[arg-type]


# ---- bad features and bad files -------------------------------------------------------

@pytest.mark.parametrize(("kwargs", "needle"), [
    ({"name": "lump_mass", "lower": 0.8, "upper": 0.3, "default": 0.5}, "lower"),
    ({"name": "lump_mass", "lower": 0.3, "upper": 0.8, "default": 0.9}, "default"),
    ({"name": "lump_mass", "lower": 0.0, "upper": 0.8, "default": 0.5}, "lump_mass.lower"),
    ({"name": "lump_axial", "lower": -0.5, "upper": 1.5, "default": 0.0}, "lump_axial.upper"),
    ({"name": "foot_mu", "lower": 0.4, "upper": float("nan"), "default": 0.5}, "foot_mu"),
])
def test_bad_feature_bounds_raise_naming_the_feature(kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        UniformFeature(**kwargs)


def test_bad_choice_features_raise():
    with pytest.raises(ValueError, match="n_lumps"):
        ChoiceFeature("n_lumps", (1, 2), 3)
    dist = TRAIN.distribution.to_dict()
    with pytest.raises(ValueError, match="n_lumps"):
        LoadDistribution.from_dict("x", {**dist, "n_lumps": {"choices": [1, 5]}})


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    return p


TRAIN_TEXT = (CONFIG_DIR / "loads" / "train.yaml").read_text()
TEST_TEXT = (CONFIG_DIR / "loads" / "test.yaml").read_text()


@pytest.mark.parametrize(("text", "needle"), [
    ("- 1\n- 2\n", "mapping"),
    ("kind: mixture\nfeatures: {}\n", "kind"),
    (TRAIN_TEXT + "seed: 3\n", "seed"),
    (TRAIN_TEXT.replace("  foot_mu:", "  floor_mu:"), "floor_mu"),
    (TRAIN_TEXT.replace("  foot_mu:        {lower: 0.4, upper: 0.7, default: 0.5}\n", ""),
     "foot_mu"),
    (TRAIN_TEXT.replace("{lower: 0.3, upper: 0.8, default: 0.5}",
                        "{lower: 0.8, upper: 0.3, default: 0.5}"), "lump_mass"),
    (TRAIN_TEXT.replace("{lower: 2.0, upper: 5.0, default: 4.0}",
                        "{lower: 2.0, upper: 12.0, default: 4.0}"), "laundry_mass"),
    (TRAIN_TEXT.replace("default: 0.22}", "default: 0.22, sigma: 0.1}"), "sigma"),
    (TRAIN_TEXT.replace("{choices: [1], default: 1}", "{default: 1}"), "choices"),
    ("kind: distribution\n", "features"),
    (TEST_TEXT.replace("mass: 1.4,", "mass: 4.0,"), "lump.mass"),
    (TEST_TEXT.replace("laundry_mass: 6.5", "laundry_mass: 16.5"), "laundry_mass"),
    (TEST_TEXT.replace("name: rear-0.9", "name: front-0.9"), "unique"),
    (TEST_TEXT.replace("    laundry_mass: 0.5\n", ""), "laundry_mass"),
    (TEST_TEXT.replace("axial: -0.9, ", ""), "axial"),
    (TEST_TEXT.replace("foot_mu: 0.85", "foot_mu: 0.85\n    colour: red"), "colour"),
    ("kind: fixed\nloads: []\n", "loads"),
    ("kind: fixed\nfeatures: {}\nloads: []\n", "features"),
])
def test_bad_yaml_raises_naming_the_file_and_the_key(tmp_path, text, needle):
    path = _write(tmp_path, text)
    with pytest.raises(ValueError) as info:
        load_set(path)
    msg = str(info.value)
    assert str(path) in msg and needle in msg, msg


def test_missing_files_and_names_raise_naming_them(tmp_path):
    with pytest.raises(ValueError, match="no-such-set"):
        load_set("no-such-set")
    with pytest.raises(ValueError, match="nothing.yaml"):
        load_set(tmp_path / "nothing.yaml")
    with pytest.raises(ValueError, match="known load sets"):
        load_set(str(tmp_path / "nothing.yaml"))


def test_a_yaml_path_loads_the_same_set_as_its_name():
    assert load_set(CONFIG_DIR / "loads" / "test.yaml") == TEST
    assert load_set(str(CONFIG_DIR / "loads" / "train.yaml")).distribution == TRAIN.distribution


def test_load_set_objects_validate_themselves():
    spec = TEST.loads[0]
    with pytest.raises(ValueError, match="unique"):
        LoadSet.fixed("dup", [spec, spec])
    with pytest.raises(ValueError, match="kind"):
        LoadSet("x", "mixture", loads=(spec,))
    with pytest.raises(ValueError):
        LoadSet.fixed("empty", [])
    assert LoadSet.fixed("one", [spec]).contains(LoadSpec(**{**spec.__dict__, "name": "y"}))


def test_an_evaluation_runs_each_fixed_load_once_or_ten_draws_by_default():
    assert [ld.name for ld in TEST.evaluation_loads(None, 3)] == [ld.name for ld in TEST.loads]
    assert len(TRAIN.evaluation_loads(None, 3)) == 10
    assert TRAIN.evaluation_loads(4, 3) == TRAIN.loads_for(4, 3)


# ---- one family: dry and wet loads --------------------------------------------------------

@pytest.mark.parametrize("field,value,message", [
    ("foot_mu", 0.0, r"^load\.foot_mu"),
    ("name", "", r"^load\.name = '': must be a non-empty string$"),
    ("lumps", (), r"^load\.lumps: must be a list of 1 to \d lumps$"),
])
def test_a_dry_and_a_wet_load_refuse_a_shared_field_in_the_same_words(field, value, message):
    from washenv.loads.wet import WetLoad

    for load_type in (LoadSpec, WetLoad):
        with pytest.raises(ValueError, match=message):
            load_type(**{field: value})


def test_the_static_unbalance_of_a_wet_load_is_its_wet_lumps_first_moment():
    import math

    from washenv.loads.spec import UnbalanceLump
    from washenv.loads.wet import WetLoad, WetLump

    # Two lumps 90 degrees apart: |m1 r1 + i m2 r2| with each lump's wet mass.
    lumps = (WetLump(dry_mass=0.4, radius=0.2, angle_deg=0.0),
             WetLump(dry_mass=0.3, radius=0.1, angle_deg=90.0))
    wet = WetLoad(dry_mass=4.0, rmc0=1.5, lumps=lumps)
    expected = math.hypot(0.4 * 2.5 * 0.2, 0.3 * 2.5 * 0.1)
    assert wet.unbalance_moment() == pytest.approx(expected, rel=1e-12)
    dry = LoadSpec(lumps=(UnbalanceLump(mass=1.0, radius=0.2, angle_deg=0.0),
                          UnbalanceLump(mass=0.75, radius=0.1, angle_deg=90.0)))
    assert dry.unbalance_moment() == pytest.approx(math.hypot(0.2, 0.075), rel=1e-12)
    assert set(wet.to_dict()) == {"dry_mass", "rmc0", "lumps", "foot_mu", "name"}
