"""Policies for washenv: the paper's rule, classical baselines and learned agents."""
