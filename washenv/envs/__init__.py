"""Gymnasium environments of washenv, one file per version."""
