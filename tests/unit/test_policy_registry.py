"""The policy registry (washenv.policy): string entry points, plugins, clear errors."""

from __future__ import annotations

import sys

import pytest

from washenv.policy import PolicyRegistry, load_entry_point, make_policy, registry


class _Constant:
    def __init__(self, level: int) -> None:
        self.name = f"const:{level}"
        self.level = level

    def reset(self, seed, context) -> None:
        pass

    def act(self, obs, info) -> int:
        return self.level


def build_constant(spec: str, *, trust_model: bool = False) -> _Constant:
    """The factory the tests register: ``const:K``."""
    return _Constant(int(spec.partition(":")[2]))


def test_a_caller_registers_a_family_by_string_and_builds_it_lazily():
    reg = PolicyRegistry(plugins=False)
    reg.register("const", f"{__name__}:build_constant", {"const:K": "level K held"})
    policy = reg.make("const:7")
    assert isinstance(policy, _Constant) and policy.act(None, {}) == 7
    assert reg.specs() == {"const:K": "level K held"}


def test_registry_errors_name_the_spec_and_what_is_allowed():
    reg = PolicyRegistry(plugins=False)
    reg.register("const", f"{__name__}:build_constant", {"const:K": "level K held"})
    with pytest.raises(ValueError, match=r"policy 'nope:1': unknown; allowed: \['const:K'\]"):
        reg.make("nope:1")
    with pytest.raises(ValueError, match="must be one of"):
        reg.make("")
    with pytest.raises(ValueError, match="already registered"):
        reg.register("const", f"{__name__}:build_constant", {})
    with pytest.raises(ValueError, match="without ':'"):
        reg.register("a:b", f"{__name__}:build_constant", {})
    reg.register("broken", "no_such_module_xyz:factory", {"broken": "?"})
    with pytest.raises(ValueError, match="entry point 'no_such_module_xyz:factory'"):
        reg.make("broken")
    with pytest.raises(ValueError, match="must be 'module:attribute'"):
        load_entry_point("just_a_module")


def test_the_installed_plugin_provides_the_agents_families():
    # the default registry reads the `washenv.policies` entry points of the installed
    # distributions (pyproject.toml): agents' families, without washenv importing agents
    specs = registry.specs()
    for spec in ("uncontrolled", "fixed:K", "rule:calibrated", "schedule:tuned", "ppo:DIR"):
        assert spec in specs
    assert type(make_policy("fixed:3")).__module__ == "washenv_agents.spin_cycle.cycle_baselines"


def test_importing_washenv_policy_imports_no_agents_module():
    import subprocess

    code = ("import sys, washenv.policy, washenv.evaluation.harness; "
            "print(sorted(m for m in sys.modules\n"
            "             if m.split('.')[0] in ('agents', 'washenv_agents')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_a_failing_plugin_is_named_and_leaves_no_half_loaded_registry(monkeypatch):
    from importlib import metadata

    class _EP:
        def __init__(self, name: str, hook) -> None:
            self.name, self.value, self._hook = name, f"{name}:hook", hook

        def load(self):
            return self._hook

    def good(reg):
        reg.register("const", f"{__name__}:build_constant", {"const:K": "level K held"})

    def bad(reg):
        raise ImportError("no module named torch_xyz")

    monkeypatch.setattr(metadata, "entry_points",
                        lambda group: [_EP("a_good", good), _EP("b_bad", bad)])
    reg = PolicyRegistry()
    with pytest.raises(ValueError, match=r"policy plugin 'b_bad' \(b_bad:hook\): no module"):
        reg.make("const:1")
    assert reg._families == {}  # the good plugin's family was rolled back too
    monkeypatch.setattr(metadata, "entry_points", lambda group: [_EP("a_good", good)])
    assert reg.make("const:4").act(None, {}) == 4  # the next call tries again


def test_an_empty_registry_says_why():
    with pytest.raises(ValueError, match="no policy is registered"):
        PolicyRegistry(plugins=False).make("rule")
