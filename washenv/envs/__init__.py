"""Gymnasium environments of washenv: one version file per env (spin_cycle_v0.py), its
units in a package (spin_cycle/)."""
