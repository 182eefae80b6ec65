"""The env core both tasks are built on, one idea a module.

- :mod:`~washenv.envs.core.base`: ``PlantEnv``, which owns reset and the skeleton of step
  (one control step of physics, the walking indices, the episode's record and summary),
  render, close and the TimeLimit check.
- :mod:`~washenv.envs.core.time_limit`: the episode length against Gymnasium's
  TimeLimit, checked at reset.
- :mod:`~washenv.envs.core.env_arguments`: the keyword arguments split into the config's
  and the run's (an unknown name refused with the closest allowed one, the render mode
  checked), the history both configs have, and the next episode's load drawn from a fixed
  load, a set or the reset's options.
- :mod:`~washenv.envs.core.signals`: the IMU part of the observation (names, scales,
  clipping) and the per-step ``info``.
- :mod:`~washenv.envs.core.render`: rgb_array frames, the motion view and the GUI.

A task's package (``spin_cycle/``, ``spin_control/``) imports from here and never from
the other task's.
"""
