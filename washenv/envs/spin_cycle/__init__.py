"""The parts of washenv/SpinCycle-v0 (washenv/envs/spin_cycle_v0.py), one idea a module.

- :mod:`~washenv.envs.spin_cycle.cycle_config`: what the env is made with:
  ``SpinCycleConfig`` (the defaults) and the files in ``configs/env/``, the keyword
  arguments checked and resolved, the load source, the action space. Imports neither
  PyBullet nor numba (the command line reads the defaults from it).
- :mod:`~washenv.envs.spin_cycle.cycle_reward`: the reward and its early-end charge, and why
  an episode ends.
- :mod:`~washenv.envs.spin_cycle.cycle_observation`: the observation (the IMU part of
  :mod:`washenv.envs.core.signals`, the drum speed, the levels, the phase).

What both tasks share (the physics of a control step, the walking indices, the
episode's record, the ``info``, the load draw, rendering) is :mod:`washenv.envs.core`.

The episode length against Gymnasium's TimeLimit, shared with SpinControl, is
:mod:`washenv.envs.core.time_limit`. The env's public names are importable from
``washenv.envs.spin_cycle_v0``.
"""
