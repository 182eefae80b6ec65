"""No choice uses a test load: every shipped PPO config and every hyperparameter search
trains and selects on training and validation splits only, and a residual's base is a
baseline tuned on validation."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from washenv.loads import is_test_split, load_set

pytest.importorskip("stable_baselines3")

from washenv_agents.training.train_config import TrainConfig  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = sorted((ROOT / "configs" / "ppo").glob("*.yaml"))


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_a_ppo_config_trains_and_selects_on_no_test_split(path: Path):
    config = TrainConfig.from_yaml(path)
    for key, split in (("env.load", config.env.get("load", "train")),
                       ("validation_loads", config.validation_loads)):
        assert not is_test_split(split), f"{path.name}: {key} = {split}"
        assert not any(is_test_split(ld.name) for ld in load_set(split).loads), key


SEARCHES = sorted((ROOT / "configs" / "search").glob("*.yaml"))


@pytest.mark.parametrize("path", SEARCHES, ids=lambda p: p.stem)
def test_a_hyperparameter_search_trains_and_ranks_on_no_test_split(path: Path):
    """Every trial of a search (washenv search) trains on its config's loads and is ranked
    on its validation split: neither may be a test split."""
    from washenv_agents.training.search import SearchSpec

    spec = SearchSpec.from_yaml(path)
    for name in spec.configs:
        for trial in spec.trials(TrainConfig.from_yaml(name)):
            for key, split in (("env.load", trial.env.get("load", "train")),
                               ("validation_loads", trial.validation_loads)):
                assert not is_test_split(split), f"{path.name} {trial.name}: {key}"
                assert not any(is_test_split(ld.name) for ld in load_set(split).loads), key


@pytest.mark.parametrize("path", [p for p in CONFIGS if "residual" in yaml.safe_load(
    p.read_text())], ids=lambda p: p.stem)
def test_a_residual_base_is_a_baseline_tuned_on_validation(path: Path):
    """The base is copied into the config (a model keeps its base when the tuned file is
    rewritten), so it must be what the validation-only tuner chose or scored."""
    from washenv_agents.spin_control.control_baselines import FirmwareParams

    spec = TrainConfig.from_yaml(path).residual_spec
    assert spec is not None
    baselines = ROOT / "configs" / "baselines"
    if spec.kind == "firmware":
        # the torque-only firmware's or the two-sensor firmware's choice, or a candidate
        # the tuner scored on validation
        scored = []
        for name in ("spin-firmware.yaml", "spin-firmware-vibration.yaml"):
            tuned = yaml.safe_load((baselines / name).read_text())
            scored += [FirmwareParams.from_mapping(tuned["params"])] + [
                FirmwareParams.from_pairs(candidate.partition(":")[2])
                for stage, scores in tuned.items() if stage.startswith("stage_")
                for candidate in scores]
        assert FirmwareParams.from_pairs(spec.base.partition(":")[2]) in scored
    else:
        tuned = yaml.safe_load((baselines / "schedule-tuned.yaml").read_text())
        # a candidate the tuner scored on validation (headline-residual's: the coarse
        # grid's winner, as its header says)
        assert spec.base in tuned["scores"]
    assert tuned["selected_on"] in ("validation", "spin-validation")


MODELS = sorted(p.parent for p in (ROOT / "models").glob("*/model.json"))


@pytest.mark.parametrize("model", MODELS, ids=lambda p: p.name)
def test_a_shipped_model_was_trained_and_its_checkpoint_chosen_off_the_test_splits(
        model: Path):
    """Its training loads and the loads its best/ checkpoint was selected on, as its
    model.json records them."""
    import json

    meta = json.loads((model / "model.json").read_text())
    config = meta["config"]
    train = (config.get("env") or {}).get("load", "train")
    selected = meta.get("validation_loads", config.get("validation_loads"))
    for key, split in (("config.env.load", train), ("validation_loads", selected)):
        assert isinstance(split, str) and not is_test_split(split), f"{model.name}: {key}"
        assert not any(is_test_split(ld.name) for ld in load_set(split).loads), key


BASELINE_FILES = sorted((ROOT / "configs" / "baselines").glob("*.yaml"))


@pytest.mark.parametrize("path", BASELINE_FILES, ids=lambda p: p.stem)
def test_each_tuned_baseline_was_chosen_on_validation_loads_only(path: Path):
    """Every tuned choice names its split and its loads: a validation split, whose loads
    are all that split's (none from a test split)."""
    data = yaml.safe_load(path.read_text())
    split = data["selected_on"]
    assert split in ("validation", "spin-validation") and not is_test_split(split)
    names = {ld.name for ld in load_set(split).loads}
    held_out = {ld.name for s in ("test", "test-id", "spin-test", "spin-test-id")
                for ld in load_set(s).loads}
    listed = data.get("loads", sorted(names))
    assert set(listed) <= names and not set(listed) & held_out, path.name
    if path.stem.startswith("spin-"):  # SpinControl's: the whole of spin-validation
        assert set(listed) == names and len(names) >= 40
