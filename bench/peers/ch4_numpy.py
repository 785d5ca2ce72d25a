#!/usr/bin/env python3
"""The chapter-4 single-DOF stick-slip Monte Carlo written the way a researcher would write it in numpy.

The peer drillsim's ch4 Monte Carlo is compared with (bench/run_suite.sh): the base case of
configs/ch4_sdof_stick_slip.toml (mu1 deterministic, white noise of intensity S0 on the kinetic friction in
slip), vectorised over samples, one numpy expression per update, numpy's default generator (PCG64).

Model (dimensionless, seed eqs 4.12-4.23; docs/stick-slip.md sections 2-3):
  slip:  x' = v,  v' = f_a + f0 sin(omega_1 t) + d f_k - c v - x + W(t),  d = sgn(u), u = omega~ - v
  stick: x' = omega~, friction needed r = x + c omega~ - f_a; leaves when r > f_s (eq 4.23), d = +1
  entry (eq 4.10): an armed slipping sample (|u| > e~ since its leave) whose d u falls to e~ enters stick if
  |x + c omega~ - f_a| <= f_s, otherwise passes the band (u changes sign: d reverses at u = 0); a step whose
  ends are both outside the band touched it with the Brownian-bridge probability (--stick-line-crossings on, the
  default; bench/run_suite.sh runs it off, with drillsim's solver.stick_line_crossings = false, because drillsim's
  crossings are a different method: the bridge on the noise path's points and a reflection at u = 0).
Central difference as kick-drift-kick with the damping averaged over the step, the noise at the nodes
W_n = sqrt(2 pi S0 / dt) U_n (eq 4.39). The band is tested at the smooth part's end and after the node's
impulse, the two points drillsim's step tests. Transitions switch the stage at the node after them; their
instants are interpolated linearly inside the step for the stick durations. Every sample starts in stick
shortly before the deterministic cycle's leave instant t1 (phase omega_1 t1 = 3.570113 rad, docs/stick-slip.md
section 4), as drillsim's `initial_state = "leave_stick"` does.

Prints one JSON line: samples, steps, seconds of the Monte Carlo loop, the stick ratio R = stick time / period
over each sample's complete cycles, first leave to last leave (eq 4.40; the stick fraction of the whole run for a
sample with fewer than two leaves, as drillsim counts it), its mean and standard error, and the fraction of
samples with a complete cycle (drillsim's mc.fraction_with_stick_slip).
"""
import argparse
import json
import math
import time

