"""Gottwald–Melbourne 0–1 test against a separate implementation written here in complex form
(Gottwald & Melbourne 2009, SIAM J. Appl. Dyn. Syst. 8, §3: z_c(j) = Σ_{k≤j} x_k e^{ikc},
M_c(n) = ⟨|z_c(j+n) − z_c(j)|²⟩, D_c = M_c − V_osc, K_c = corr(n, D_c), K = median K_c)."""
import numpy as np
import pytest

from planetherm.dynamics.analysis import zero_one_test


def _zero_one_complex(x, n_c=100, seed=0):
    x = np.asarray(x, float) - np.mean(x)
    N = x.size
    n = np.arange(1, N // 10 + 1)
    cs = np.random.default_rng(seed).uniform(np.pi / 5, 4 * np.pi / 5, n_c)
    ks = []
    for c in cs:
        z = np.cumsum(x * np.exp(1j * c * np.arange(1, N + 1)))
        m = np.array([np.mean(np.abs(z[k:] - z[:-k]) ** 2) for k in n])
        d = m - np.mean(x) ** 2 * (1 - np.cos(n * c)) / (1 - np.cos(c))
        ks.append(np.corrcoef(n, d)[0, 1])
    return float(np.median(ks))


def test_zero_one_test_matches_the_complex_formulation():
    # logistic map at r = 3.9 (chaotic) and a two-frequency quasi-periodic signal
    x = np.empty(2000)
    x[0] = 0.3
    for i in range(1, x.size):
        x[i] = 3.9 * x[i - 1] * (1 - x[i - 1])
    j = np.arange(2000)
    q = np.cos(0.7 * j) + 0.5 * np.cos(0.7 * np.sqrt(2) * j)
    for sig in (x, q):
        assert zero_one_test(sig, n_c=20, seed=3) == pytest.approx(_zero_one_complex(sig, n_c=20, seed=3), abs=1e-9)
    assert zero_one_test(x, n_c=20, seed=3) > 0.8     # chaos: K → 1
