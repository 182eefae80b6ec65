"""The parts of washenv/SpinControl-v1 (washenv/envs/spin_control_v1.py): its config
(:mod:`~washenv.envs.spin_control.control_config`, free of PyBullet), and its interface
to a policy, the drum's command and the observation
(:mod:`~washenv.envs.spin_control.interface`). The loop, the info and the walking index
are the env core's (washenv/envs/core/); the plant, its sensors and the ground truth are
washenv/plant/'s and washenv/sensors/'."""
