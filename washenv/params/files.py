"""Where the shipped YAML files live, and the one strict way they are read.

``package_data_dir`` finds a data package (``washenv.configs``, ``washenv.models``) on
disk; ``CONFIG_DIR`` and ``PRESET_DIR`` are the shipped configs. Every YAML file the
project reads goes through :func:`read_yaml` (:class:`StrictYAMLLoader`: duplicate keys
are an error), and :func:`config_file` turns a config name or path into a file.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

import yaml


def package_data_dir(package: str, source_folder: str) -> Path:
    """The folder of a data package (``washenv.configs`` = the repo's ``configs/``,
    ``washenv.models`` = ``models/``; pyproject.toml maps them) as a real directory.

    Read through :mod:`importlib.resources`, so one path serves a wheel install
    (``site-packages/washenv/configs``) and an editable one (the checkout's ``configs/``).
    Assumes the package is installed as files on disk, as pip does, not inside a zip:
    then ``files()`` is a directory and ``Path(str(...))`` names it. Run straight from a
    source tree that is not installed, the checkout's folder is used."""
    try:
        found = Path(str(resources.files(package)))
    except ModuleNotFoundError:
        found = Path(__file__).resolve().parents[2] / source_folder
    if not found.is_dir():
        raise RuntimeError(f"{package}: package data folder {found} is not a directory "
                           "(installed inside a zip? install washenv with pip)")
    return found


# Where the shipped YAML files live: presets, env, loads, ppo, score and baselines
# (``washenv tune`` writes baselines and score calibrations here too; that only makes sense
# in a source checkout, whose editable install resolves this to the repo's configs/).
CONFIG_DIR: Path = package_data_dir("washenv.configs", "configs")
PRESET_DIR = CONFIG_DIR / "presets"


class StrictYAMLLoader(yaml.SafeLoader):
    """PyYAML's SafeLoader, except that a mapping with the same key twice is an error.

    (``yaml.safe_load`` silently keeps the last of two equal keys, so a config that sets
    ``n_steps`` twice would train with whichever comes last.) Merge keys (``<<``) keep
    their meaning: an explicit key may override a merged one.
    """

    source = "<yaml>"


def _construct_strict_mapping(loader: StrictYAMLLoader, node: yaml.MappingNode,
                              deep: bool = False) -> dict[Any, Any]:
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)
        line = key_node.start_mark.line + 1
        try:
            first = seen.get(key)
        except TypeError:  # an unhashable key: construct_mapping says so below
            continue
        if first is not None:
            raise ValueError(f"{loader.source}: duplicate key {key!r} at lines {first} and "
                             f"{line} (YAML would silently keep only the last; remove one)")
        seen[key] = line
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


StrictYAMLLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
                                 _construct_strict_mapping)


class ZooArgsLoader(StrictYAMLLoader):
    """:class:`StrictYAMLLoader` that also reads rl-baselines3-zoo's ``args.yml``, which
    PyYAML writes with the tag ``!!python/object/apply:collections.OrderedDict``: that
    one tag is read as a plain mapping of its [key, value] pairs; any other python tag
    is still refused (nothing is constructed from it)."""


def _construct_ordered_dict(loader: ZooArgsLoader, node: yaml.Node) -> dict[Any, Any]:
    value = loader.construct_sequence(node, deep=True)  # type: ignore[arg-type]
    pairs = value[0] if len(value) == 1 and isinstance(value[0], list) else value
    if not all(isinstance(p, list | tuple) and len(p) == 2 for p in pairs):
        raise yaml.constructor.ConstructorError(None, None, "an OrderedDict must hold "
                                                "[key, value] pairs", node.start_mark)
    return {k: v for k, v in pairs}


ZooArgsLoader.add_constructor(
    "tag:yaml.org,2002:python/object/apply:collections.OrderedDict", _construct_ordered_dict)


def load_yaml_text(text: str, source: str,
                   loader_class: type[StrictYAMLLoader] = StrictYAMLLoader) -> Any:
    """One YAML document, parsed with :class:`StrictYAMLLoader` (safe: plain data only;
    duplicate keys refused); any error is a ValueError naming ``source``."""
    loader = loader_class(text)
    loader.source = source
    try:
        return loader.get_single_data()
    except yaml.YAMLError as exc:
        raise ValueError(f"{source}: not valid YAML ({exc})") from None
    finally:
        loader.dispose()


def read_yaml(path: Path, loader_class: type[StrictYAMLLoader] = StrictYAMLLoader) -> Any:
    """The YAML document in ``path``: the project's one YAML file reader (every config,
    preset, load set and tuned-choice file is read through it). Unreadable files,
    invalid YAML and duplicate keys raise ValueError naming the file (and the key and
    both lines for a duplicate)."""
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: cannot be read ({exc})") from None
    return load_yaml_text(text, str(path), loader_class)


def read_yaml_mapping(path: Path, what: str) -> dict[str, Any]:
    """The mapping a YAML file holds (empty file: {}) via :func:`read_yaml`; ValueError
    naming the file when it is unreadable, not YAML, has a duplicate key or is not a
    mapping."""
    data = read_yaml(path) or {}
    if not isinstance(data, dict):
        raise ValueError(f"{path}: must hold a mapping of {what}")
    return data


def config_file(name_or_path: str | Path, directory: Path, field: str) -> Path:
    """``directory/<name>.yaml`` for a bare name, else the path as given; ValueError
    naming ``field`` and the names ``directory`` knows when there is no such file."""
    if isinstance(name_or_path, Path):
        path = name_or_path
    elif isinstance(name_or_path, str) and name_or_path:
        looks_like_path = name_or_path.endswith((".yaml", ".yml")) or "/" in name_or_path \
            or "\\" in name_or_path
        path = Path(name_or_path) if looks_like_path else directory / f"{name_or_path}.yaml"
    else:
        raise ValueError(f"{field} = {name_or_path!r}: must be a name or a path")
    if not path.is_file():
        import difflib

        known = sorted(p.stem for p in directory.glob("*.yaml"))
        close = difflib.get_close_matches(str(name_or_path), known, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ValueError(f"{field} = {str(name_or_path)!r}: no such file{hint}; "
                         f"known {field}s: {known}")
    return path
