"""Report and figures of an evaluation directory, on a small synthetic DIR."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from washenv.evaluation.report.document import write_report
from washenv.evaluation.report.figures import write_figures
from washenv.evaluation.report.markdown import format_ci
from washenv.evaluation.report.tables import format_table
from washenv.evaluation.report.trace_figures import load_trace, plot_trace
from washenv.metrics import PAPER_TABLE3, PAPER_TABLE4, SIGNALS

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

COLUMNS = ("policy,load,seed,J_omega_paper_rpm,J_omega_measured_rpm,J_v_theta_x,J_v_theta_y,"
           "J_v_theta_z,J_v_alpha_x,J_v_alpha_y,J_v_alpha_z,slip_mm,drift_mm,yaw_deg,"
           "lift_off_s,max_excursion_mm,unstable,termination,steps,wall_s").split(",")
METRICS = COLUMNS[3:16]
POLICIES = ("uncontrolled", "rule", "ppo:models/ppo_j_v")
LOAD = "towels_3kg"
FIGURES = ["theta_x", "theta_y", "theta_z", "alpha_x", "alpha_y", "alpha_z",
           "omega_walk", "levels", "boxplots"]


def _stat(mean: float, lo: float, hi: float, n_ep: int = 4) -> dict:
    return {"mean": mean, "iqm": mean, "ci_low": lo, "ci_high": hi, "n_seeds": 2,
            "n_episodes": n_ep, "std": 0.1 * abs(mean)}


def _summary(with_uncontrolled: bool = True, with_unstable: bool = True) -> dict:
    base = {"uncontrolled": 1.0, "rule": 0.5, "ppo:models/ppo_j_v": 0.25}
    policies = {}
    for p, scale in base.items():
        if p == "uncontrolled" and not with_uncontrolled:
            continue
        stats = {m: _stat(10.0 * scale + i, 10.0 * scale + i - 1, 10.0 * scale + i + 1)
                 for i, m in enumerate(METRICS)}
        policies[p] = stats
    # Hand-picked cells the tests look for.
    policies["rule"]["J_v_theta_x"] = _stat(0.31, 0.25, 0.40, n_ep=3)
    policies["rule"]["J_omega_paper_rpm"] = _stat(131.7, 130.2, 133.9, n_ep=3)
    policies["rule"]["slip_mm"] = _stat(0.0123, 0.0101, 0.0150, n_ep=3)
    out = {"metrics": list(METRICS), "policies": policies,
           "config": {"loads": "test", "episodes": 4, "seeds": [0, 1],
                      "env": {"profile": "ramp", "preset": "paper"}}}
    if with_uncontrolled:
        out["improvement_vs_uncontrolled"] = {
            p: {s: {"mean": 12.3 + k, "ci_low": 5.0, "ci_high": 20.1}
                for k, s in enumerate(SIGNALS)}
            for p in policies if p != "uncontrolled"}
    if with_unstable:
        out["unstable"] = {p: (1 if p == "rule" else 0) for p in policies}
    return out


def _episodes(policies=POLICIES) -> list[dict]:
    rows = []
    for pi, p in enumerate(policies):
        for seed in (0, 1):
            for ep in range(2):
                unstable = p == "rule" and seed == 1 and ep == 1
                row = {c: "" for c in COLUMNS}
                row.update(policy=p, load=LOAD, seed=seed, unstable=str(unstable),
                           termination="tub_strike;blow_up" if unstable else "",
                           steps=100, wall_s=1.5)
                if not unstable:
                    for mi, m in enumerate(METRICS):
                        row[m] = f"{(pi + 1) * (mi + 1) + 0.1 * seed + 0.05 * ep:.4f}"
                rows.append(row)
    return rows


def _trace(path: Path, policy: str, scale: float, n: int = 60) -> None:
    t = np.arange(n) * 0.3
    level = np.stack([np.arange(n) % 12, np.arange(n) % 12], axis=1).astype(float)
    theta = scale * np.stack([np.sin(t), np.cos(t), 0.1 * t], axis=1)
    alpha = scale * np.stack([np.cos(2 * t), np.sin(3 * t), np.sin(t)], axis=1)
    np.savez(path, t=t, level=level, drum_rpm=200 + 10 * t, theta_deg=theta,
             alpha_dps2=alpha, omega_walk_paper_rpm=120 + np.sin(t),
             omega_walk_measured_rpm=125 + np.cos(t), slip_mm=np.cumsum(np.abs(theta[:, 0])),
             policy=np.array(policy), load=np.array(LOAD))


def _make_dir(root: Path, with_uncontrolled: bool = True, with_unstable: bool = True,
              traces: bool = True) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    (root / "summary.json").write_text(
        json.dumps(_summary(with_uncontrolled, with_unstable), indent=1), encoding="utf-8")
    policies = POLICIES if with_uncontrolled else POLICIES[1:]
    with (root / "episodes.csv").open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(_episodes(policies))
    if traces:
        (root / "traces").mkdir()
        _trace(root / "traces" / f"uncontrolled__{LOAD}__0.npz", "uncontrolled", 5.0)
        _trace(root / "traces" / f"rule__{LOAD}__0.npz", "rule", 1.0)
    return root


@pytest.fixture(scope="module")
def figdir(tmp_path_factory) -> tuple[Path, list[Path]]:
    d = _make_dir(tmp_path_factory.mktemp("eval") / "run")
    return d, write_figures(d)


def _row(text: str, label: str) -> list[str]:
    """The cells of the markdown table row starting with ``label``."""
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] == label:
            return cells
    raise AssertionError(f"no table row {label!r} in:\n{text}")


# --------------------------------------------------------------------------- report


def test_report_contents(tmp_path):
    d = _make_dir(tmp_path / "run", traces=False)
    path = write_report(d)
    assert path == d / "report.md" and path.is_file()
    text = path.read_text(encoding="utf-8")
    # Config header.
    assert "loads: test" in text and "episodes: 4" in text and "seeds: 0, 1" in text
    # Table 3: all six rows with units and the paper's two columns.
    for sig in SIGNALS:
        unit = "deg" if sig.startswith("theta") else "deg/s^2"
        cells = _row(text, f"{sig} ({unit})")
        c, u = PAPER_TABLE3[sig]
        assert cells[-2:] == [f"{c:.2f}", f"{u:.2f}"]
        assert len(cells) == 1 + len(POLICIES) + 2
    assert "21.13" in text and "19.36" in text
    assert _row(text, "theta_x (deg)")[2] == "0.31 [0.25, 0.40]"  # rule's column
    # Table 4: improvement with CI beside the paper's numbers (uncontrolled not a column).
    cells = _row(text, "theta_x")
    assert cells == ["theta_x", "12.30 [5.00, 20.10]", "12.30 [5.00, 20.10]", "98.53"]
    for sig in SIGNALS:
        assert f"{PAPER_TABLE4[sig]:.2f}" in text
    # J_omega with the printed value and the note.
    assert "1080.2" in text and "131.7 [130.2, 133.9]" in text
    assert "cannot come from eq. 19" in text
    # Ground truth: small values keep 3 significant digits.
    assert "0.0123 [0.0101, 0.0150]" in _row(text, "rule")[1:] or \
        "0.0123 [0.0101, 0.0150]" in text
    assert "max excursion (mm)" in text
    # Unstable count (of the episodes in episodes.csv) and its exclusion.
    unstable = [ln for ln in text.splitlines() if ln.startswith("| rule") and "1 of 4" in ln]
    assert unstable and "tub_strike x1" in unstable[0] and "blow_up x1" in unstable[0]
    assert "excluded from all statistics" in text and "never averaged" in text
    # No figures yet, so no figure section.
    assert "## Figures" not in text


def test_format_table_layout():
    text = format_table(_summary())
    lines = text.splitlines()
    assert len(lines) == 2 + len(SIGNALS)
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    assert header == ["signal (unit)", *POLICIES, "paper controlled", "paper uncontrolled"]
    assert set(lines[1]) <= set("|-: ")
    assert len({len(ln) for ln in lines}) == 1  # padded to aligned columns


def test_report_without_uncontrolled_and_unstable_from_csv(tmp_path):
    d = _make_dir(tmp_path / "run", with_uncontrolled=False, with_unstable=False,
                  traces=False)
    text = write_report(d).read_text(encoding="utf-8")
    assert "`uncontrolled` (level 0 held) was not evaluated" in text
    assert "98.53" not in text  # no Table 4 without a baseline
    assert "21.13" in text  # Table 3 still has the paper's columns
    rule = [ln for ln in text.splitlines() if ln.startswith("| rule") and " of 4" in ln]
    assert rule and "1 of 4" in rule[0]  # counted from episodes.csv


def test_report_is_atomic_and_replaces(tmp_path):
    d = _make_dir(tmp_path / "run", traces=False)
    (d / "report.md").write_text("stale", encoding="utf-8")
    before = {p.name for p in d.iterdir()}
    write_report(d)
    assert (d / "report.md").read_text(encoding="utf-8").startswith("# washenv evaluation")
    assert {p.name for p in d.iterdir()} == before
    assert not [p for p in d.iterdir() if p.name.startswith(".") or p.suffix == ".tmp"]


def test_missing_or_bad_summary(tmp_path):
    with pytest.raises(FileNotFoundError, match="summary.json"):
        write_report(tmp_path)
    assert not (tmp_path / "report.md").exists()
    (tmp_path / "summary.json").write_text("{not json", encoding="utf-8")
    with pytest.raises(ValueError, match=str(tmp_path / "summary.json").replace("\\", ".")):
        write_report(tmp_path)
    (tmp_path / "summary.json").write_text("[]", encoding="utf-8")
    with pytest.raises(ValueError, match="policies"):
        write_report(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]


def test_format_ci():
    assert format_ci({"mean": 0.31, "ci_low": 0.25, "ci_high": 0.4}) == "0.31 [0.25, 0.40]"
    assert format_ci({"mean": 1080.2, "ci_low": 1000, "ci_high": 1100}) == \
        "1080.2 [1000.0, 1100.0]"
    assert format_ci({"mean": 0.00123, "ci_low": 0.001, "ci_high": 0.0015}) == \
        "0.00123 [0.00100, 0.00150]"
    assert format_ci({"mean": 2.0}) == "2.00"
    assert format_ci({"mean": None}) == "n/a"
    assert format_ci({"mean": float("nan"), "ci_low": 0, "ci_high": 1}) == "n/a"
    assert format_ci(None) == "n/a"


# --------------------------------------------------------------------------- figures


def test_figures_written(figdir):
    d, paths = figdir
    assert [p.name for p in paths] == [f"{n}.png" for n in FIGURES]
    for p in paths:
        assert p.parent == d / "figures"
        data = p.read_bytes()
        assert data[:8] == PNG_SIGNATURE, p
        assert len(data) > 5000, (p, len(data))


def test_report_links_figures(figdir):
    d, _ = figdir
    text = write_report(d).read_text(encoding="utf-8")
    assert "## Figures" in text
    for n in FIGURES:
        assert f"](figures/{n}.png)" in text


def test_no_traces_no_figures(tmp_path):
    d = _make_dir(tmp_path / "run", traces=False)
    assert write_figures(d) == []
    assert not (d / "figures").exists()
    assert write_figures(tmp_path / "does_not_exist") == []


def test_load_trace_and_plot_trace(figdir, tmp_path):
    d, _ = figdir
    paths = sorted((d / "traces").glob("*.npz"))
    tr = load_trace(paths[0])
    assert tr["policy"] == "rule" and tr["load"] == LOAD and tr["seed"] == 0
    assert tr["theta_deg"].shape == (60, 3) and tr["level"].shape == (60, 2)
    one = plot_trace(paths[0], tmp_path / "sub" / "one.png")
    many = plot_trace(paths, tmp_path / "many.png")
    for p in (one, many):
        data = p.read_bytes()
        assert data[:8] == PNG_SIGNATURE and len(data) > 5000
    with pytest.raises(ValueError):
        plot_trace([], tmp_path / "none.png")
    with pytest.raises(FileNotFoundError):
        plot_trace(tmp_path / "missing.npz", tmp_path / "x.png")


def test_imports_stay_light():
    code = ("import sys, washenv.evaluation.report.document, washenv.evaluation.report.figures; "
            "sys.exit(1 if 'matplotlib' in sys.modules else 0)")
    assert subprocess.run([sys.executable, "-c", code], timeout=60).returncode == 0
