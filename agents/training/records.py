"""What a run writes besides its checkpoint: ``run.json`` (and, at the end, the curves)
and the weights-only exports ``best/`` and ``final/`` with the run's provenance."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from washenv.io import atomic_write_text
from washenv_agents.ppo.export import export_weights
from washenv_agents.training.state import RunState


def export_model(state: RunState, model: Any, where: Path) -> None:
    """``model`` exported to ``where`` with the config, seed, steps, wall time and
    validation curve of the run so far."""
    export_weights(model, where, metadata={
        "config": state.config.to_dict(), "seed": state.seed,
        "timesteps": int(model.num_timesteps), "train_wall_s": round(state.wall_s, 1),
        "validation": state.validation, "validation_loads": state.config.validation_loads})


def write_summary(state: RunState, model: Any, *, interrupted: bool, final: bool = True,
                  worker_died: str | None = None) -> dict:
    """Write ``run.json`` (and ``curves.png`` when ``final``); returns the summary."""
    summary: dict[str, Any] = {
        "config": state.config.to_dict(), "seed": state.seed,
        "timesteps": int(model.num_timesteps), "total_timesteps": state.total,
        "wall_s": round(state.wall_s, 1), "interrupted": interrupted,
        "finished": final and not interrupted, "validation": state.validation}
    if worker_died is not None:
        summary["worker_died"] = worker_died
    atomic_write_text(state.out / "run.json", json.dumps(summary, indent=2))
    if final:
        from washenv_agents.training.curves import plot_curves

        plot_curves(state.out)
    return summary
