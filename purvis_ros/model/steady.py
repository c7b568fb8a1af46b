"""Analytic steady states of the solid-canopy model (derived in docs/model.md, section 5).

With R_c' = R_c'' = 0 and v_c = v_B = v, Eq. 20 gives v_i = v_c, so Eqs. 30-36 give
dQ_i = dQ_s = dQ_c = v^2. Eq. 10 then reads sigma sin Psi = R_c (1 - R_c) v^2 and Eq. 14
reads mu sigma cos Psi = mu R_c^2 v^2 - G. With Eqs. 11-13 this leaves one equation in R_c.
"""

import math
from typing import NamedTuple

from scipy.optimize import brentq


class Steady(NamedTuple):
    """A steady state, nondimensional: radius, separation, line length, tension, speed."""

    R_c: float
    X: float
    length: float
    sigma: float
    v: float


def steady_state(g, v=1.0):
    """Return the steady inflated state at constant speed ``v`` (infinite forebody mass).

    Solves kappa (S_LL / L0 - 1) = S_LL (1 - R_c) v^2 with X = (R_c^2 v^2 - G/mu) /
    ((1 - R_c) v^2) and S_LL = sqrt(X^2 + R_c^2) for R_c in (0, 1).
    """
    v2 = v * v
    w = g.G / g.mu

    def separation(R):
        return (R * R * v2 - w) / ((1.0 - R) * v2)

    def residual(R):
        X = separation(R)
        length = math.hypot(X, R)
        return g.kappa * (length / g.L0 - 1.0) - length * (1.0 - R) * v2

    R_lo = math.sqrt(max(w, 0.0) / v2) * (1.0 + 1e-12) + 1e-12
    R = brentq(residual, R_lo, 1.0 - 1e-12, xtol=1e-15, rtol=1e-15)
    X = separation(R)
    length = math.hypot(X, R)
    return Steady(R, X, length, length * (1.0 - R) * v2, v)


def terminal_state(g):
    """Return the steady descent of a free forebody: drag equals the weight of the system.

    Eqs. 14 and 15 with all rates zero give mu R_c^2 v^2 = (1 + eta_L + eta_B) G; the radius
    then follows from :func:`steady_state` at that speed (fixed point, weakly coupled).
    """
    if not g.G > 0.0:
        raise ValueError('a terminal state needs gravity along the path (G > 0)')
    weight = (1.0 + g.eta_L + g.eta_B) * g.G / g.mu
    v = 1.0
    for _ in range(100):
        R = steady_state(g, v).R_c
        v_new = math.sqrt(weight) / R
        if abs(v_new - v) < 1e-14 * v_new:
            break
        v = v_new
    return steady_state(g, v_new)
