"""The ``washenv`` command line (``washenv --help``): one small module per command family
over the library; the training commands come from the ``washenv.commands`` entry point.

- ``main``: the parser, the plugin commands and the exit statuses;
- ``arguments``: the env arguments shared by evaluate and rollout;
- ``policies``: the default policy list and ``shipped``;
- ``evaluate``: ``evaluate`` and ``report`` (the evaluation harness);
- ``rollout``: one episode of one policy;
- ``tools``: ``plant``, ``list``, ``bench``.
"""

from washenv.cli.arguments import env_kwargs, parse_env_pairs
from washenv.cli.main import build_parser, main
from washenv.cli.policies import MODELS_DIR, default_policies, expand_policies
from washenv.cli.rollout import episode_end

__all__ = ["MODELS_DIR", "default_policies", "build_parser", "env_kwargs", "episode_end",
           "expand_policies", "main", "parse_env_pairs"]
