"""The tasks' scores: one ground-truth number per episode, lower is better (SpinCycle's
headline score here; SpinControl's, with the water left, below).

A weighted sum of normalised, non-negative terms over the whole spin profile (see
``configs/score/headline-v1.yaml`` for the definition and its frozen constants):

    headline = w_floor  * floor_force_rms_n / floor_force_ref_n
             + w_walk   * slip_mm           / walk_tolerance_mm
             + w_strike * strike_impulse_ns / strike_impulse_ref_ns

Every reference is > 0, so no term can blow up or vanish by construction. The floor
term is an RMS over every physics step of the episode and the others are totals, so a
run that ends early does not look better by design: episodes run the whole profile,
and one that ends in a catastrophe (the cabinet tips over) is charged at least the worst
score seen on its load (``washenv.evaluation.stats.summary``).

For training, the env's ``headline`` reward telescopes: each control step earns
S_{t-1} - S_t, S_t being this score of the episode so far with its floor RMS normalised
over a whole episode's physics steps, so an episode's return is minus its score
(``washenv.envs.spin_cycle.cycle_reward.StepReward``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from washenv.params import (
    CONFIG_DIR,
    check_bounds,
    check_keys,
    check_range,
    config_file,
    read_yaml_mapping,
    required,
)

SCORE_DIR: Path = CONFIG_DIR / "score"
DEFAULT_SCORE = "headline-v1"
TERMS = ("floor", "walk", "strike")
#: episodes.csv columns the score reads.
INPUT_COLUMNS = ("floor_force_rms_n", "slip_mm", "strike_impulse_ns")


def check_weights(name: str, weights: Mapping[str, float], terms: tuple[str, ...]) -> None:
    """ValueError naming ``name.weights`` unless it weighs exactly ``terms``, each in
    [0, 1000]."""
    if set(weights) != set(terms):
        raise ValueError(f"{name}.weights = {dict(weights)!r}: must give exactly {list(terms)}")
    for k, w in weights.items():
        check_range(f"{name}.weights.{k}", w, 0.0, 1e3)


@dataclass(frozen=True, kw_only=True)
class TaskScore:
    """What every task's score is made of (lower is better): the ground truth's terms,
    the floor force RMS, the walk and the strikes, each normalised by a reference > 0 and
    weighted. A task's score adds its own terms (SpinScore: the water left) to
    :meth:`ground_terms`; ``TERMS`` are its weights' names, ``INPUTS`` the summary keys
    its :meth:`score` reads, ``LABEL`` how its errors name it."""

    TERMS: ClassVar[tuple[str, ...]] = TERMS
    INPUTS: ClassVar[tuple[str, ...]] = INPUT_COLUMNS
    LABEL: ClassVar[str] = "headline score"

    name: str
    floor_force_ref_n: float = required(0.0, 1e6, lo_open=True, unit="N")
    walk_tolerance_mm: float = required(0.0, 1e4, lo_open=True, unit="mm")
    strike_impulse_ref_ns: float = required(0.0, 1e6, lo_open=True, unit="N s")
    weights: Mapping[str, float]

    def __post_init__(self) -> None:
        check_bounds(self, self.name)
        check_weights(self.name, self.weights, self.TERMS)

    def ground_terms(self, floor_force_rms_n: float, slip_mm: float,
                     strike_impulse_ns: float) -> dict[str, float]:
        """The floor, walk and strike terms, weighted and normalised."""
        w = self.weights
        return {"floor": w["floor"] * floor_force_rms_n / self.floor_force_ref_n,
                "walk": w["walk"] * slip_mm / self.walk_tolerance_mm,
                "strike": w["strike"] * strike_impulse_ns / self.strike_impulse_ref_ns}

    def inputs(self, episode: Mapping[str, Any]) -> list[float]:
        """The episode's ``INPUTS``; ValueError unless each is finite and >= 0."""
        vals = [float(episode[c]) for c in self.INPUTS]
        if not all(math.isfinite(v) and v >= 0 for v in vals):
            raise ValueError(f"{self.LABEL}: inputs "
                             f"{dict(zip(self.INPUTS, vals, strict=True))} must be finite "
                             "and >= 0")
        return vals


