"""PPO agents (stable-baselines3) as washenv policies, loaded without unpickling.

A shipped or exported model is a directory with two files:

- ``policy.pt``: the policy network's ``state_dict``, read with
  ``torch.load(weights_only=True)``, which only rebuilds tensors and refuses any other
  pickled object;
- ``model.json``: plain data: the architecture, the observation normalisation
  statistics, the env arguments it was trained with, its config, seed, versions,
  training wall time and validation curve.

The network is rebuilt from the JSON with SB3's own ``ActorCriticPolicy`` and the weights
loaded strictly, so actions equal those of the trained model. An SB3 ``.zip`` holds
pickled Python objects and can run code when opened; it is only opened when the caller
says it trusts the file (``--trust-model``).
"""

from __future__ import annotations

import json
import math
import pickle
import tempfile
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from agents.base import PolicyContext

FORMAT = "washenv-ppo-weights/1"
WEIGHTS = "policy.pt"
METADATA = "model.json"
ACTIVATIONS = ("tanh", "relu")


def activation_class(name: str) -> Any:
    """The torch module class of an activation name in ACTIVATIONS."""
    import torch

    return {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}[name]


class PPOPolicy:
    """A deterministic PPO policy: normalise the observation, take the most likely action."""

    def __init__(self, policy: Any, obs_norm: Mapping[str, Any] | None, name: str,
                 metadata: Mapping[str, Any]) -> None:
        self.policy = policy
        self.name = name
        self.metadata = dict(metadata)
        self.obs_dim = int(policy.observation_space.shape[0])
        # (mean, 1/std, clip), as VecNormalize.normalize_obs applies them
        self._norm: tuple[np.ndarray, np.ndarray, float] | None = None
        if obs_norm is not None:
            self._norm = (np.asarray(obs_norm["mean"], dtype=np.float64),
                          1.0 / np.sqrt(np.asarray(obs_norm["var"], dtype=np.float64)
                                        + float(obs_norm["epsilon"])),
                          float(obs_norm["clip"]))

    def reset(self, seed: int | None, context: PolicyContext) -> None:
        if self.obs_dim != len(context.observation_names):
            raise ValueError(f"policy {self.name!r} expects {self.obs_dim} observations, the "
                             f"env gives {len(context.observation_names)}: make the env with "
                             "the same history and raw_imu as in training (model.json 'env')")

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        if self._norm is None:
            return np.asarray(obs, dtype=np.float32)
        mean, inv_std, clip = self._norm
        return np.clip((np.asarray(obs, dtype=np.float64) - mean) * inv_std,
                       -clip, clip).astype(np.float32)

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> Any:
        action, _ = self.policy.predict(self.normalize(obs), deterministic=True)
        return int(action) if np.ndim(action) == 0 else np.asarray(action)


class SB3Policy(PPOPolicy):
    """A trusted SB3 archive (its own VecNormalize, if any, is not part of a .zip)."""

    def __init__(self, model: Any, name: str) -> None:
        super().__init__(model.policy, None, name, {})


# ---------------------------------------------------------------- export
def export_weights(model: Any, where: Path, metadata: Mapping[str, Any]) -> None:
    """Write ``policy.pt`` and ``model.json`` for an SB3 PPO model, atomically."""
    import gymnasium as gym
    import stable_baselines3
    import torch

    import washenv
    from agents.callbacks import replace_dir

    policy = model.policy
    space = model.action_space
    if isinstance(space, gym.spaces.Discrete):
        action = {"type": "Discrete", "n": int(space.n)}
    else:
        action = {"type": "MultiDiscrete", "nvec": [int(n) for n in space.nvec]}
    venv = model.get_vec_normalize_env()
    obs_norm = None
    if venv is not None and venv.norm_obs:
        obs_norm = {"mean": venv.obs_rms.mean.tolist(), "var": venv.obs_rms.var.tolist(),
                    "clip": float(venv.clip_obs), "epsilon": float(venv.epsilon)}
    activation = next(a for a in ACTIVATIONS if activation_class(a) is policy.activation_fn)
    meta = {
        "format": FORMAT,
        "observation_dim": int(model.observation_space.shape[0]),
        "observation_bounds": [float(model.observation_space.low.min()),
                               float(model.observation_space.high.max())],
        "action_space": action,
        "net_arch": list(policy.net_arch) if isinstance(policy.net_arch, list)
        else dict(policy.net_arch),
        "activation": activation,
        "obs_normalization": obs_norm,
        "env": dict(metadata.get("config", {}).get("env", {})),
        "versions": {"stable_baselines3": stable_baselines3.__version__,
                     "torch": torch.__version__.split("+")[0], "washenv": washenv.__version__,
                     "gymnasium": gym.__version__},
        **metadata,
    }
    where = Path(where)
    where.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{where.name}.", dir=where.parent))
    tmp.chmod(0o755)
    torch.save(policy.state_dict(), tmp / WEIGHTS)
    (tmp / METADATA).write_text(json.dumps(meta, indent=2) + "\n")
    replace_dir(tmp, where)


