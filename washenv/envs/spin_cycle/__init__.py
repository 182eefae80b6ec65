"""The units of washenv/SpinCycle-v0 (washenv/envs/spin_cycle_v0.py), one job a module.

- :mod:`~washenv.envs.spin_cycle.config`: ``SpinCycleConfig`` (the env's defaults) and
  the files of defaults in ``configs/env/``; imports neither PyBullet nor numba.
- :mod:`~washenv.envs.spin_cycle.arguments`: the keyword arguments, checked and resolved.
- :mod:`~washenv.envs.spin_cycle.load_source`: a fixed load or a load set drawn per reset.
- :mod:`~washenv.envs.spin_cycle.action`: the action space and its checking.
- :mod:`~washenv.envs.spin_cycle.observation`: the observation's layout, scales, window.
- :mod:`~washenv.envs.spin_cycle.simulation`: one control step of physics.
- :mod:`~washenv.envs.spin_cycle.walking`: the walking indices (paper's and measured).
- :mod:`~washenv.envs.spin_cycle.reward`: the per-step reward and the early-end charge.
- :mod:`~washenv.envs.spin_cycle.episode`: the episode's record, ends and summary.
- :mod:`~washenv.envs.spin_cycle.info`: the per-step ``info``.
- :mod:`~washenv.envs.spin_cycle.render`: rgb_array frames and the GUI.
- :mod:`~washenv.envs.spin_cycle.wrappers`: the episode length against the TimeLimit.

The env's public names are importable from ``washenv.envs.spin_cycle_v0``.
"""