import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--samples", type=int, default=10000)
    p.add_argument("--time-step", type=float, default=3.1946e-4, help="s (drillsim's solver.time_step)")
    p.add_argument("--cycles", type=int, default=20, help="deterministic stick-slip periods")
    p.add_argument("--seed", type=int, default=20180127)
    p.add_argument("--stick-line-crossings", choices=["on", "off"], default="on",
                   help="on: Brownian-bridge entries between the step's node values (drillsim's crossings use the "
                        "noise path's points and add a reflection at u = 0, so they differ); off: the band tested "
                        "at the step ends only, as drillsim's solver.stick_line_crossings = false (bench/run_suite.sh)")
    a = p.parse_args()

    # configs/ch4_sdof_stick_slip.toml, [model], [bit_rock], [friction], [random.kinetic_friction].
    J, K, alpha, beta = 137.689, 1349.2, 0.1, 0.1
    W_bit, rpm = 2.0e5, 75.127647
    a_cut, b_cut, cutters, r_b = 1.0e4, 2500.0, 3, 0.22
    mu1, mu2, e_dim, S0 = 0.3, 0.21, 0.0590051, 0.0002
    # Dimensionless groups (eqs 4.13-4.19).
    wn = math.sqrt(K / J)
    c = (alpha * J + beta * K) / (J * wn)
    scale = 2.0 * math.pi * K
    f_a, f_s, f_k, f0 = a_cut / scale, W_bit * r_b * mu1 / scale, W_bit * r_b * mu2 / scale, b_cut / scale
    w = rpm / 60.0 / wn
    omega_1 = cutters * w
    e = e_dim / (2.0 * math.pi * wn)
    period = 2.0 * math.pi / omega_1  # the base case's cycle locks to the harmonic (period 1)
    dt = a.time_step * wn
    steps = int(math.ceil(a.cycles * period / dt))
    t1 = 3.570113 / omega_1  # leave instant of the deterministic cycle
    lead = 100 * dt  # start in stick this long before it
    t = t1 - lead
    n = a.samples
    noise_scale = math.sqrt(2.0 * math.pi * S0 / dt)
    G = 2.0 * math.pi * S0
    rng = np.random.default_rng(a.seed)
    crossings = a.stick_line_crossings == "on"

    x = np.full(n, f_a + f_s - c * w - w * lead)  # eq 4.23's x0, moved back along the stick line
    v = np.full(n, w)
    stuck = np.ones(n, dtype=bool)
    d = np.ones(n)
    armed = np.zeros(n, dtype=bool)
    acc = np.zeros(n)
    stick_time = np.zeros(n)
    leaves = np.zeros(n, dtype=np.int64)
    first_leave = np.full(n, np.nan)
    last_leave = np.full(n, np.nan)
    stick_at_first = np.zeros(n)
    stick_at_last = np.zeros(n)
    half = 0.5 * dt
    divisor = 1.0 / (1.0 + c * half)

    start, start_cpu = time.perf_counter(), time.process_time()
    for k in range(steps):
        t_end = t + dt
        noise = noise_scale * rng.standard_normal(n)
        # Slip update (every sample; the stuck ones are overwritten below).
        v_half = v + half * acc
        x_slip = x + dt * v_half
        force = f_a + f0 * math.sin(omega_1 * t_end) + d * f_k
        # The band is tested where drillsim tests it: at the smooth part's end (before the node's noise impulse)
        # and at the node after it. Testing the node only missed the paths that reach the band in the step and
        # are pushed back by the impulse (R 0.00015 low at 10,000 samples x 4 cycles).
        v_smooth = (v_half + half * (force - x_slip)) * divisor
        v_slip = v_smooth + half * noise * divisor
        u_old, u_mid, u_new = d * (w - v), d * (w - v_smooth), d * (w - v_slip)
        armed_mid = armed | (u_mid > e)
        reach_smooth = ~stuck & armed & (u_mid <= e)
        reach_node = ~stuck & ~reach_smooth & armed_mid & (u_new <= e)  # entered at the impulse, at t + dt
        armed_now = armed_mid | (u_new > e)
        reach = reach_smooth | reach_node
        # Stick-line crossings inside the step (the config's stick_line_crossings = true): a speed path that
        # stays outside the band at both ends touched it in between with the Brownian-bridge probability
        # exp(-2 d0 d1 / (G dt)), G = 2 pi S0 (docs/path-integration.md section 2.1); it enters at the step's end.
        d0, d1 = u_old - e, u_new - e
        if crossings:
            bridge = ~stuck & armed & ~reach & (d0 > 0.0) & (d1 > 0.0)
            bridge &= rng.random(n) < np.exp(-2.0 * np.maximum(d0, 0.0) * np.maximum(d1, 0.0) / (G * dt))
        else:
            bridge = np.zeros(n, dtype=bool)
        reach |= bridge
        holds = np.abs(x_slip + c * w - f_a) <= f_s
        enter = reach & holds
        reverse = ~stuck & (u_new < 0.0) & ~enter
        # Stick update: moves with the ground until the friction it needs exceeds f_s.
        x_stick = x + w * dt
        r_old, r_new = x + c * w - f_a, x_stick + c * w - f_a
        leave = stuck & (r_new > f_s)
        # Stick time inside the step: whole steps in stick, the interpolated parts of the switching steps.
        frac_leave = np.clip((f_s - r_old) / np.where(leave, r_new - r_old, 1.0), 0.0, 1.0)
        frac_enter = np.where(bridge | reach_node, 1.0,
                              np.clip((u_old - e) / np.where(enter, u_old - u_mid, 1.0), 0.0, 1.0))
        stick_time += np.where(stuck & ~leave, dt, 0.0) + np.where(leave, frac_leave * dt, 0.0) + np.where(
            enter, (1.0 - frac_enter) * dt, 0.0)
        t_leave = t + frac_leave * dt
        stick_leave = stick_time  # includes this step's stick part before the leave
        first = leave & (leaves == 0)
        first_leave = np.where(first, t_leave, first_leave)
        stick_at_first = np.where(first, stick_leave, stick_at_first)
        last_leave = np.where(leave, t_leave, last_leave)
        stick_at_last = np.where(leave, stick_leave, stick_at_last)
        leaves += leave
        # New state.
        slipping = ~stuck & ~enter
        x = np.where(stuck, x_stick, x_slip)
        v = np.where(slipping, v_slip, w)
        d = np.where(reverse, -d, d)
        passed = reach & ~holds  # reached the band but cannot hold: disarmed until |u| exceeds e again
        armed = np.where(leave | passed, False, np.where(slipping, armed_now, armed))
        stuck = (stuck & ~leave) | enter
        force_end = f_a + f0 * math.sin(omega_1 * t_end) + d * f_k
        acc = np.where(stuck, 0.0, force_end - c * v - x + noise)
        t = t_end
    seconds, cpu_seconds = time.perf_counter() - start, time.process_time() - start_cpu

    # R per sample as drillsim's summarize_cycles defines it (numerics/src/stick_slip.cpp): over the complete
    # cycles, first to last leave, for a sample that left stick at least twice; otherwise the stick fraction of
    # the whole run (0 for a sample that never re-sticks), and such samples count in the mean too.
    span = last_leave - first_leave
    complete = leaves >= 2
    whole_run = steps * dt
    ratio = np.where(complete, (stick_at_last - stick_at_first) / np.where(complete, span, 1.0),
                     stick_time / whole_run)
    print(json.dumps({
        "samples": n,
        "steps": steps,
        "sample_steps": n * steps,
        "seconds": seconds,
        "ns_per_sample_step": 1e9 * seconds / (n * steps),
        "cpu_seconds": cpu_seconds,
        "cpu_ns_per_sample_step": 1e9 * cpu_seconds / (n * steps),
        "stick_ratio_mean": float(ratio.mean()),
        "stick_ratio_std": float(ratio.std(ddof=1)),
        "stick_ratio_mean_stderr": float(ratio.std(ddof=1) / math.sqrt(ratio.size)),
        "stick_ratio_count": int(ratio.size),
        "fraction_with_stick_slip": float(complete.mean()),
        "stick_line_crossings": a.stick_line_crossings,
    }))


if __name__ == "__main__":
    main()
