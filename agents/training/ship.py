"""Shipping a finished run: its ``best/`` export, with the curves, copied to
``models/NAME`` (loadable as ``ppo:models/NAME``)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from washenv_agents.ppo.export import replace_dir


def ship(run: Path, models: Path, name: str | None = None, *, force: bool = False) -> Path:
    """Copy a finished run's best export to ``models/NAME`` with its curves.

    model.json gains the run's totals (timesteps, training wall time) and records the run's
    training budget as its config's total_timesteps; the result loads
    as ``ppo:models/NAME``. A shipped model already at ``models/NAME`` is refused unless
    ``force`` (its results were published: replacing it silently would change them).
    """
    run = Path(run)
    try:
        summary = json.loads((run / "run.json").read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{run}: not a training run directory ({exc})") from None
    if not summary.get("finished"):
        raise ValueError(f"{run}: the run has not finished; resume it first")
    name = name or f"ppo-{summary['config']['name']}-seed{summary['seed']}"
    models = Path(models)
    if (models / name).exists() and not force:
        raise ValueError(f"{models / name} exists: a shipped model is not replaced without "
                         "--force (its published results would change)")
    models.mkdir(parents=True, exist_ok=True)
    tmp = models / f".{name}.tmp"
    if tmp.exists():
        shutil.rmtree(tmp)
    shutil.copytree(run / "best", tmp)
    for extra in ("curves.png", "validation.csv"):
        shutil.copy2(run / extra, tmp / extra)
    meta = json.loads((tmp / "model.json").read_text())
    total = summary["config"].get("total_timesteps")
    if isinstance(meta.get("config"), dict) and total is not None:
        # A run resumed under a changed total (its only key that may change) keeps a best/
        # exported before the change, stamped with the old total; the budget the model is
        # grouped and reported by is the run's, the one it finished under.
        meta["config"]["total_timesteps"] = total
    meta["run"] = {"timesteps": summary["timesteps"], "train_wall_s": summary["wall_s"],
                   "selected": f"best validation {summary['config'].get('select_on', 'return')}"}
    (tmp / "model.json").write_text(json.dumps(meta, indent=2) + "\n")
    final = models / name
    replace_dir(tmp, final)
    return final
