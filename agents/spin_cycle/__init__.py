"""SpinCycle-v0's controllers: the paper's Table 1 rule, the classical baselines and their
tuning on validation. Imports the shared agents modules, never agents/spin_control."""