@dataclass(frozen=True, kw_only=True)
class HeadlineScore(TaskScore):
    """SpinCycle's headline score: the ground truth's three terms alone."""

    @classmethod
    def load(cls, name_or_path: str | Path = DEFAULT_SCORE) -> HeadlineScore:
        """``configs/score/<name>.yaml`` or a YAML path; ValueError naming the field."""
        path = config_file(name_or_path, SCORE_DIR, "score")
        data = read_yaml_mapping(path, "score constants")
        check_keys(str(path), data, ("name", "floor_force_ref_n", "walk_tolerance_mm",
                                     "strike_impulse_ref_ns", "weights", "provenance"))
        if data.get("floor_force_ref_n") is None:
            raise ValueError(f"{path}: floor_force_ref_n is not calibrated yet; run "
                             "`washenv tune --split validation` first")
        try:
            return cls(name=str(data.get("name", path.stem)),
                       floor_force_ref_n=data["floor_force_ref_n"],
                       walk_tolerance_mm=data.get("walk_tolerance_mm", 5.0),
                       strike_impulse_ref_ns=data.get("strike_impulse_ref_ns", 20.0),
                       weights=dict(data.get("weights") or dict.fromkeys(TERMS, 1.0)))
        except (TypeError, KeyError) as exc:
            raise ValueError(f"{path}: {exc}") from None

    def terms(self, floor_force_rms_n: float, slip_mm: float,
              strike_impulse_ns: float) -> dict[str, float]:
        """The three weighted, normalised terms of one episode."""
        return self.ground_terms(floor_force_rms_n, slip_mm, strike_impulse_ns)

    def score(self, episode: Mapping[str, Any]) -> float:
        """The headline score of an episode summary or episodes.csv row."""
        return sum(self.terms(*self.inputs(episode)).values())


def write_calibration(path: Path, floor_force_ref_n: float, provenance: Mapping[str, Any]
                      ) -> None:
    """Fill ``floor_force_ref_n`` and its provenance into a score file, keeping its
    comments; refuses a file that is already calibrated (a frozen score is never edited)."""
    from washenv.io import atomic_write_text

    text = path.read_text()
    if "floor_force_ref_n: null" not in text:
        raise ValueError(f"{path}: already calibrated; a frozen score is never edited, "
                         "write a new version instead")
    check_range("floor_force_ref_n", floor_force_ref_n, 0.0, 1e6, lo_open=True, unit="N")
    lines = [f"  {k}: {v}" for k, v in provenance.items()]
    text = text.replace("floor_force_ref_n: null  # filled by the calibration command below",
                        f"floor_force_ref_n: {floor_force_ref_n:.3f}")
    text = text.rstrip("\n") + "\nprovenance:\n" + "\n".join(lines) + "\n"
    atomic_write_text(path, text)


SPIN_SCORE = "spin-v2"
SPIN_TERMS = ("extraction", "floor", "walk", "strike")
#: The summary keys the SpinControl score reads.
SPIN_INPUTS = ("rmc_end", "floor_force_rms_n", "slip_mm", "strike_impulse_ns")
#: A spin's limits (``limits:`` in the score file): past any of them the spin ends as a
#: catastrophe. Each bounds one term, so that the charge exceeds every whole spin's score.
SPIN_LIMITS = ("rmc0", "floor_force_rms_n", "slip_mm", "strike_impulse_ns")


@dataclass(frozen=True, kw_only=True)
class SpinLimits:
    """Where a spin stops being one (``configs/score/spin-v2.yaml``'s ``limits``).

    - ``rmc0``: the wettest load the env takes (WetLoad's bound): no spin ends wetter.
    - ``floor_force_rms_n``: the floor force RMS over the whole budget; the env checks it
      every step as the RMS so far over the whole budget's steps, which only grows.
    - ``slip_mm``: the feet's mean sliding path.
    - ``strike_impulse_ns``: the bump stop's total impulse.

    The last three are running totals that never fall: a spin that is past one at any
    step is past it at the end, so every spin that runs its whole budget is within all
    four, and its score within :meth:`SpinScore.whole_spin_bound`.
    """

    rmc0: float = required(0.0, 10.0, lo_open=True, unit="kg/kg")
    floor_force_rms_n: float = required(0.0, 1e5, lo_open=True, unit="N")
    slip_mm: float = required(0.0, 1e4, lo_open=True, unit="mm")
    strike_impulse_ns: float = required(0.0, 1e5, lo_open=True, unit="N s")

    def __post_init__(self) -> None:
        check_bounds(self, "limits")


