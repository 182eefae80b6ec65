"""The policy interface, what a policy may know of the env, and the registry of policies.

Every controller the harness runs (the paper's rule, the tuned baselines, PPO) implements
:class:`Policy`. Policies are named by spec strings (``rule``, ``fixed:5``,
``ppo:models/x``): the part before the first ``:`` is the *family*, registered with a
string entry point ``"module:callable"`` that is imported only when a policy of that
family is built -- the way Gymnasium registers envs. washenv itself registers none and
never imports the package that provides them: the families of the ``agents`` package
(and of any other installed package) come from the ``washenv.policies`` entry-point
group of the installed distributions, each a hook ``hook(registry)`` that calls
:meth:`PolicyRegistry.register`. A caller may register its own families on
:data:`registry` or build a private :class:`PolicyRegistry`. The harness's worker
processes and Ray tasks build their policies afresh from the installed entry points: a
family registered at run time reaches an evaluation only with ``workers=1`` (episodes in
the calling process); for more workers, declare it as an entry point.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib import import_module, metadata
from typing import Any, Protocol

import numpy as np

from washenv.params import MachineParams

ENTRY_POINT_GROUP = "washenv.policies"


@dataclass(frozen=True)
class PolicyContext:
    """What a policy is told at reset: the observation layout and the machine's design
    parameters (what an engineer tuning a controller would know), never the state."""

    observation_names: tuple[str, ...]
    signal_scales: dict[str, float]
    params: MachineParams
    imu_period: float
    control_period: float
    per_side: bool = False
    #: SpinControl's drum commands by index (the env's ``drum_commands``); () elsewhere
    drum_commands: tuple[str, ...] = ()

    def index(self, name: str) -> int:
        try:
            return self.observation_names.index(name)
        except ValueError:
            raise ValueError(f"observation {name!r} is not in this env's observation; "
                             f"available: {list(self.observation_names)}") from None

    @classmethod
    def from_env(cls, env: Any) -> PolicyContext:
        from washenv.envs.spin_cycle_v0 import SIGNAL_SCALES

        u = env.unwrapped
        c = u.config
        # SpinControl reads its IMU at its control period, one level for both sides.
        return cls(tuple(u.observation_names), dict(SIGNAL_SCALES), u.params,
                   getattr(c, "imu_period", c.control_period), c.control_period,
                   getattr(c, "per_side", False), tuple(getattr(u, "drum_commands", ())))


class Policy(Protocol):
    name: str

    def reset(self, seed: int | None, context: PolicyContext) -> None: ...

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any: ...


#: A family's builder: ``factory(spec, trust_model=...)`` -> a Policy; ValueError naming
#: the spec for a bad one.
PolicyFactory = Callable[..., Policy]


@dataclass(frozen=True)
class PolicyFamily:
    name: str
    entry_point: str  # "module:callable", imported on first use
    specs: Mapping[str, str]  # the spec forms this family accepts -> what each means


def load_entry_point(entry_point: str) -> Any:
    """The object ``"module:attribute"`` names; ValueError naming it if it is not there."""
    module, sep, attr = entry_point.partition(":")
    if not module or not sep or not attr:
        raise ValueError(f"entry point {entry_point!r}: must be 'module:attribute'")
    try:
        return getattr(import_module(module), attr)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"entry point {entry_point!r}: {exc}") from None


@dataclass(frozen=True)
class TaskPolicies:
    """What a plugin says of one env's policies: the ones an evaluation runs by default,
    and its privileged oracle's grid (``"module:callable"`` returning the plans' specs)."""

    env_id: str
    defaults: tuple[str, ...]
    grid: str


class PolicyRegistry:
    """Policy families by name, and each task's default policies and oracle grid;
    installed plugins are read on first use (``plugins``)."""

    def __init__(self, *, plugins: bool = True) -> None:
        self._families: dict[str, PolicyFamily] = {}
        self._tasks: dict[str, TaskPolicies] = {}
        self._plugins_pending = plugins

    def register_task(self, env_id: str, *, defaults: tuple[str, ...], grid: str) -> None:
        """Say which policies an evaluation of ``env_id`` runs by default and where the
        oracle's grid comes from; once per env (a second plugin would shadow the first)."""
        if env_id in self._tasks:
            raise ValueError(f"task {env_id!r}: its policies are already registered")
        self._tasks[env_id] = TaskPolicies(env_id, tuple(defaults), grid)

    def task(self, env_id: str) -> TaskPolicies:
        self.load_plugins()
        if env_id not in self._tasks:
            raise ValueError(f"env {env_id!r}: no policy plugin registers its policies; "
                             f"registered: {sorted(self._tasks)}")
        return self._tasks[env_id]

    def default_policies(self, env_id: str) -> tuple[str, ...]:
        return self.task(env_id).defaults

    def oracle_grid(self, env_id: str) -> list[str]:
        """The specs of the plans the oracle of ``env_id`` picks from, per load."""
        return list(load_entry_point(self.task(env_id).grid)())

    def register(self, family: str, entry_point: str, specs: Mapping[str, str]) -> None:
        """Add a family; a family registered twice is an error (two plugins would
        otherwise silently shadow each other)."""
        if not family or ":" in family:
            raise ValueError(f"policy family {family!r}: a non-empty name without ':'")
        if family in self._families:
            raise ValueError(f"policy family {family!r} is already registered "
                             f"({self._families[family].entry_point})")
        self._families[family] = PolicyFamily(family, entry_point, dict(specs))

    def load_plugins(self) -> None:
        """Run every installed ``washenv.policies`` hook once; ValueError naming the
        entry point of one that fails (the next call tries the hooks again)."""
        if not self._plugins_pending:
            return
        before, tasks = dict(self._families), dict(self._tasks)
        for ep in sorted(metadata.entry_points(group=ENTRY_POINT_GROUP),
                         key=lambda e: e.name):
            try:
                ep.load()(self)
            except Exception as exc:  # noqa: BLE001 - any failure names its plugin
                self._families, self._tasks = before, tasks  # no half-loaded registry
                raise ValueError(f"policy plugin {ep.name!r} ({ep.value}): {exc}") from exc
        self._plugins_pending = False

    def families(self) -> dict[str, PolicyFamily]:
        self.load_plugins()
        return dict(self._families)

    def specs(self) -> dict[str, str]:
        """Every accepted spec form -> what it means, in registration order."""
        return {s: what for fam in self.families().values() for s, what in fam.specs.items()}

    def make(self, spec: str, *, trust_model: bool = False) -> Policy:
        """Build the policy a spec names; ValueError lists what is allowed."""
        allowed = list(self.specs())
        if not isinstance(spec, str) or not spec:
            raise ValueError(f"policy {spec!r}: must be one of {allowed}")
        family = self._families.get(spec.partition(":")[0])
        if family is None:
            hint = ("" if allowed else " (no policy is registered: is washenv installed, "
                    "with `pip install -e .`, so that its entry points are found?)")
            raise ValueError(f"policy {spec!r}: unknown{self._did_you_mean(spec)}; "
                             f"allowed: {allowed}{hint}")
        factory: PolicyFactory = load_entry_point(family.entry_point)
        try:
            return factory(spec, trust_model=trust_model)
        except ValueError as exc:
            hint = self._did_you_mean(spec)
            if not hint or "did you mean" in str(exc):
                raise
            raise ValueError(f"{exc}{hint}") from None

    def _did_you_mean(self, spec: str) -> str:
        """``"; did you mean 'X'?"`` for the closest concrete spec or family, else ""."""
        import difflib

        # Spec forms with an upper-case placeholder (fixed:K, ppo:DIR) are grammar, not
        # names; the families stand for them.
        names = [s for s in self.specs() if s == s.lower()] + list(self._families)
        close = difflib.get_close_matches(spec, names, n=1, cutoff=0.7)
        return f"; did you mean {close[0]!r}?" if close and close[0] != spec else ""


#: The registry the harness, the CLI and ``washenv.evaluation`` build policies from.
registry = PolicyRegistry()


def make_policy(spec: str, *, trust_model: bool = False) -> Policy:
    """A policy from :data:`registry` (see :meth:`PolicyRegistry.make`)."""
    return registry.make(spec, trust_model=trust_model)
