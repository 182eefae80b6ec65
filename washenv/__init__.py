"""washenv: a PyBullet benchmark for semi-active vibration control of a washing machine."""

__version__ = "0.1.0"
