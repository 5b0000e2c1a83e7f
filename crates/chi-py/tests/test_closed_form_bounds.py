"""The closed forms' error bounds against the exact solid angles (mpmath, 50 digits, from the
same f64 inputs): chains passing from 1e-13 to 1 away from a singularity, at coordinates
from 1 to 1e6. For every χ the error chi reports must hold: |χ − exact| ≤ error. (Before,
chi claimed 8ε·2π per simplex pair whatever the distance, and was 10⁴ times off 1e-8 from
a ring vertex.) Also prints how pessimistic the bound is (the largest and median ratio of
bound to true error), to reproduce the README's statement: ``pytest -s`` shows it.

The references are independent of chi's formulas: in D = 2 the angle subtended by each
chain segment, atan2 of the exactly computed cross and dot products; in D = 3 the
Biot–Savart line integral of each ring segment's field along each chain segment, integrated
by mpmath's tanh-sinh quadrature split at the closest approach."""

import math
import random

import numpy as np
import pytest

import chi_plan

mpmath = pytest.importorskip("mpmath")
mp = mpmath.mp
mp.dps = 50


def exact_winding(point, chain):
    """Σ over segments of the signed angle they subtend at `point`, / 2π."""
    px, py = (mp.mpf(v) for v in point)
    total = mp.mpf(0)
    for (ax, ay), (bx, by) in zip(chain, chain[1:]):
        ux, uy = mp.mpf(ax) - px, mp.mpf(ay) - py
        vx, vy = mp.mpf(bx) - px, mp.mpf(by) - py
        total += mp.atan2(ux * vy - uy * vx, ux * vx + uy * vy)
    return total / (2 * mp.pi)


def segment_field(x, b0, b1):
    """The Biot–Savart field at x of a unit current from b0 to b1 (μ₀ = 1)."""
    r0 = [x[k] - b0[k] for k in range(3)]
    r1 = [x[k] - b1[k] for k in range(3)]
    n0 = mp.sqrt(sum(v * v for v in r0))
    n1 = mp.sqrt(sum(v * v for v in r1))
    cross = [r0[1] * r1[2] - r0[2] * r1[1], r0[2] * r1[0] - r0[0] * r1[2], r0[0] * r1[1] - r0[1] * r1[0]]
    dot = sum(r0[k] * r1[k] for k in range(3))
    f = (n0 + n1) / (n0 * n1 * (n0 * n1 + dot)) / (4 * mp.pi)
    return [c * f for c in cross]


def closest_parameter(a, d, b, e):
    """The parameter t ∈ [0, 1] on a + t·d of the closest approach to the segment b + s·e."""
    dd = sum(x * x for x in d)
    ee = sum(x * x for x in e)
    de = sum(d[k] * e[k] for k in range(3))
    r = [a[k] - b[k] for k in range(3)]
    dr = sum(d[k] * r[k] for k in range(3))
    er = sum(e[k] * r[k] for k in range(3))
    den = dd * ee - de * de
    t = (de * er - ee * dr) / den if den != 0 else mp.mpf(0)
    t = min(max(t, mp.mpf(0)), mp.mpf(1))
    # Re-clamp: the best s for that t, then the best t for that s.
    s = min(max((de * t + er) / ee, mp.mpf(0)), mp.mpf(1))
    return min(max((de * s - dr) / dd, mp.mpf(0)), mp.mpf(1))


def exact_linking_integral(ring, chain):
    """∫ along the open chain of the field of a unit current around the closed ring."""
    ring = [[mp.mpf(v) for v in p] for p in ring]
    chain = [[mp.mpf(v) for v in p] for p in chain]
    total = mp.mpf(0)
    for a0, a1 in zip(chain, chain[1:]):
        d = [a1[k] - a0[k] for k in range(3)]
        for i in range(len(ring)):
            b0, b1 = ring[i], ring[(i + 1) % len(ring)]

            def f(t):
                x = [a0[k] + t * d[k] for k in range(3)]
                B = segment_field(x, b0, b1)
                return sum(B[k] * d[k] for k in range(3))

            # Split at the closest approach to the ring segment and to its ends.
            cuts = {mp.mpf(0), mp.mpf(1)}
            dd = sum(v * v for v in d)
            for b in (b0, b1):
                t = sum((b[k] - a0[k]) * d[k] for k in range(3)) / dd
                if 0 < t < 1:
                    cuts.add(t)
            t = closest_parameter(a0, d, b0, [b1[k] - b0[k] for k in range(3)])
            if 0 < t < 1:
                cuts.add(t)
            total += mp.quad(f, sorted(cuts))
    return total


