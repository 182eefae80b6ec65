"""Every declared bound (washenv.params.checks.bounded) holds its own default, and a value
past it is refused with the field's name: the bounds are data, so they are checked as
data, one dataclass at a time."""

from __future__ import annotations

import dataclasses
import re

import pytest

from washenv import params as p
from washenv.envs.spin_control.control_config import DrumDrive
from washenv.laundry import ExtractionParams, RedistributionParams
from washenv.loads.spec import UnbalanceLump
from washenv.loads.wet import WetLump
from washenv.params.checks import Bound

SECTIONS = {p.CabinetParams: "cabinet", p.TubParams: "tub", p.DrumParams: "drum",
            p.SpringParams: "spring", p.DamperParams: "damper", p.GasketParams: "gasket",
            p.ActuatorParams: "actuator", p.ImuParams: "imu",
            p.DriveSensorParams: "drive_sensor", p.SimParams: "sim", UnbalanceLump: "lump",
            WetLump: "lump", DrumDrive: "drive",
            ExtractionParams: "water", RedistributionParams: "redistribution"}


def _bounded(cls: type) -> list[tuple[str, Bound]]:
    return [(f.name, f.metadata["bound"]) for f in dataclasses.fields(cls)
            if "bound" in f.metadata]


def _cases() -> list[tuple[type, str, Bound]]:
    return [(cls, name, bound) for cls in SECTIONS for name, bound in _bounded(cls)]


def test_every_section_declares_bounds() -> None:
    for cls in SECTIONS:
        assert _bounded(cls), cls.__name__
    assert len(_cases()) >= 80


@pytest.mark.parametrize("cls,name,bound", _cases(),
                         ids=[f"{c.__name__}.{n}" for c, n, _ in _cases()])
def test_default_lies_within_its_bound(cls: type, name: str, bound: Bound) -> None:
    default = getattr(cls(), name)
    values = [] if default is None else list(default) if bound.size else [default]
    assert default is not None or bound.optional
    for v in values:
        assert (v > bound.lo if bound.lo_open else v >= bound.lo) and v <= bound.hi, v


@pytest.mark.parametrize("cls,name,bound", _cases(),
                         ids=[f"{c.__name__}.{n}" for c, n, _ in _cases()])
def test_value_past_the_bound_is_refused_by_name(cls: type, name: str, bound: Bound) -> None:
    past = bound.hi + abs(bound.hi) + 1.0
    value: object = (past,) * bound.size if bound.size else past
    label = f"{SECTIONS[cls]}.{name}" + ("[0]" if bound.size else "")
    with pytest.raises(ValueError, match=f"^{re.escape(label)} = "):
        cls(**{name: value})
    if bound.lo_open:
        with pytest.raises(ValueError, match="must be a number in \\("):
            cls(**{name: (bound.lo,) * bound.size if bound.size else bound.lo})


def test_a_vector_of_the_wrong_length_is_refused() -> None:
    with pytest.raises(ValueError, match=r"^tub.inertia = \(1.0, 1.0\): must be a list of 3 "
                                         r"numbers$"):
        p.TubParams(inertia=(1.0, 1.0))
    with pytest.raises(ValueError, match="must be a list of 3 numbers or null"):
        p.CabinetParams(inertia=(1.0,))
    assert p.CabinetParams(inertia=None).inertia is None
