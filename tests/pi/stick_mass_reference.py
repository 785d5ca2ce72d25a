#!/usr/bin/env python3
# Independent fine-step reference for the stick mass at the marked instants t1..t13 of the chapter-4 base case
# (docs/path-integration.md section 6.1, issue 19): event-driven stochastic Heun (trapezoidal) integration of the slip equation (eq 4.22 with
# the sgn(u) friction of eq 4.8, the finite reversed friction below u = 0) and the stick stage (eq 4.21), in the
# dimensionless units of docs/stick-slip.md, from the leave point (x0, omega~) of eq 4.23, deterministic mu1.
# Entering stick (eq 4.10): an armed path (|u| has exceeded e since the last leave) whose |u| falls to e where the
# rock holds the bit (|x + c omega~ - f_a| <= f_s); a crossing of the band inside a step with both ends outside is
# drawn with the Brownian-bridge probability exp(-2 d0 d1 / (G h)) (a second-order correction at these steps).
# Several step counts per marked interval run on one Brownian path (the coarse increments are sums of the fine
# ones), so the paired differences between them show the reference's own step error.
# Usage: /usr/bin/python3 tests/pi/stick_mass_reference.py coulomb|exponential leave_phase_rad marked_interval
#        paths seed steps_per_interval... (finest first, each a divisor of the first)
#   e.g. coulomb 3.570113 0.316338 100000 7 2048 512 128
# Measured (docs/path-integration.md 6.1, "Converged reference"): the exponential law's t13 stick mass still moves by
# 3.6e-4 from interval / 1024 to / 2048 (order 1.34), so fine_reference.csv holds it extrapolated; Coulomb's does not move.
# Prints, per step count, the stick mass at t1..t13 and, between consecutive step counts, the paired differences
# with their standard errors.
import sys

import numpy as np

law, phase, interval, paths, seed = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), int(
    sys.argv[5])
levels = [int(a) for a in sys.argv[6:]]
c = 0.344977; w = 0.4; fa = 1.179625; fs = 1.557104; f0 = 0.294906; om1 = 1.2; G = 2 * np.pi * 2e-4
e = 0.003; omn = 3.130319; scale = fs / 0.3


def fk(u):
    if law == "coulomb":
        return np.full_like(u, scale * 0.21)
    return scale * (0.21 + 0.09 * np.exp(-0.3 * 2 * np.pi * omn * np.abs(u)))


def accel(t, x, v):
    u = w - v
    return fa + f0 * np.sin(phase + om1 * t) + np.where(u >= 0, 1.0, -1.0) * fk(u) - c * v - x  # eq 4.22


x0 = fa + fs - c * w  # eq 4.23
finest = levels[0]
assert all(finest % n == 0 for n in levels)
rng = np.random.default_rng(seed)
bridge_rng = np.random.default_rng(seed + 1000003)


class Level:
    def __init__(self, n):
        self.n = n
        self.r = finest // n
        self.h = interval / n
        self.x = np.full(paths, x0)
        self.v = np.full(paths, w)
        self.stuck = np.zeros(paths, bool)
        self.armed = np.zeros(paths, bool)
        self.dW = np.zeros(paths)
        self.marks = []  # stuck indicators at t2..t13
        self.moments = []  # mean and std of x and v (all samples) at t2..t13

    def step(self, k):  # the step that ends at fine index k (its time (k) h_fine from the leave)
        h = self.h
        t = (k - self.r) * interval / finest
        x, v = self.x, self.v
        u = w - v
        a = accel(t, x, v)
        # Stochastic Heun (trapezoidal drift, additive noise): weak order 2 where the drift is smooth.
        x_pred = x + h * v
        v_pred = v + h * a + self.dW
        x_slip = x + 0.5 * h * (v + v_pred)
        v_slip = v + 0.5 * h * (a + accel(t + h, x_pred, v_pred)) + self.dW
        x_stick = x + w * h  # eq 4.21
        leave = self.stuck & (x_stick >= x0)  # the required friction reaches f_s (eq 4.23)
        u1 = w - v_slip
        hold = np.abs(x_slip + c * w - fa) <= fs  # eq 4.21 at the step's end
        d0 = np.abs(u) - e
        d1 = np.abs(u1) - e
        reach = self.armed & ((d1 <= 0) | (np.sign(u1) != np.sign(u)))
        bridge = self.armed & (d0 > 0) & (d1 > 0) & (np.sign(u1) == np.sign(u))
        p = np.exp(-2 * np.where(bridge, d0 * d1, 0.0) / (G * h))
        bridge &= bridge_rng.random(paths) < p
        reach |= bridge
        slipping = ~self.stuck
        enter = slipping & reach & hold
        passed = slipping & reach & ~hold
        armed = np.where(passed, False, self.armed | (np.abs(u1) > e))
        self.x = np.where(self.stuck, np.where(leave, x0, x_stick), np.where(enter, x_slip, x_slip))
        self.v = np.where(self.stuck, w, np.where(enter, w, v_slip))
        self.armed = np.where(self.stuck, False, np.where(enter, False, armed))
        self.stuck = np.where(self.stuck, ~leave, enter)
        self.dW[:] = 0.0


runs = [Level(n) for n in levels]
sqrt_gh = np.sqrt(G * interval / finest)
for k in range(1, 12 * finest + 1):
    dW = rng.standard_normal(paths) * sqrt_gh
    for lv in runs:
        lv.dW += dW
        if k % lv.r == 0:
            lv.step(k)
            if k % finest == 0:
                lv.marks.append(lv.stuck.copy())
                lv.moments.append((lv.x.mean(), lv.x.std(), lv.v.mean(), lv.v.std()))
for lv in runs:
    mass = [1.0] + [m.mean() for m in lv.marks]
    se = [0.0] + [np.sqrt(m.mean() * (1 - m.mean()) / paths) for m in lv.marks]
    print("%s n=%d h=%.6g mass %s" % (law, lv.n, lv.h, " ".join("%.5f" % m for m in mass)))
    print("%s n=%d h=%.6g se   %s" % (law, lv.n, lv.h, " ".join("%.5f" % m for m in se)))
    for j, m in enumerate(lv.moments):
        print("%s n=%d moments t%d mean_x %.6f std_x %.6f mean_v %.6f std_v %.6f" % ((law, lv.n, j + 2) + m))
for a, b in zip(runs, runs[1:]):
    diff = [(bm.astype(float) - am.astype(float)) for am, bm in zip(a.marks, b.marks)]
    print("%s diff n=%d-n=%d %s" % (law, b.n, a.n, " ".join("%.5f(%.5f)" % (d.mean(), d.std() / np.sqrt(paths))
                                                             for d in diff)))
