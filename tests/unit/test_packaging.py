"""A non-editable install works: configs/ and models/ ship as package data
(``washenv.configs``, ``washenv.models``, mapped in pyproject.toml) and are read through
importlib.resources. The full wheel install, used from outside the repo, is
``make wheel-smoke`` (.ci/wheel-smoke), run by CI."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tomllib
import zipfile
from importlib import resources
from pathlib import Path

import pytest
from _support import ROOT

from washenv.cli import MODELS_DIR
from washenv.params import CONFIG_DIR

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
CONFIGS = sorted(p.relative_to(ROOT / "configs").as_posix()
                 for p in (ROOT / "configs").rglob("*.yaml"))
MODELS = sorted(p.relative_to(ROOT / "models").as_posix()
                for p in (ROOT / "models").glob("*/*") if p.suffix != ".pyc")


def test_every_config_yaml_is_package_data():
    assert len(CONFIGS) >= 10
    data = resources.files("washenv.configs")
    assert Path(str(data)) == CONFIG_DIR
    for rel in CONFIGS:
        item = data.joinpath(*rel.split("/"))
        assert item.is_file(), rel
        assert item.read_bytes() == (ROOT / "configs" / rel).read_bytes(), rel


def test_shipped_models_are_package_data():
    assert Path(str(resources.files("washenv.models"))) == MODELS_DIR
    assert any(rel.endswith("/model.json") for rel in MODELS)
    for rel in MODELS:
        assert MODELS_DIR.joinpath(*rel.split("/")).is_file(), rel


def test_pyproject_lists_every_package():
    """The packages are listed (the data packages live outside washenv/), so a new code
    package or a new configs/ folder must be added to pyproject.toml."""
    setuptools = PYPROJECT["tool"]["setuptools"]
    listed = set(setuptools["packages"])
    code = {".".join(p.parent.relative_to(ROOT).parts)
            for p in (ROOT / "washenv").rglob("__init__.py")}
    code |= {".".join(("washenv_agents",) + p.parent.relative_to(ROOT / "agents").parts)
             for p in (ROOT / "agents").rglob("__init__.py")}
    config_dirs = {f"washenv.configs.{d.name}" for d in (ROOT / "configs").iterdir()
                   if d.is_dir() and d.name != "__pycache__"}
    assert code | config_dirs | {"washenv.configs", "washenv.models"} == listed
    assert setuptools["package-dir"] == {"washenv.configs": "configs", "washenv.models": "models",
                                         "washenv_agents": "agents"}


def test_the_wheel_holds_the_configs_and_models(tmp_path):
    """Build the wheel (about a second, no network: --no-build-isolation) from a copy of
    the tree, so no build/ is left in the checkout."""
    pytest.importorskip("setuptools")
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    for name in ("washenv", "agents", "configs", "models"):
        shutil.copytree(ROOT / name, src / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                    "--no-build-isolation", "--disable-pip-version-check",
                    "-w", str(tmp_path / "wheels"), str(src)],
                   check=True, capture_output=True, timeout=120)
    (wheel,) = (tmp_path / "wheels").glob("washenv-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = [f"washenv/configs/{rel}" for rel in CONFIGS
               if f"washenv/configs/{rel}" not in names]
    missing += [f"washenv/models/{rel}" for rel in MODELS if f"washenv/models/{rel}" not in names]
    assert not missing
    assert {"washenv/configs/__init__.py", "washenv/models/__init__.py", "washenv/py.typed",
            "washenv/envs/spin_cycle_v0.py", "washenv_agents/registry.py"} <= names
    assert not any(n.startswith("agents/") for n in names)
