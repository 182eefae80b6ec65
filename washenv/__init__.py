"""washenv: a PyBullet benchmark for semi-active vibration control of a washing machine.

Importing the package registers ``washenv/SpinCycle-v0`` with Gymnasium; it builds no
world and imports neither PyBullet nor torch (the entry point is a string).
"""

from gymnasium.envs.registration import register, registry

__version__ = "0.1.0"

ENV_ID = "washenv/SpinCycle-v0"

if ENV_ID not in registry:
    register(id=ENV_ID, entry_point="washenv.envs.spin_cycle_v0:SpinCycleEnv",
             disable_env_checker=False)
