"""Evaluation harness: load sets, rollouts, statistics and reports."""
