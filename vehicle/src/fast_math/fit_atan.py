#!/usr/bin/env python3
"""Coefficients of the arc tangent polynomial in ``mod.rs`` (``ATAN_P``).

atan t = t + t·s·P(s) with s = t², |t| ≤ tan(π/8). P(s) = (atan(√s)/√s − 1)/s
= Σ_{k≥1} (−1)^k s^(k−1)/(2k+1) is interpolated at N Chebyshev nodes of [0, tan²(π/8)] in
60-digit decimal arithmetic, converted to powers of s and rounded to double. The script prints,
for each N, the largest relative error of t + t·s·P(s) with the rounded coefficients (exact
arithmetic otherwise) on 2001 points of the interval, in units of 2^-52, and the coefficients
for the N used (11).

Usage: ``python3 vehicle/src/fast_math/fit_atan.py`` (standard library only).
"""

from decimal import Decimal, getcontext
from math import comb

getcontext().prec = 60
EPS = Decimal(2) ** -52
N_USED = 11


def p_series(s: Decimal) -> Decimal:
    """P(s) from its power series (|s| ≤ 0.18, so 80 terms are far more than enough)."""
    total, power = Decimal(0), Decimal(1)
    for k in range(1, 80):
        total += power / (2 * k + 1) * (-1 if k % 2 else 1)
        power *= s
    return total


def pi() -> Decimal:
    """π by Machin's formula."""

    def arctan_inv(n: int) -> Decimal:
        x2, term, total, k = Decimal(n * n), 1 / Decimal(n), Decimal(0), 0
        while abs(term) > Decimal(10) ** -62:
            total += term / (2 * k + 1) * (-1 if k % 2 else 1)
            term /= x2
            k += 1
        return total

    return 4 * (4 * arctan_inv(5) - arctan_inv(239))


def cos(x: Decimal) -> Decimal:
    total, term, k = Decimal(0), Decimal(1), 0
    while abs(term) > Decimal(10) ** -62:
        total += term
        k += 2
        term = -term * x * x / ((k - 1) * k)
    return total


def fit(n: int, hi: Decimal) -> list[Decimal]:
    """Chebyshev interpolant of P on [0, hi] at n nodes, as power-series coefficients in s."""
    half = hi / 2
    nodes = [cos(pi() * (2 * j + 1) / (2 * n)) for j in range(n)]
    values = [p_series(half + half * u) for u in nodes]
    cheb = [
        sum(values[j] * cos(pi() * k * (2 * j + 1) / (2 * n)) for j in range(n)) * 2 / n
        for k in range(n)
    ]
    cheb[0] /= 2
    # Chebyshev polynomials T_k(u) as power series in u.
    t_polys = [[Decimal(1)], [Decimal(0), Decimal(1)]]
    while len(t_polys) < n:
        nxt = [Decimal(0)] + [2 * c for c in t_polys[-1]]
        for i, c in enumerate(t_polys[-2]):
            nxt[i] -= c
        t_polys.append(nxt)
    in_u = [Decimal(0)] * n
    for k in range(n):
        for i, c in enumerate(t_polys[k]):
            in_u[i] += cheb[k] * c
    # u = s/half − 1.
    in_s = [Decimal(0)] * n
    for i, c in enumerate(in_u):
        for j in range(i + 1):
            in_s[j] += c * comb(i, j) * (1 / half) ** j * (-1) ** (i - j)
    return in_s


def main() -> None:
    tan_pi_8 = Decimal(2).sqrt() - 1
    hi = tan_pi_8 * tan_pi_8
    for n in range(9, 14):
        coeffs = [Decimal(float(c)) for c in fit(n, hi)]
        worst = Decimal(0)
        for i in range(1, 2001):
            s = hi * i / 2000
            approx = sum(c * s**k for k, c in enumerate(coeffs))
            exact = p_series(s)
            worst = max(worst, abs(s * (approx - exact)) / (1 + s * exact))
        print(f"N = {n}: largest relative error {float(worst / EPS):.3f} × 2^-52")
        if n == N_USED:
            print("\n".join(f"    {float(c)!r}," for c in coeffs))


if __name__ == "__main__":
    main()