# ---------------------------------------------------------------- loading
def _field(meta: Mapping[str, Any], key: str, kind: type | tuple[type, ...], path: Path) -> Any:
    if key not in meta or not isinstance(meta[key], kind) or isinstance(meta[key], bool):
        raise ValueError(f"{path}: field {key!r} is missing or not a {kind}")
    return meta[key]


def read_metadata(path: Path) -> dict[str, Any]:
    try:
        meta = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: not a readable JSON file ({exc})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise ValueError(f"{path}: field 'format' must be {FORMAT!r}")
    dim = _field(meta, "observation_dim", int, path)
    if not 1 <= dim <= 100_000:
        raise ValueError(f"{path}: observation_dim = {dim}: must be in [1, 100000]")
    bounds = _field(meta, "observation_bounds", list, path)
    if not (len(bounds) == 2 and all(isinstance(b, int | float) and not isinstance(b, bool)
                                     for b in bounds) and bounds[0] < bounds[1]):
        raise ValueError(f"{path}: observation_bounds = {bounds!r}: must be [low, high], "
                         "two numbers with low < high")
    lo, hi = bounds
    action = _field(meta, "action_space", dict, path)
    if action.get("type") == "Discrete":
        if not isinstance(action.get("n"), int) or not 1 <= action["n"] <= 1000:
            raise ValueError(f"{path}: action_space.n must be an integer in [1, 1000]")
    elif action.get("type") == "MultiDiscrete":
        nvec = action.get("nvec")
        if not isinstance(nvec, list) or not all(isinstance(n, int) and n >= 1 for n in nvec):
            raise ValueError(f"{path}: action_space.nvec must be a list of positive integers")
    else:
        raise ValueError(f"{path}: action_space.type must be 'Discrete' or 'MultiDiscrete'")
    arch = _field(meta, "net_arch", (list, dict), path)
    lists = [arch] if isinstance(arch, list) else list(arch.values())
    if not all(isinstance(v, list) for v in lists) or not all(
            isinstance(n, int) and not isinstance(n, bool) and 1 <= n <= 4096
            for v in lists for n in v):
        raise ValueError(f"{path}: net_arch must hold layer widths in [1, 4096]")
    if _field(meta, "activation", str, path) not in ACTIVATIONS:
        raise ValueError(f"{path}: activation must be one of {list(ACTIVATIONS)}")
    norm = meta.get("obs_normalization")
    if norm is not None:
        for key in ("mean", "var"):
            v = norm.get(key) if isinstance(norm, dict) else None
            if not (isinstance(v, list) and len(v) == dim
                    and all(isinstance(x, int | float) and math.isfinite(x) for x in v)):
                raise ValueError(f"{path}: obs_normalization.{key} must be {dim} finite "
                                 "numbers")
        for key in ("clip", "epsilon"):
            if not isinstance(norm.get(key), int | float) or not norm[key] > 0:
                raise ValueError(f"{path}: obs_normalization.{key} must be a positive number")
    meta["observation_bounds"] = [float(lo), float(hi)]
    return meta


