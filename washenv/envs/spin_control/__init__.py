"""The units of washenv/SpinControl-v0 (spin_control_v0.py): its config, the drum's
command, its observation, and the step's bookkeeping."""
