"""A refactor keeps behaviour: rerun a sample of every committed split's episodes with
the code as it is now and compare them with the committed episodes.csv, bit for bit in
every column but ``wall_s`` (benchmarks/same_episodes.py).

Per split (every ``docs/results/*/episodes.csv``): the first policy of each family (a
baseline by its name, ``plan:`` the oracle's grid and ``schedule:K@...`` the tuning grid
by their first and last entries, ``ppo:models/ppo-CONFIG-seedN`` per CONFIG) on the
first loads, enough of them for at least ``--min-episodes`` episodes, run with
``--workers`` worker processes (so that each worker builds a policy once and runs it on
several episodes).

    python benchmarks/rerun_sample.py                 # every split, 48 episodes or more
    python benchmarks/rerun_sample.py --split test-id --min-episodes 60

Exit status 0 when every rerun episode is identical.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"
sys.path.insert(0, str(Path(__file__).parent))
from same_episodes import main as same_episodes  # noqa: E402


def family(spec: str) -> str:
    if spec.startswith("plan:"):
        return "plan"
    if re.match(r"schedule:\d+@", spec):
        return "schedule-grid"
    m = re.match(r"ppo:models/ppo-(.+)-seed\d+$", spec)
    return f"ppo-{m.group(1)}" if m else spec


def sample(split_dir: Path, min_episodes: int) -> tuple[list[str], list[str], dict]:
    rows = list(csv.DictReader((split_dir / "episodes.csv").open()))
    config = json.loads((split_dir / "config.json").read_text())
    policies: dict[str, str] = {}
    grid_last: dict[str, str] = {}  # a grid's last entry too: its most elaborate
    for r in rows:
        fam = family(r["policy"])
        policies.setdefault(fam, r["policy"])
        if fam in ("plan", "schedule-grid"):
            grid_last[fam] = r["policy"]
    policies.update({f"{fam} (last)": spec for fam, spec in grid_last.items()
                     if spec != policies[fam]})
    loads = list(dict.fromkeys(r["load"] for r in rows))
    per_load = len(rows) / (len(loads) * len({r["policy"] for r in rows}))
    n_loads = min(len(loads), math.ceil(min_episodes / (len(policies) * per_load)))
    return list(policies.values()), loads[:n_loads], config


def rerun(split: str, min_episodes: int, workers: int, out_root: Path) -> int:
    policies, loads, config = sample(RESULTS / split, min_episodes)
    out = out_root / split
    cmd = [sys.executable, "-m", "washenv.cli", "evaluate", "--loads", config["loads"],
           "--seed", str(config["seed"]), "--out", str(out), "--workers", str(workers),
           "--quiet"]
    if config.get("episodes"):
        cmd += ["--episodes", str(config["episodes"])]
    for p in policies:
        cmd += ["--policy", p]
    for ld in loads:
        cmd += ["--load", ld]
    print(f"{split}: {len(policies)} policies x {len(loads)} loads", flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return same_episodes(out, RESULTS / split)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--split", action="append", help="repeatable (default: every one)")
    parser.add_argument("--min-episodes", type=int, default=48)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    splits = args.split or sorted(p.parent.name for p in RESULTS.glob("*/episodes.csv"))
    with tempfile.TemporaryDirectory() as tmp:
        failed = [s for s in splits if rerun(s, args.min_episodes, args.workers, Path(tmp))]
    print("every sampled episode identical" if not failed else f"differ: {failed}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
