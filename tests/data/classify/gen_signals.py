#!/usr/bin/env python3
"""Generate the reference signals of tests/tests/classify.rs (pure Python, deterministic).

Run from anywhere: `python3 tests/data/classify/gen_signals.py` rewrites the CSVs beside
this script. Each file has a header `t,y`; README.md states how each signal is made and
its known class.
"""

import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))


def rk4(f, x, t, h):
    k1 = f(t, x)
    k2 = f(t + h / 2, [a + h / 2 * b for a, b in zip(x, k1)])
    k3 = f(t + h / 2, [a + h / 2 * b for a, b in zip(x, k2)])
    k4 = f(t + h, [a + h * b for a, b in zip(x, k3)])
    return [a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(x, k1, k2, k3, k4)]


def integrate(f, x0, times, h_max):
    """x(t) at the given (increasing, possibly non-uniform) times, RK4 with steps <= h_max."""
    x, t, out = list(x0), times[0], []
    for tk in times:
        while tk - t > 1e-12:
            n = max(1, math.ceil((tk - t) / h_max - 1e-9))
            h = (tk - t) / n
            for _ in range(n):
                x = rk4(f, x, t, h)
                t += h
            t = tk
        out.append(x[0])
    return out


def grid(t0, t1, dt):
    n = round((t1 - t0) / dt)
    return [t0 + i * dt for i in range(n + 1)]


def write(name, t, y):
    with open(os.path.join(HERE, name), "w") as fh:
        fh.write("t,y\n")
        for a, b in zip(t, y):
            fh.write(f"{a:.5f},{b:.6g}\n")


def linear(zeta, omega):
    return lambda t, x: [x[1], -2 * zeta * omega * x[1] - omega * omega * x[0]]


def van_der_pol(mu):
    return lambda t, x: [x[1], mu * (1 - x[0] * x[0]) * x[1] - x[0]]


def duffing(delta, alpha, beta, gamma, omega):
    return lambda t, x: [
        x[1],
        -delta * x[1] - alpha * x[0] - beta * x[0] ** 3 + gamma * math.cos(omega * t),
    ]


def main():
    # Damped linear oscillator, zeta = 0.05, omega = 1, from (1, 0).
    t = grid(0.0, 100.0, 0.2)
    write("damped.csv", t, integrate(linear(0.05, 1.0), [1.0, 0.0], t, 0.01))

    # Van der Pol, mu = 2, from (0.1, 0): grows onto the limit cycle (amplitude 2.02,
    # period 7.63).
    t = grid(0.0, 200.0, 0.2)
    write("vdp.csv", t, integrate(van_der_pol(2.0), [0.1, 0.0], t, 0.01))

    # The same trajectory sampled non-uniformly: steps uniform in [0.05, 0.35], seed 6.
    rng = random.Random(6)
    t = [0.0]
    while t[-1] < 200.0:
        t.append(t[-1] + rng.uniform(0.05, 0.35))
    write("vdp_nonuniform.csv", t, integrate(van_der_pol(2.0), [0.1, 0.0], t, 0.01))

    # Forced Duffing in its period-2 window: delta = 0.3, alpha = -1, beta = 1,
    # gamma = 0.28, omega = 1.2, from (1, 0); only forcing periods 300..360 are written
    # (the stroboscopic map has settled by period ~100), 24 samples per forcing period.
    tf = 2 * math.pi / 1.2
    t = [300 * tf + i * tf / 24 for i in range(60 * 24 + 1)]
    y = integrate(duffing(0.3, -1.0, 1.0, 0.28, 1.2), [1.0, 0.0], [0.0] + t, tf / 200)[1:]
    write("duffing_p2.csv", t, y)

    # Two tones with an irrational frequency ratio: sin t + 0.7 sin(sqrt(2) t).
    t = grid(0.0, 1000.0, 0.4)
    write("two_tone.csv", t, [math.sin(s) + 0.7 * math.sin(math.sqrt(2) * s) for s in t])

    # Negatively damped linear oscillator, zeta = -0.02, omega = 1, from (0.01, 0).
    t = grid(0.0, 200.0, 0.2)
    write("growing.csv", t, integrate(linear(-0.02, 1.0), [0.01, 0.0], t, 0.01))


if __name__ == "__main__":
    main()
