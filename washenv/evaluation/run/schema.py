"""What an evaluation directory's files hold: the columns of episodes.csv and its one
reader, how a row says it was unstable, and the arrays and file names of the traces.

Everything that writes or reads ``episodes.csv`` or ``traces/*.npz`` (the harness, the
summary, the report, the figures, ``washenv rollout``) takes their layout from here.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypedDict

from washenv import SPIN_CONTROL_ID, metrics

#: The simulator's ground truth over the whole episode (GroundTruth.summary()).
GROUND_TRUTH_COLUMNS = (
    "floor_force_rms_n", "floor_force_v_rms_n", "floor_force_h_rms_n",
    "floor_force_v_peak_n", "floor_force_h_peak_n", "imu_acc_rms_ms2", "imu_rate_rms_dps",
    "max_excursion_mm", "rms_excursion_mm", "max_penetration_mm", "strikes",
    "strike_peak_force_n", "strike_impulse_ns", "slip_mm", "drift_mm", "yaw_deg",
    "lift_off_s", "max_tilt_deg")
EPISODE_COLUMNS = (
    "policy", "load", "seed", "headline", "J_omega_paper_rpm", "J_omega_measured_rpm",
    *(f"J_v_{s}" for s in metrics.SIGNALS), *GROUND_TRUTH_COLUMNS,
    "unstable", "termination", "steps", "wall_s")
METRIC_COLUMNS = EPISODE_COLUMNS[3:-4]
#: SpinControl's episodes add what the spin did to the laundry (its ``headline`` column
#: is the task's own score, spin-v2): moisture before and after, water removed, the top
#: speed, redistributions, the static and the couple unbalance at the start and at the end.
SPIN_COLUMNS = ("rmc0", "rmc_end", "water_removed_kg", "top_rpm", "redistributions",
                "unbalance0_kgm", "unbalance_end_kgm", "couple0_kgm", "couple_end_kgm")
SPIN_EPISODE_COLUMNS = (*EPISODE_COLUMNS[:-4], *SPIN_COLUMNS, *EPISODE_COLUMNS[-4:])
SPIN_METRIC_COLUMNS = SPIN_EPISODE_COLUMNS[3:-4]


class EpisodeDetail(TypedDict):
    """How and when an episode ended, for the console (not a column of episodes.csv)."""

    unstable_reason: str
    t_end_s: float
    profile_s: float


@dataclass(frozen=True)
class EpisodeRow:
    """One episode as the harness records it: a row of episodes.csv
    (:meth:`columns`, in :func:`episode_columns`' order) and its :class:`EpisodeDetail`.

    ``metrics`` holds :func:`metric_columns`' values: numbers, or "" for every metric of
    an unstable episode (the statistics exclude it and count it)."""

    policy: str
    load: str
    seed: int
    metrics: Mapping[str, float | str]
    unstable: bool
    termination: str  # the env's reasons, ";"-joined; "unstable" for an unstable episode
    steps: int
    wall_s: float
    detail: EpisodeDetail | None = field(default=None, compare=False)

    def columns(self) -> dict[str, Any]:
        """The row's columns of episodes.csv."""
        return {"policy": self.policy, "load": self.load, "seed": self.seed, **self.metrics,
                "unstable": self.unstable, "termination": self.termination,
                "steps": self.steps, "wall_s": self.wall_s}


def episode_columns(env_id: str) -> tuple[str, ...]:
    """The columns of an episodes.csv of env ``env_id``."""
    return SPIN_EPISODE_COLUMNS if env_id == SPIN_CONTROL_ID else EPISODE_COLUMNS


def metric_columns(keys: Collection[str]) -> tuple[str, ...]:
    """The metric columns of a header or a row (its keys): SpinControl's when it has
    them."""
    return SPIN_METRIC_COLUMNS if "rmc_end" in keys else METRIC_COLUMNS


#: The baselines every policy is compared with in summary.json, paired on the same
#: episodes (``paired_headline``, ``probability_of_improvement``), and the report's rows:
#: SpinCycle's, then SpinControl's (a run holds one task's; the others are absent).
BASELINES = ("uncontrolled", "rule", "rule:calibrated", "fixed:best", "schedule:tuned",
             "resonance", "full", "cap:best", "firmware", "firmware:vibration",
             "firmware:manual")
#: The zero of the normalised score: the uncontrolled machine, or SpinControl's `full`.
ZERO_BASELINES = ("uncontrolled", "full")

#: The per-step arrays of a trace file, in the order they are written (the env's info keys).
TRACE_KEYS = ("t", "level", "drum_rpm", "theta_deg", "alpha_dps2",
              "omega_walk_paper_rpm", "omega_walk_measured_rpm", "slip_mm", "drift_mm",
              "floor_force_rms_step_n", "excursion_mm", "max_excursion_mm", "strikes",
              "strike_impulse_ns")

_HINT = "fix or remove it, or rerun with --overwrite"


#: A policy's slug stays well under a file name's 255 bytes: a longer one (a tuning
#: candidate's spec) keeps its start and ends with a hash of the whole spec.
MAX_SLUG = 120


def slug(policy: str) -> str:
    s = policy.replace(":", "_").replace("/", "_").replace("=", "-")
    if len(s) <= MAX_SLUG:
        return s
    import hashlib

    return f"{s[:MAX_SLUG - 11]}-{hashlib.sha1(policy.encode()).hexdigest()[:10]}"


def trace_stem(policy: str, load: str, seed: int) -> str:
    """The file name (without suffix) of an episode's trace, plot or video:
    ``<slug>__<load>__<seed>``."""
    return f"{slug(policy)}__{load}__{seed}"


def parse_trace_stem(stem: str) -> tuple[str, str, int | None]:
    """(policy slug, load, seed) of a :func:`trace_stem`; load "" and seed None for a
    name without the three parts (or with a seed that is not a number)."""
    parts = stem.split("__")
    if len(parts) < 3:
        return parts[0], "", None
    try:
        seed: int | None = int(parts[-1])
    except ValueError:
        seed = None
    return parts[0], parts[1], seed


def is_unstable(row: Mapping[str, Any]) -> bool:
    """Whether an episodes.csv row (read as text, or parsed) is an unstable episode."""
    return str(row.get("unstable", "")).strip().lower() in ("true", "1", "yes")


def finite_number(x: Any) -> float | None:
    """A finite float, or None for missing / non-numeric / NaN / inf."""
    if x is None or isinstance(x, bool):
        return None
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def read_episodes(path: Path, *, parse: bool = True) -> list[dict[str, Any]]:
    """The rows of an episodes.csv; [] if it is absent. The file is only read.

    ``parse`` (resume, ``washenv report``): the file must be one the harness wrote, and
    seed, unstable and the metrics come back parsed (int, bool, float; NaN for an empty
    metric). ValueError naming the file (and the line) for other columns, a row with too
    few or too many fields (truncated mid-row), a seed or metric that is not a number.

    Without ``parse`` (the report and the figures, which also draw files with other
    columns): dicts of strings; ValueError naming the file and line only for a row with
    more or fewer fields than the header (a truncated or damaged file).
    """
    if path.is_dir():  # the old report.read_episodes took the run's directory
        raise ValueError(f"{path}: a directory; pass its episodes.csv")
    if not path.is_file():
        return []
    with path.open(encoding="utf-8", newline="") as f:
        reader = csv.DictReader(f)
        header = tuple(reader.fieldnames or ())
        if parse and header not in (EPISODE_COLUMNS, SPIN_EPISODE_COLUMNS):
            raise ValueError(f"{path}: not an episodes.csv of this harness (columns differ: "
                             f"{len(header)} columns, expected "
                             f"{len(EPISODE_COLUMNS)} starting {','.join(EPISODE_COLUMNS[:3])})"
                             f"; {_HINT}")
        rows: list[dict[str, Any]] = []
        for r in reader:
            if parse:
                rows.append(_parsed(r, f"{path}: line {reader.line_num}", header))
            elif None in r or any(v is None for v in r.values()):
                raise ValueError(f"{path}: line {reader.line_num}: the number of fields "
                                 f"differs from the header's {len(reader.fieldnames or ())} "
                                 "(a truncated or damaged row)")
            else:
                rows.append(r)
        return rows


def _parsed(r: dict[Any, Any], where: str, header: tuple[str, ...]) -> dict[str, Any]:
    extra, missing = r.get(None), [k for k, v in r.items() if v is None]
    if extra or missing:
        n = len(header) + len(extra or ()) - len(missing)
        raise ValueError(f"{where}: {n} fields, expected {len(header)} "
                         f"(a truncated or damaged row); {_HINT}")
    r = dict(r)
    try:
        r["seed"] = int(r["seed"])
        r["unstable"] = {"True": True, "False": False}[r["unstable"]]
        for c in metric_columns(header):
            r[c] = float(r[c]) if r[c] != "" else float("nan")
    except (ValueError, KeyError) as exc:
        raise ValueError(f"{where}: not a row of numbers ({exc}); {_HINT}") from None
    return r
