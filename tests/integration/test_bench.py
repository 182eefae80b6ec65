"""The benchmark runs end to end and reports every figure it is held to (bench_report.TARGETS)."""

from __future__ import annotations

import json

import pytest

from washenv.bench import BenchConfig, import_time, run_benchmark
from washenv.bench_report import (
    README_END,
    README_START,
    TARGETS,
    format_figures,
    update_readme,
    write_json,
)


def test_import_washenv_pulls_neither_torch_nor_pybullet():
    figures = import_time()
    assert not figures["import_pulls_torch"]
    assert not figures["import_pulls_pybullet"]


def test_benchmark_reports_every_figure(tmp_path):
    figures = run_benchmark(BenchConfig(sim_seconds=1.0, resets=10, workers=2),
                            log=lambda _m: None)
    for key in ("engine_step_us", "full_step_us", "python_loop_step_us", "compiled_speedup",
                "real_time_factor", "agent_steps_per_s_paper_0.6s", "agent_steps_per_s_rl_0.1s",
                "reset_same_load_ms", "reset_new_load_ms", "rss_env_mb", "workers_1_steps_per_s",
                "workers_2_steps_per_s", "processed_reads_step_us", "stream_speedup", *TARGETS):
        assert figures[key] > 0 or key == "rss_growth_mb", key
    # The full step contains an engine step, so it can never be cheaper than one (in the
    # run that timed both: another run's full step may come from a faster moment).
    assert figures["full_over_engine"] > 1.0
    assert figures["step_loop"] == "compiled" and figures["cpu_model"] and figures["date"]
    assert figures["state_reads"] == "stream"
    text = format_figures(figures)
    assert "real-time factor" in text and "targets" in text
    write_json(figures, tmp_path / "b.json")
    saved = json.loads((tmp_path / "b.json").read_text())
    assert saved["engine_step_us"] == figures["engine_step_us"]
    # The README's table is regenerated from the JSON, between its markers only.
    readme = tmp_path / "README.md"
    readme.write_text(f"# t\nbefore\n{README_START}\nstale 14x\n{README_END}\nafter\n")
    update_readme(readme, saved)
    text = readme.read_text()
    assert "stale" not in text and text.startswith("# t\nbefore\n") and text.endswith("after\n")
    assert saved["cpu_model"] in text and f"{saved['real_time_factor']:.1f}x" in text
    with pytest.raises(ValueError, match="markers"):
        update_readme(tmp_path / "b.json", saved)


@pytest.mark.parametrize("field,value", [("sim_seconds", 0.1), ("resets", 1), ("workers", 0)])
def test_bench_config_is_checked(field, value):
    with pytest.raises(ValueError, match=field):
        BenchConfig(**{field: value})
