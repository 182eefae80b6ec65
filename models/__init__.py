"""The shipped PPO models (one folder each: policy.pt, model.json), read as package data
through importlib.resources (washenv.params.MODELS_DIR); no code."""
