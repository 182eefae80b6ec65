"""The probe's read-out: ridge regression on standardised features and its R^2."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("torch")

from washenv_agents.ppo.probe import fit_readout, predict, r_squared  # noqa: E402


def test_a_linear_target_is_read_out_and_noise_is_not():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(400, 6)) * [1, 10, 0.1, 1, 1, 1]  # scales the ridge must not mind
    y = 0.3 * x[:, 1] - 2.0 * x[:, 2] + 0.5
    readout = fit_readout(x[:300], y[:300], ridge=1e-6)
    assert r_squared(y[300:], predict(readout, x[300:])) > 0.999
    noise = rng.normal(size=400)
    assert r_squared(noise[300:], predict(fit_readout(x[:300], noise[:300]), x[300:])) < 0.05
    assert r_squared(y, np.full_like(y, y.mean())) == pytest.approx(0.0)


def test_a_constant_column_does_not_break_the_fit():
    x = np.column_stack([np.linspace(0, 1, 50), np.ones(50)])
    y = 2 * x[:, 0]
    assert r_squared(y, predict(fit_readout(x, y, ridge=1e-9), x)) > 0.999
