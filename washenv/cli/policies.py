"""Which policies a command runs: the default list, and ``shipped`` (every exported
model in the shipped models folder)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from washenv import ENV_ID as SPIN_CYCLE_ID


def default_policies(env_id: str) -> tuple[str, ...]:
    """What ``washenv evaluate`` runs on ``env_id``'s loads without ``--policy``: the
    policies the plugin that owns the task's policies names (``shipped``: the shipped
    models trained on it; a model of the other task does not fit the env)."""
    from washenv.policy import registry

    return registry.default_policies(env_id)


def _shipped_models_dir() -> Path:
    """The shipped models: package data ``washenv.models`` (the repo's ``models/``)."""
    from washenv.params import package_data_dir

    return package_data_dir("washenv.models", "models")


MODELS_DIR = _shipped_models_dir()


def _trained_on(model_dir: Path) -> str:
    """The env id a shipped model was trained on (its model.json's config.env_id; the
    models from before SpinControl are SpinCycle's)."""
    import json

    try:
        config = json.loads((model_dir / "model.json").read_text()).get("config") or {}
    except (OSError, ValueError, AttributeError):
        return SPIN_CYCLE_ID
    return str(config.get("env_id", SPIN_CYCLE_ID)) if isinstance(config, dict) \
        else SPIN_CYCLE_ID


def expand_policies(specs: Sequence[str], models: str | Path = MODELS_DIR,
                    env_id: str = SPIN_CYCLE_ID) -> tuple[str, ...]:
    """``shipped`` stands for every exported model in ``models`` (default: the shipped
    ones), as ``ppo:DIR``: DIR relative to the working directory when it lies under it
    (``ppo:models/NAME`` run in a checkout), else absolute (an installed wheel's
    site-packages), so the spec resolves from wherever the run started. Warns when
    ``shipped`` finds no model. ``env_id``: the run's env (``oracle`` is its grid,
    ``shipped`` its models)."""
    import warnings

    out: list[str] = []
    for spec in specs:
        if spec == "oracle":  # the plans it picks from (SpinControl's on wet loads)
            from washenv.evaluation.run.oracle import oracle_grid

            out += oracle_grid(env_id)
        elif spec == "shipped":
            found = [d for d in sorted(Path(models).glob("*")) if (d / "model.json").is_file()
                     and _trained_on(d) == env_id]
            if not found and env_id == SPIN_CYCLE_ID:
                warnings.warn(f"policy 'shipped': no exported model (DIR/model.json) in "
                              f"{models}; it adds no policy", stacklevel=2)
            for d in found:
                try:
                    d = d.relative_to(Path.cwd())
                except ValueError:
                    pass
                out.append(f"ppo:{d.as_posix()}")
        else:
            out.append(spec)
    return tuple(dict.fromkeys(out))