@dataclass(frozen=True, kw_only=True)
class SpinScore(TaskScore):
    """SpinControl's task score (``configs/score/spin-v2.yaml``), lower is better:

        spin = w_extraction * (rmc_end - rmc_ref) / rmc_scale
             + w_floor * floor_force_rms_n / floor_force_ref_n
             + w_walk * slip_mm / walk_tolerance_mm
             + w_strike * strike_impulse_ns / strike_impulse_ref_ns

    ``rmc_ref`` is the mechanical limit no spin goes below, so every term is >= 0. A
    catastrophe (the cabinet tipped, the simulation unstable, a limit of ``limits``
    passed) ends the spin with the laundry as wet as it came (``rmc_end`` = its initial
    RMC) and adds ``catastrophe_charge``, which must exceed :meth:`whole_spin_bound`:
    every catastrophe then scores above every whole spin, and failing early never pays.
    """

    TERMS: ClassVar[tuple[str, ...]] = SPIN_TERMS
    INPUTS: ClassVar[tuple[str, ...]] = SPIN_INPUTS
    LABEL: ClassVar[str] = "spin score"

    rmc_ref: float = required(0.0, 1.0, lo_open=True, unit="kg/kg")
    rmc_scale: float = required(0.0, 1.0, lo_open=True, unit="kg/kg")
    catastrophe_charge: float = required(0.0, 1e6, lo_open=True)
    limits: SpinLimits

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.limits.rmc0 <= self.rmc_ref:
            raise ValueError(f"{self.name}.limits.rmc0 = {self.limits.rmc0}: must be above "
                             f"rmc_ref = {self.rmc_ref}")
        bound = self.whole_spin_bound()
        if not self.catastrophe_charge > bound:
            raise ValueError(f"{self.name}.catastrophe_charge = {self.catastrophe_charge}: "
                             f"must exceed the worst score of a whole spin within the limits, "
                             f"{bound:.4g}, or failing early could pay")

    @classmethod
    def load(cls, name_or_path: str | Path = SPIN_SCORE) -> SpinScore:
        """``configs/score/<name>.yaml`` or a YAML path; ValueError naming the field."""
        path = config_file(name_or_path, SCORE_DIR, "score")
        data = read_yaml_mapping(path, "score constants")
        fields = ("name", "rmc_ref", "rmc_scale", "floor_force_ref_n", "walk_tolerance_mm",
                  "strike_impulse_ref_ns", "catastrophe_charge", "weights", "limits")
        extra = ("provenance", "bound")
        check_keys(str(path), data, (*fields, *extra))
        if data.get("floor_force_ref_n") is None:
            raise ValueError(f"{path}: floor_force_ref_n is not calibrated yet; run "
                             "`washenv tune --task spin --split spin-validation` first")
        missing = [k for k in fields[1:] if k not in data]
        if missing:
            raise ValueError(f"{path}: missing key(s) {missing}")
        limits = data["limits"]
        if not isinstance(limits, Mapping) or set(limits) != set(SPIN_LIMITS):
            raise ValueError(f"{path}: limits = {limits!r}: must give exactly "
                             f"{list(SPIN_LIMITS)}")
        try:
            score = cls(name=str(data.get("name", path.stem)),
                        **{k: data[k] for k in fields[1:-2]},
                        weights=dict(data["weights"]),
                        limits=SpinLimits(**{k: float(v) for k, v in limits.items()}))
        except (TypeError, KeyError) as exc:
            raise ValueError(f"{path}: {exc}") from None
        written = data.get("bound")
        if written is not None and abs(float(written) - score.whole_spin_bound()) > 0.01:
            raise ValueError(f"{path}: bound = {written}: the terms at the limits give "
                             f"{score.whole_spin_bound():.2f}")
        return score

    def terms(self, rmc_end: float, floor_force_rms_n: float, slip_mm: float,
              strike_impulse_ns: float) -> dict[str, float]:
        extraction = self.weights["extraction"] * (rmc_end - self.rmc_ref) / self.rmc_scale
        return {"extraction": extraction,
                **self.ground_terms(floor_force_rms_n, slip_mm, strike_impulse_ns)}

    def whole_spin_bound(self) -> float:
        """The worst score a spin that runs its whole budget within ``limits`` can reach:
        every term at its limit (the laundry as wet as the wettest load comes)."""
        lim = self.limits
        return sum(self.terms(lim.rmc0, lim.floor_force_rms_n, lim.slip_mm,
                              lim.strike_impulse_ns).values())

    def past_limits(self, floor_force_rms_n: float, slip_mm: float, strike_impulse_ns: float,
                    *, slip_mm_limit: float | None = None) -> list[str]:
        """Which running totals are past their limits (the catastrophes they are);
        ``slip_mm_limit`` may tighten the walking limit (an env's ``max_slip_mm``)."""
        lim, out = self.limits, []
        if slip_mm > min(lim.slip_mm, slip_mm_limit or lim.slip_mm):
            out.append(WALKED)
        if floor_force_rms_n > lim.floor_force_rms_n:
            out.append(SHOOK)
        if strike_impulse_ns > lim.strike_impulse_ns:
            out.append(KNOCKED)
        return out

    def score(self, episode: Mapping[str, Any]) -> float:
        """The score of an episode summary (its ``catastrophe`` flag adds the charge)."""
        charge = self.catastrophe_charge if episode.get("catastrophe") else 0.0
        return sum(self.terms(*self.inputs(episode)).values()) + charge


#: The catastrophes a spin's limits define (SpinScore.past_limits): the cabinet walked
#: past its slip limit, shook the floor past its force limit, knocked its tub past the
#: strike limit.
WALKED, SHOOK, KNOCKED = "walked", "shook", "knocked"
