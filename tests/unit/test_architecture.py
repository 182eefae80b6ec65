"""The architecture holds: an import graph that only points down, no file of more than
600 lines (a warning past 400), no block of code copied between files.

Every import counts, those inside functions included: a lazy import is still a
dependency, and a cycle through one is still a cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: Source folder -> import name: agents/ installs as ``washenv_agents`` (a package-dir
#: mapping in pyproject.toml), so it cannot collide with another ``agents`` package.
IMPORT_NAMES = {"washenv": "washenv", "agents": "washenv_agents"}
PACKAGES = tuple(IMPORT_NAMES)
#: A file past WARN_LINES is reported (a warning: split it when it stops being one idea);
#: past MAX_LINES the test fails. Cohesion wins over splitting by line count.
WARN_LINES = 400
MAX_LINES = 600
COPY_LINES = 6

#: Layers, lowest first: a module may import its own layer or a lower one. washenv's
#: package __init__ only registers string entry points, so it sits at the bottom.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("washenv", "washenv.io", "washenv.rng", "washenv.params"),
    ("washenv.loads", "washenv.spin_profiles", "washenv.metrics", "washenv.score",
     "washenv.baseline_files", "washenv.rewards", "washenv.laundry"),
    ("washenv.plant", "washenv.sensors"),
    ("washenv.envs",),
    ("washenv.policy",),
    # The evaluation reads bottom-up: running episodes, their statistics, the report,
    # then the harness that chains them.
    ("washenv.evaluation.run", "washenv.video", "washenv.listing", "washenv.bench",
     "washenv.bench_report"),
    ("washenv.evaluation.stats",),
    ("washenv.evaluation.report",),
    ("washenv.evaluation",),
    ("washenv.cli",),
    ("washenv_agents",),
)


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    parts[0] = IMPORT_NAMES[parts[0]]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _sources() -> dict[str, Path]:
    return {_module_name(p): p for pkg in PACKAGES for p in sorted((ROOT / pkg).rglob("*.py"))
            if "configs" not in p.parts and "models" not in p.parts}


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The project modules ``name`` imports (absolute or relative, anywhere in the file),
    each resolved to the longest known module name."""
    tree = ast.parse(path.read_text(), filename=str(path))
    is_pkg = path.name == "__init__.py"
    targets: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".")
                base = base if is_pkg else base[:-1]
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            targets.add(mod)
            targets.update(f"{mod}.{a.name}" for a in node.names)
    out = set()
    for t in targets:
        while t and t not in known:
            t = t.rpartition(".")[0]
        if t and t != name:
            out.add(t)
    return out


def _graph() -> dict[str, set[str]]:
    sources = _sources()
    known = set(sources)
    graph = {name: _imports(name, path, known) for name, path in sources.items()}
    # importing a submodule runs its parents' __init__, which is no dependency of
    # the submodule's own code: drop the edges to one's own ancestors.
    return {n: {d for d in deps if not n.startswith(d + ".")} for n, deps in graph.items()}


def _layer(module: str) -> int:
    best, depth = -1, -1
    for i, layer in enumerate(LAYERS):
        for prefix in layer:
            if (module == prefix or module.startswith(prefix + ".")) and \
                    len(prefix) > depth:
                best, depth = i, len(prefix)
    assert best >= 0, f"{module}: in no layer of LAYERS; add it"
    return best


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _in_package(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def test_washenv_never_imports_agents():
    bad = sorted(f"{m} -> {d}" for m, deps in _graph().items() if _in_package(m, "washenv")
                 for d in deps if _in_package(d, "washenv_agents"))
    assert not bad, bad


def test_nothing_imports_the_folder_name_agents():
    """``agents`` is only the folder; importing it by that name would find whatever other
    distribution owns the top-level ``agents`` (OpenAI's Agents SDK does)."""
    bad = []
    for path in [*ROOT.joinpath("washenv").rglob("*.py"), *ROOT.joinpath("agents").rglob("*.py"),
                 *ROOT.joinpath("tests").rglob("*.py"), *ROOT.joinpath("benchmarks").rglob("*.py")]:
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level
                     else [])
            bad += [f"{path.relative_to(ROOT)}: {n}" for n in names if _in_package(n, "agents")]
    assert not bad, bad


#: Each task's modules: its env file, its package and its controllers' package; what they
#: share is envs/core (and, for the controllers, the modules at agents/'s top).
TASKS = {"SpinCycle": ("washenv.envs.spin_cycle_v0", "washenv.envs.spin_cycle",
                       "washenv_agents.spin_cycle"),
         "SpinControl": ("washenv.envs.spin_control_v1", "washenv.envs.spin_control",
                         "washenv_agents.spin_control")}


def _task(module: str) -> str | None:
    return next((t for t, pkgs in TASKS.items()
                 if any(_in_package(module, p) for p in pkgs)), None)