def report(name, ratios):
    ratios = sorted(r for r in ratios if r != math.inf)
    if ratios:
        print(f"\n{name}: {len(ratios)} values, bound / true error: median {ratios[len(ratios) // 2]:.3g}, smallest {ratios[0]:.3g}")


def test_d2_winding_bounds_hold_near_the_point():
    rng = random.Random(20261215)
    ratios = []
    for _ in range(200):
        scale = 10 ** rng.uniform(0, 6)
        gap = 10 ** rng.uniform(-13, 0)
        p = [scale * rng.uniform(-1, 1), scale * rng.uniform(-1, 1)]
        # A chain of 2–5 segments, one passing `gap` from p.
        t = rng.uniform(0, 2 * math.pi)
        nx, ny = math.cos(t), math.sin(t)
        near = [p[0] + gap * nx, p[1] + gap * ny]
        a = [near[0] - ny * rng.uniform(0.1, 3), near[1] + nx * rng.uniform(0.1, 3)]
        b = [near[0] + ny * rng.uniform(0.1, 3), near[1] - nx * rng.uniform(0.1, 3)]
        chain = [a, b] + [[b[0] + rng.uniform(-3, 3), b[1] + rng.uniform(-3, 3)] for _ in range(rng.randint(0, 3))]
        try:
            v, e = chi_plan.chi([p], [chain], with_error=True)
        except chi_plan.ChiError as err:
            assert "touches singularity" in str(err)
            continue
        exact = exact_winding(p, chain)
        true = abs(mp.mpf(float(v[0, 0])) - exact)
        assert true <= e[0, 0], (p, chain, float(v[0, 0]), float(exact), float(e[0, 0]))
        ratios.append(float(e[0, 0] / true) if true > 0 else math.inf)
    report("D = 2", ratios)


def test_d3_linking_bounds_hold_near_the_ring():
    rng = random.Random(20261216)
    ratios = []
    for _ in range(30):
        scale = 10 ** rng.uniform(0, 4)
        gap = 10 ** rng.uniform(-10, 0)
        c = [scale * rng.uniform(-1, 1) for _ in range(3)]
        n = rng.choice([6, 12, 32])
        ring = [[c[0] + math.cos(2 * math.pi * k / n), c[1] + math.sin(2 * math.pi * k / n), c[2]] for k in range(n)]
        # A segment passing `gap` from a ring vertex (or an edge midpoint), across the
        # ring's plane, then a segment away.
        k = rng.randrange(n)
        q = ring[k] if rng.random() < 0.5 else [(ring[k][j] + ring[(k + 1) % n][j]) / 2 for j in range(3)]
        out = [(q[0] - c[0]), (q[1] - c[1])]
        norm = math.hypot(*out)
        near = [q[0] + gap * out[0] / norm, q[1] + gap * out[1] / norm, q[2]]
        h = rng.uniform(0.2, 1.0)
        chain = [[near[0], near[1], near[2] - h], [near[0], near[1], near[2] + h], [c[0], c[1], c[2] + h]]
        try:
            v, e = chi_plan.chi([ring], [chain], with_error=True)
        except chi_plan.ChiError as err:
            assert "touches singularity" in str(err)
            continue
        exact = exact_linking_integral(ring, chain)
        got = float(v[0, 0])
        true = abs(mp.mpf(got) - exact)
        assert true <= e[0, 0], (gap, scale, got, float(exact), float(e[0, 0]))
        ratios.append(float(e[0, 0] / true) if true > 0 else math.inf)
    report("D = 3", ratios)
