"""Which policies a command runs: the default list, and ``shipped`` (every exported
model in the shipped models folder)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

DEFAULT_POLICIES = ("uncontrolled", "rule", "rule:calibrated", "fixed:best", "schedule:tuned",
                    "resonance", "shipped")
#: On SpinControl's wet loads: its baselines, the oracle's plans and the shipped models
#: trained on it (a model of the other task does not fit the env and is refused).
SPIN_DEFAULT_POLICIES = ("full", "cap:best", "firmware", "firmware:manual", "oracle")


def _shipped_models_dir() -> Path:
    """The shipped models: package data ``washenv.models`` (the repo's ``models/``)."""
    from washenv.params import package_data_dir

    return package_data_dir("washenv.models", "models")


MODELS_DIR = _shipped_models_dir()


def expand_policies(specs: Sequence[str], models: str | Path = MODELS_DIR,
                    wet: bool = False) -> tuple[str, ...]:
    """``shipped`` stands for every exported model in ``models`` (default: the shipped
    ones), as ``ppo:DIR``: DIR relative to the working directory when it lies under it
    (``ppo:models/NAME`` run in a checkout), else absolute (an installed wheel's
    site-packages), so the spec resolves from wherever the run started. Warns when
    ``shipped`` finds no model."""
    import warnings

    out: list[str] = []
    for spec in specs:
        if spec == "oracle":  # the plans it picks from (SpinControl's on wet loads)
            from washenv.evaluation.oracle import oracle_grid

            out += oracle_grid(wet)
        elif spec == "shipped":
            found = [d for d in sorted(Path(models).glob("*")) if (d / "model.json").is_file()]
            if not found:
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
