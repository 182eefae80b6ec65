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

The modules, lowest first (none imports torch before a model is built or loaded):
:mod:`~washenv_agents.ppo.network` (activations, the policy class),
:mod:`~washenv_agents.ppo.format` (``model.json`` and its checks),
:mod:`~washenv_agents.ppo.export` (writing an export), :mod:`~washenv_agents.ppo.load`
(reading one back).
"""

from washenv_agents.ppo.export import export_weights, replace_dir
from washenv_agents.ppo.format import FORMAT, FORMAT_RESIDUAL, METADATA, WEIGHTS, read_metadata
from washenv_agents.ppo.load import load_ppo_policy, load_weights_policy
from washenv_agents.ppo.network import ACTIVATIONS, PPOPolicy, SB3Policy, activation_class

__all__ = ["ACTIVATIONS", "FORMAT", "FORMAT_RESIDUAL", "METADATA", "WEIGHTS", "PPOPolicy",
           "SB3Policy", "activation_class", "export_weights", "load_ppo_policy",
           "load_weights_policy", "read_metadata", "replace_dir"]
