"""The shipped configuration files (presets, env, loads, ppo, score, baselines), read as
package data through importlib.resources (washenv.params.CONFIG_DIR); no code."""