def _check_torch_archive(weights: Path, name: str) -> None:
    """A ``policy.pt`` that starts like torch's zip format must be a complete zip archive
    (torch reports a truncated one as ``OSError: [Errno 22] Invalid argument``)."""
    try:
        with weights.open("rb") as f:
            head = f.read(4)
    except FileNotFoundError:
        raise ValueError(f"policy {name!r}: {weights} does not exist") from None
    except OSError as exc:
        raise ValueError(f"policy {name!r}: {weights} cannot be read ({exc})") from None
    if head[:1] == b"\x80":
        return  # a pickle (torch's legacy format): the weights-only unpickler judges it
    if head != b"PK\x03\x04":
        raise ValueError(f"policy {name!r}: {weights} is not a torch weights file (neither "
                         "torch's zip format nor a pickle: empty, garbage or another format); "
                         "refused")
    try:
        with zipfile.ZipFile(weights) as z:
            bad = z.testzip()
    except (zipfile.BadZipFile, OSError, EOFError) as exc:
        raise ValueError(f"policy {name!r}: {weights} is truncated or corrupt (not a complete "
                         f"zip archive, torch's weights-only format: {exc}); refused") from None
    if bad is not None:
        raise ValueError(f"policy {name!r}: {weights} is corrupt (member {bad!r} fails its "
                         "CRC check); refused")


def load_weights_policy(where: Path, name: str) -> PPOPolicy:
    """Rebuild an exported policy from ``model.json`` and ``policy.pt``, unpickling nothing.

    A missing, truncated, garbage or half-written file raises ValueError naming it and
    what is wrong (nothing is written: loading reads only)."""
    import gymnasium as gym
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy

    where = Path(where)
    meta = read_metadata(where / METADATA)
    weights = where / WEIGHTS
    _check_torch_archive(weights, name)
    try:
        state = torch.load(weights, map_location="cpu", weights_only=True)
    except FileNotFoundError:
        raise ValueError(f"policy {name!r}: {weights} does not exist") from None
    except pickle.UnpicklingError as exc:  # an object other than tensors: refuse, run nothing
        raise ValueError(f"policy {name!r}: {weights} is not a weights-only tensor file; "
                         f"refused ({type(exc).__name__}: {str(exc).splitlines()[0]})") from None
    except Exception as exc:  # garbage: torch fails with OSError, IndexError, RuntimeError...
        first = str(exc).splitlines()[0] if str(exc) else ""
        raise ValueError(f"policy {name!r}: {weights} cannot be read as a weights-only tensor "
                         f"file: corrupt or not a torch file; refused "
                         f"({type(exc).__name__}: {first})") from None
    if not isinstance(state, dict) or not all(isinstance(v, torch.Tensor)
                                              for v in state.values()):
        raise ValueError(f"policy {name!r}: {weights} must hold a state_dict of tensors")
    lo, hi = meta["observation_bounds"]
    obs_space = gym.spaces.Box(lo, hi, (meta["observation_dim"],), np.float32)
    a = meta["action_space"]
    act_space = (gym.spaces.Discrete(a["n"]) if a["type"] == "Discrete"
                 else gym.spaces.MultiDiscrete(a["nvec"]))
    activation = activation_class(meta["activation"])
    policy = ActorCriticPolicy(obs_space, act_space, lambda _: 0.0,
                               net_arch=meta["net_arch"], activation_fn=activation)
    try:
        policy.load_state_dict(state, strict=True)
    except RuntimeError as exc:
        raise ValueError(f"policy {name!r}: {weights} does not match the architecture in "
                         f"{METADATA}: {str(exc).splitlines()[0]}") from None
    policy.set_training_mode(False)
    return PPOPolicy(policy, meta["obs_normalization"], name, meta)


def load_ppo_policy(path: Path, *, trust_model: bool, name: str) -> PPOPolicy:
    """``ppo:DIR`` (an export: weights-only) or ``ppo:FILE.zip`` (SB3; trusted only)."""
    path = Path(path)
    if path.is_dir():
        return load_weights_policy(path, name)
    if not trust_model:
        raise ValueError(f"policy {name!r}: {path} is an SB3 archive, which unpickles Python "
                         "objects and can run code; give an exported model directory "
                         "(policy.pt + model.json), or pass --trust-model (trust_model=True) "
                         "only for a file you trust")
    from stable_baselines3 import PPO

    return SB3Policy(PPO.load(str(path), device="cpu"), name)
