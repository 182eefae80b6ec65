"""What both tasks do with their keyword arguments and reset options: split them into the
config's and the run's (refusing an unknown name with the closest allowed one, and a render
mode the env does not draw), check the fields both configs have, and draw the next
episode's load."""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple, TypeVar

import numpy as np

from washenv.loads import LoadSet, LoadSpec
from washenv.loads.wet import WetLoad


class _Unset:
    """The default of an env argument not given: the config's default (or its file's)
    applies. A sentinel, not None, because None is a value some arguments take."""

    def __repr__(self) -> str:
        return "UNSET"


UNSET: Any = _Unset()


def given_arguments(arguments: Mapping[str, Any]) -> dict[str, Any]:
    """The arguments a caller gave: those not :data:`UNSET`."""
    return {k: v for k, v in arguments.items() if v is not UNSET}


class UnknownArgument(TypeError, ValueError):
    """An env argument does not take. A TypeError, as Python raises for an
    unexpected keyword, and a ValueError, so that the command line reports it in one
    line like any other bad input. (One message argument: gym.make re-raises a
    TypeError as ``type(e)(message)``.)"""


def unknown_argument(unknown: Sequence[str], allowed: Sequence[str]) -> UnknownArgument:
    """The error for ``unknown`` arguments, with the closest allowed name of each."""
    hints = []
    for name in unknown:
        close = difflib.get_close_matches(name, allowed, n=1)
        if close:
            hints.append(f"{name!r}: did you mean {close[0]!r}?")
    hint = f" ({'; '.join(hints)})" if hints else ""
    return UnknownArgument(f"unknown env argument(s) {list(unknown)}{hint}; allowed: "
                           f"{', '.join(allowed)}")


#: The arguments of a run rather than of the task: how to step and how to draw it.
RUN_ARGUMENTS = ("step_loop", "render_mode")


class RunArguments(NamedTuple):
    """How an env steps (``step_loop`` as given: ``plant.resolve_step_loop`` resolves it
    where the plant is imported anyway) and draws (``render_mode``, checked)."""

    step_loop: str | None
    render_mode: str | None


def split_arguments(kwargs: Mapping[str, Any], config_fields: Sequence[str],
                    render_modes: Sequence[str], *,
                    listed: Sequence[str] | None = None) -> tuple[dict[str, Any], RunArguments]:
    """An env's keyword arguments as its config's (those given of ``config_fields``) and
    the run's. An unknown name is refused with the closest of ``listed`` (default: the
    config's fields and the run arguments); a render mode must be one of
    ``render_modes`` or None. Light: nothing here imports the engine."""
    allowed = (*config_fields, *RUN_ARGUMENTS)
    unknown = sorted(set(kwargs) - set(allowed))
    if unknown:
        raise unknown_argument(unknown, allowed if listed is None else listed)
    render_mode = kwargs.get("render_mode")
    if render_mode not in (None, *render_modes):
        raise ValueError(f"render_mode = {render_mode!r}: must be one of "
                         f"{list(render_modes)} or None")
    run = RunArguments(kwargs.get("step_loop"), render_mode)
    return {k: v for k, v in kwargs.items() if k in config_fields}, run


def check_history(history: Any) -> None:
    """The observation's history: how many control periods it stacks."""
    if isinstance(history, bool) or not isinstance(history, int) or not 1 <= history <= 64:
        raise ValueError(f"history = {history!r}: must be an integer in [1, 64]")


Spec = TypeVar("Spec", LoadSpec, WetLoad)


def draw_load(source: Spec | LoadSet, options: Mapping[str, Any] | None,
              rng: np.random.Generator, spec_type: type[Spec]) -> Spec:
    """The load of the next episode: ``options["load"]`` (a ``spec_type``, or a mapping
    for its ``from_dict``), else the source's (a set draws one from ``rng``, the env's
    generator). ``spec_type`` is the env's load class: SpinCycle's dry ``LoadSpec``,
    SpinControl's ``WetLoad``."""
    if options and set(options) - {"load"}:
        raise ValueError(f"reset options {sorted(set(options) - {'load'})}: only 'load' "
                         "is allowed")
    if options and "load" in options:
        spec = options["load"]
        return spec if isinstance(spec, spec_type) else spec_type.from_dict(spec)
    if isinstance(source, LoadSet):
        seed = int(rng.integers(2**31))
        return source.loads_for(1, seed)[0]
    return source
