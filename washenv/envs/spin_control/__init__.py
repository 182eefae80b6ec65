"""The parts of washenv/SpinControl-v0 (washenv/envs/spin_control_v0.py): its config
(:mod:`~washenv.envs.spin_control.control_config`, free of PyBullet), the drum's command
(:mod:`~washenv.envs.spin_control.drum`) and its observation
(:mod:`~washenv.envs.spin_control.observation`). The plant, the IMU, the ground truth and
the TimeLimit check are SpinCycle's."""