def test_no_task_imports_another_tasks_modules():
    """A task's env file and packages import envs/core and agents/'s shared modules, never
    the other task's."""
    graph = _graph()
    assert all(any(_in_package(m, p) for m in graph) for pkgs in TASKS.values() for p in pkgs)
    bad = sorted(f"{m} -> {d}" for m, deps in graph.items() for d in deps
                 if _task(m) is not None and _task(d) is not None and _task(m) != _task(d))
    assert not bad, bad


def test_no_kernel_index_is_read_above_the_plant():
    """The compiled loop's flat arrays are the plant's business: above it, the ground
    truth and the plant's methods name what they hold."""
    bad = []
    for path in ROOT.joinpath("washenv").rglob("*.py"):
        if ROOT.joinpath("washenv", "plant") in path.parents:
            continue
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and (
                    node.module.startswith("washenv.plant.kernel")
                    or node.module == "washenv.plant"
                    and any(a.name == "kernel" for a in node.names)):
                bad.append(f"{path.relative_to(ROOT)}:{node.lineno} imports the kernel")
            if isinstance(node, ast.Attribute) and node.attr == "acc":
                bad.append(f"{path.relative_to(ROOT)}:{node.lineno} reads .acc")
    assert not bad, bad


def test_the_import_graph_has_no_cycle():
    assert _cycles(_graph()) == []


def test_imports_only_point_down_the_layers():
    bad = sorted(f"{m} (layer {_layer(m)}) -> {d} (layer {_layer(d)})"
                 for m, deps in _graph().items() for d in deps if _layer(d) > _layer(m))
    assert not bad, bad


def test_the_checks_catch_a_cycle_and_an_upward_import():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert _cycles(graph) == [["a", "b", "c"]]
    assert (_layer("washenv.io") < _layer("washenv.evaluation.harness")
            < _layer("washenv_agents.spin_cycle.rule"))


@pytest.mark.parametrize("folder", [*PACKAGES, "tests"])
def test_no_source_file_is_longer_than_600_lines(folder: str):
    import warnings

    sizes = {str(p.relative_to(ROOT)): len(p.read_text().splitlines())
             for p in sorted((ROOT / folder).rglob("*.py"))}
    for path, n in sizes.items():
        if WARN_LINES < n <= MAX_LINES:
            warnings.warn(f"{path}: {n} lines (over {WARN_LINES}): still one idea?",
                          stacklevel=1)
    long = {path: n for path, n in sizes.items() if n > MAX_LINES}
    assert not long, long


def _code_lines(path: Path) -> list[tuple[int, str]]:
    """(line number, stripped text) of the lines that carry code: no blank lines,
    comments, docstrings or imports, which may repeat without being copied logic."""
    text = path.read_text()
    tree = ast.parse(text)
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            skip.update(range(node.lineno, (node.end_lineno or node.lineno) + 1))
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and \
                isinstance(getattr(body[0], "value", None), ast.Constant) and \
                isinstance(body[0].value.value, str):
            skip.update(range(body[0].lineno, (body[0].end_lineno or body[0].lineno) + 1))
    out = []
    for i, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if s and not s.startswith("#") and i not in skip:
            out.append((i, s))
    return out


def test_no_block_of_six_code_lines_is_copied_between_files():
    seen: dict[tuple[str, ...], str] = {}
    copies: set[str] = set()
    for folder in PACKAGES:
        for path in sorted((ROOT / folder).rglob("*.py")):
            lines = _code_lines(path)
            rel = str(path.relative_to(ROOT))
            for k in range(len(lines) - COPY_LINES + 1):
                block = tuple(s for _, s in lines[k:k + COPY_LINES])
                if sum(len(s) > 12 for s in block) < COPY_LINES - 1:
                    continue  # closing brackets and one-word lines: no logic to copy
                where = f"{rel}:{lines[k][0]}"
                first = seen.setdefault(block, where)
                if first.split(":")[0] != rel:
                    copies.add(f"{first} == {where}")
    assert not copies, sorted(copies)


def test_every_module_basename_is_unique():
    """One name, one module: a traceback or a grep for ``episode.py`` finds one file."""
    seen: dict[str, list[str]] = {}
    for name, path in _sources().items():
        if path.name != "__init__.py":
            seen.setdefault(path.name, []).append(name)
    assert {b: m for b, m in seen.items() if len(m) > 1} == {}


@pytest.mark.parametrize("module", ["washenv.envs.spin_cycle.cycle_config",
                                    "washenv.envs.spin_control.control_config"])
def test_the_env_configs_import_neither_pybullet_nor_numba(module: str):
    """The command line reads the envs' defaults from these modules at start-up."""
    import subprocess
    import sys

    code = (f"import sys, {module}; "
            "print([m for m in ('pybullet', 'numba', 'torch') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"
