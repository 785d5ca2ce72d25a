#!/usr/bin/env python3
"""Independent checks of the path integration's reflection at u = 0 (docs/path-integration.md 6.2); not in the suite.

1. The image kernel about the drifted mean, phi(y - s - m) + phi(y + s + m) (what the engine used before), against
   the exact transition of a Brownian motion with the constant drift mu reflected at 0,
   phi(y - s - m) + e^{-2 mu s / G} phi(y + s - m) - (2 mu / G) e^{2 mu y / G} Phi(-(y + s + m) / sigma), m = mu h,
   chained over one marked interval (T = 0.316, G = 2 pi S0 = 1.26e-3) in n steps on a fine 1-D grid, from the line:
   the error of the mean and std of the distance y to the line at T.
2. The clipped share ("atom") and the mean end of the Monte Carlo solver's reflection with the pause (block_simulation
   reflect_at_zero: free end s ~ N(s0 + m1, s^2), bridge minimum by one uniform, end max(0, s + L - kappa L)) by
   2,000,000 draws, against closed forms for the drifted reflection with the pause (docs/path-integration.md 6.2;
   derived there for the drift-aware PI kernel, engines/path_integration/reflected_kernel, section 6.4; its unit test
   tests/pi/test_pi_reflected_kernel.cpp asserts these four cases' clipped share and mean end).
Usage: /usr/bin/python3 tests/pi/reflection_drift_reference.py   (numpy, scipy; about a minute)
"""
import numpy as np
from scipy.integrate import quad
from scipy.special import erfc, erfcx

G, T = 1.26e-3, 0.316


def chained(mu, n, exact):
    h = T / n
    s2 = G * h
    N, L = 2500, 0.25
    y = (np.arange(N) + 0.5) * L / N
    dy = L / N
    phi = lambda z: np.exp(-0.5 * z * z / s2) / np.sqrt(2 * np.pi * s2)

    def kernel(S, Y):
        if exact:
            return (phi(Y - S - mu * h) + np.exp(-2 * mu * S / G) * phi(Y + S - mu * h)
                    - (2 * mu / G) * np.exp(2 * mu * Y / G) * 0.5 * erfc((Y + S + mu * h) / np.sqrt(2 * s2)))
        return phi(Y - S - mu * h) + phi(Y + S + mu * h)

    p = kernel(0.0, y)
    p /= p.sum() * dy
    K = kernel(y[:, None], y[None, :])
    K /= K.sum(1, keepdims=True) * dy
    for _ in range(n - 1):
        p = (p * dy) @ K
    m = (p * y).sum() * dy
    return m, np.sqrt((p * y * y).sum() * dy - m * m)


Phi = lambda q: 0.5 * erfc(-q / np.sqrt(2))


def touched_density(y, s0, m1, s, k):
    s2 = s * s
    norm = 1 / (s * np.sqrt(2 * np.pi))
    c = 1 + k
    beta = m1 * (1 - k) / c
    z = (s0 + y + beta) / s
    ee = -0.5 * (y + s0 - m1) ** 2 / s2 - 2 * m1 * s0 / s2
    tail = (0.5 * erfcx(z / np.sqrt(2)) * np.exp(ee) if z >= 0 else
            np.exp((beta ** 2 + 2 * beta * (s0 + y) + 2 * m1 * (y - s0) - m1 ** 2) / (2 * s2)) * 0.5 * erfc(z / np.sqrt(2)))
    return 2 / c * norm * np.exp(ee) - 2 * beta / (c * s2) * tail


def untouched_density(y, s0, m1, s):
    norm = 1 / (s * np.sqrt(2 * np.pi))
    return norm * (np.exp(-0.5 * (y - s0 - m1) ** 2 / s ** 2) - np.exp(-0.5 * (y + s0 - m1) ** 2 / s ** 2 - 2 * m1 * s0 / s ** 2))


def atom(s0, m1, s, k):
    c = 1 + k
    beta = m1 * (1 - k) / c
    p = (s0 + beta) / s
    A = np.exp(-2 * m1 * s0 / s ** 2) * Phi(-(s0 - m1) / s)
    B = (np.exp(-(s0 + m1) ** 2 / (2 * s * s)) * 0.5 * erfcx(p / np.sqrt(2)) if p >= 0 else
         np.exp(p * p / 2 - (s0 + m1) ** 2 / (2 * s * s)) * 0.5 * erfc(p / np.sqrt(2)))
    return Phi(-(s0 + m1) / s) + A - 2 / c * A + (1 - k) / c * (A - B)


if __name__ == "__main__":
    for mu in (0.12, 0.59):  # the slip drift at the leave point: exponential law, Coulomb law
        ref = chained(mu, 64, True)
        print("mu = %.2f: exact mean %.6f std %.6f (n = 16: %.6f)" % (mu, ref[0], ref[1], chained(mu, 16, True)[0]))
        for n in (4, 8, 16, 32, 64):
            a = chained(mu, n, False)
            print("  n = %2d image about the drifted mean: mean error %+.3e, std error %+.3e" % (n, a[0] - ref[0], a[1] - ref[1]))
    rng = np.random.default_rng(1)
    for (s0, m1, s, k) in [(0, 0.19, 0.02, 0.21), (0.0, 0.0117, 0.005, 0.21), (0.01, 0.01, 0.005, 0.04), (0.003, -0.002, 0.005, 0.3)]:
        N = 2000000
        S = s0 + m1 + s * rng.standard_normal(N)
        U = rng.random(N)
        mn = 0.5 * (s0 + S - np.sqrt((S - s0) ** 2 - 2 * s * s * np.log(U)))
        push = np.maximum(0, -mn)
        end = np.where(mn < 0, S + push - k * push, S)
        formula_mean = quad(lambda y: y * (touched_density(y, s0, m1, s, k) + untouched_density(y, s0, m1, s)), 0, np.inf, limit=200)[0]
        print("s0 %.4f m1 %+.4f s %.4f kappa %.2f: clipped %.6f (draws %.6f), mean end %.6e (draws %.6e, se %.1e)"
              % (s0, m1, s, k, atom(s0, m1, s, k), np.mean(end < 0), formula_mean, np.mean(np.maximum(end, 0)),
                 np.std(np.maximum(end, 0)) / np.sqrt(N)))
