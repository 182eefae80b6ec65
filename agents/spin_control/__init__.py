"""SpinControl-v1's controllers: the plans, the firmware and firmware:vibration, and their
tuning on spin-validation. Imports the shared agents modules, never agents/spin_cycle."""
