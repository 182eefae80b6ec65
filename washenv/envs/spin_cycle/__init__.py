"""The parts of washenv/SpinCycle-v0 (washenv/envs/spin_cycle_v0.py), one idea a module.

- :mod:`~washenv.envs.spin_cycle.cycle_config`: what the env is made with:
  ``SpinCycleConfig`` (the defaults) and the files in ``configs/env/``, the keyword
  arguments checked and resolved, the load source, the action space. Imports neither
  PyBullet nor numba (the command line reads the defaults from it).
- :mod:`~washenv.envs.spin_cycle.stepping`: one control step of physics, the walking
  indices, the reward and its early-end charge, the episode's record, ends and summary.
- :mod:`~washenv.envs.spin_cycle.signals`: what the agent is handed: the observation
  (layout, scales, window) and the per-step ``info``.
- :mod:`~washenv.envs.spin_cycle.render`: rgb_array frames, the motion view and the GUI.

The episode length against Gymnasium's TimeLimit, shared with SpinControl, is
:mod:`washenv.envs.time_limit`. The env's public names are importable from
``washenv.envs.spin_cycle_v0``.
"""
