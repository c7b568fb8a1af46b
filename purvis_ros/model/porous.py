"""Captured air of the porous canopy: Purvis (1981) Eqs. 16-19, 21-29, 34, 37-40.

Everything here is nondimensional in the paper's way (Eq. 7 ff.): lengths over the
constructed radial length s, velocities over the fixed reference speed V, time
tau = V t / s, pressures gauge against freestream static over (1/2) rho V^2 (Eq. 30).
Positive axial direction is the direction of travel; far air is at rest; velocities are
inertial except v_R, which is relative to the skirt.  ``lam`` is the geometric porosity
(open fraction), ``1 - lam`` the solid fraction.

The air momenta are states: p_x = P_x / (pi rho s^3 V) (P_x of Eq. 21) and
p_r = P_r / (pi rho s^3 V), P_r the integral of rho u_r over the captured volume.

Corrections to the printed equations, derived in ``docs/porous-derivation.md``:

* Eq. 18: skirt outflow is ``2 pi rho r_c r_s lam u_R`` (factor 2 lost; Eq. 19 has it).
* Eq. 25: pressure term is ``-(1/2) R_c^2 (Q_i - lam Q_x - (1 - lam) Q_0)``.
* Eq. 27: rederived; with a = v_c - v_i, b = v_c - v_m the quadratic is
  ``6 b^2 + 6 (D - W) b + D (2 D - 3 W) = 0`` with ``D = 2 R_s (Rdot_c + lam v_R) / R_c``.
* Eq. 28: rederived (Reynolds transport of the scalar radial momentum, parabolic radial
  pressure, wall pressure = freestream + ribbon load); see ``momentum_rates``.
* Eq. 29: ``v_R = (3 p_r / (2 R_s R_c^2) - Rdot_c) / lam``.
* Eqs. 38-40: alpha = atan2(v_R, |v_c - v|), saturated at ``ALPHA_STALL``.

No numpy and no ROS: these functions run inside the RK4 right-hand side.
"""

import math
from typing import NamedTuple

#: Angle of attack (rad) beyond which the ribbon normal-force coefficient of Eq. 37 is
#: held at its stall value 2 pi sin(ALPHA_STALL) (about 1.63): thin-airfoil theory means
#: nothing past stall, and a flat plate normal to the flow has C_N near 2.
ALPHA_STALL = math.radians(15.0)

_TWO_PI = 2.0 * math.pi
_QUARTER_PI = 0.25 * math.pi
_REL_TOL = 1e-12


class PorousFlowError(ValueError):
    """The porous captured-air relations have no physical solution for this state.

    Attributes
    ----------
    quantity : str
        Name of the offending quantity (``'discriminant'``, ``'v_c - v_m'``, ``'lam'`` ...).
    value : float
        Its value.
    reason : str
        Which assumption fails.

    """

    def __init__(self, quantity, value, reason):
        """Store the quantity, its value and the reason; build the message."""
        self.quantity = quantity
        self.value = value
        self.reason = reason
        super().__init__(f'{quantity} = {value!r}: {reason}')


class PorousFlow(NamedTuple):
    """Captured-air velocities (nondimensional, over V).

    v_i inlet axial (inertial), v_m mean axial at the canopy (Eq. 16), v_x through the
    canopy pores (inertial), v_R through the skirt pores (relative to the skirt).
    """

    v_i: float
    v_m: float
    v_x: float
    v_R: float


class PorousTerms(NamedTuple):
    """Everything the rigid-body right-hand side needs from the captured air.

    Velocities as in ``PorousFlow``; Q_i, Q_x, Q_0 (Eqs. 30-32) and Q_m (core pressure at
    the skirt-canopy junction, used by Eq. 28); loadings dQ_i, dQ_s (Eqs. 39-40, per unit
    ribbon area) and dQ_c (Eq. 34); momentum rates dp_x (Eq. 25) and dp_r (Eq. 28), per tau.
    """

    v_i: float
    v_m: float
    v_x: float
    v_R: float
    Q_i: float
    Q_x: float
    Q_0: float
    Q_m: float
    dQ_i: float
    dQ_s: float
    dQ_c: float
    dp_x: float
    dp_r: float


def _check_geometry(R_c, lam):
    """Raise PorousFlowError unless 0 < R_c < 1 and 0 < lam <= 1 (finite)."""
    if not 0.0 < R_c < 1.0:
        raise PorousFlowError('R_c', R_c, 'need 0 < R_c < 1 (Eqs. 7, 19 divide by R_c, R_s)')
    if not 0.0 < lam <= 1.0:
        raise PorousFlowError(
            'lam', lam, 'porous relations need 0 < lam <= 1; lam = 0 is the solid canopy '
            '(Eq. 20, Eqs. 33, 35, 36)')


def mass_defect(R_c, Rdot_c, v_c, v_i, v_x, v_R, lam):
    """Residual of the mass balance, Eq. 19 (zero when mass is conserved).

    ``(2 - 3 R_c + lam R_c) Rdot_c - (1 - lam) R_c v_c + R_c v_i - lam R_c v_x
    + 2 R_s lam v_R``; Eq. 18 as printed lost the factor 2 on the skirt term.  With lam = 0
    it is the residual of Eq. 20 with ``2 - 3 R_c``.
    """
    R_s = 1.0 - R_c
    return ((2.0 - 3.0 * R_c + lam * R_c) * Rdot_c - (1.0 - lam) * R_c * v_c + R_c * v_i
            - lam * R_c * v_x + 2.0 * R_s * lam * v_R)


def profile_mean(a, b):
    """Mean of v_c - v over the skirt for the Bernoulli profile of Eq. 26.

    With a = v_c - v_i, b = v_c - v_m and (v_c - v)^2 linear in the axial coordinate,
    the mean is ``(2/3) (a^2 + a b + b^2) / (a + b)`` (0 when a = b = 0).  Meaningful only
    for a b >= 0.
    """
    s = a + b
    if s == 0.0:
        return 0.0
    return (2.0 / 3.0) * (a * a + a * b + b * b) / s


def axial_momentum(R_c, v_c, v_i, v_m):
    """Nondimensional air axial momentum p_x from the inlet and junction speeds, Eq. 26.

    ``p_x = R_s R_c^2 [v_c - (2/3) (a^2 + a b + b^2) / (a + b)]``, a = v_c - v_i,
    b = v_c - v_m; printed Eq. 26 is right under p_x = P_x / (pi rho s^3 V).
    """
    return (1.0 - R_c) * R_c * R_c * (v_c - profile_mean(v_c - v_i, v_c - v_m))


def radial_momentum(R_c, Rdot_c, v_R, lam):
    """Nondimensional air radial momentum p_r from Eq. 17 (inverse of corrected Eq. 29).

    ``p_r = (2/3) R_s R_c^2 (Rdot_c + lam v_R)``.
    """
    return (2.0 / 3.0) * (1.0 - R_c) * R_c * R_c * (Rdot_c + lam * v_R)


def relative_axial_speeds(D, W, strict=True):
    """Solve Eqs. 19 + 26 (rederived Eq. 27) for a = v_c - v_i and b = v_c - v_m.

    Inputs: ``D = a - b = 2 R_s (Rdot_c + lam v_R) / R_c`` (Eq. 19 with Eq. 16) and
    ``W = v_c - p_x / (R_s R_c^2)`` (Eq. 27f).  Eq. 26 becomes
    ``6 b^2 + 6 (D - W) b + D (2 D - 3 W) = 0``, discriminant/36 = ``(W^2 - D^2/3)/4``.
    Physical root: ``b = (W - D + sgn(W) sqrt(W^2 - D^2/3)) / 2`` (gives a = b = W at D = 0),
    evaluated in cancellation-free form.  With ``strict`` the Bernoulli profile must keep
    one sign (a b >= 0, i.e. |D| <= 1.5 |W|); otherwise only a real root is required.

    Returns (a, b).  Raises PorousFlowError('discriminant', ...) when there is no real root
    (|D| > sqrt(3) |W|) and PorousFlowError('v_c - v_i' or 'v_c - v_m', ...) when strict
    and the root gives relative speeds of opposite sign.
    """
    disc = W * W - D * D / 3.0
    if disc < 0.0:
        if disc < -_REL_TOL * (W * W + D * D):
            raise PorousFlowError(
                'discriminant', disc, f'Eq. 27 has no real root (D = {D!r}, W = {W!r}: '
                '|D| > sqrt(3) |W|)')
        disc = 0.0
    sq = math.sqrt(disc)
    sgn = 1.0 if W >= 0.0 else -1.0
    t = W - D
    if t * sgn >= 0.0:
        b = 0.5 * (t + sgn * sq)
    else:
        b = (D * (2.0 * D - 3.0 * W) / 3.0) / (t - sgn * sq)
    t = W + D
    if t * sgn >= 0.0:
        a = 0.5 * (t + sgn * sq)
    else:
        a = (D * (2.0 * D + 3.0 * W) / 3.0) / (t - sgn * sq)
    if strict:
        tol = _REL_TOL * (abs(W) + abs(D))
        if b * sgn < -tol:
            raise PorousFlowError(
                'v_c - v_m', b, f'sqrt-profile of Eq. 26 needs v_c - v_i, v_c - v_m of one '
                f'sign (v_c - v_i = {a!r}; |D| > 1.5 |W|)')
        if a * sgn < -tol:
            raise PorousFlowError(
                'v_c - v_i', a, f'sqrt-profile of Eq. 26 needs v_c - v_i, v_c - v_m of one '
                f'sign (v_c - v_m = {b!r}; |D| > 1.5 |W|)')
    return a, b


def linear_relative_speeds(D, W):
    """Return (a, b) = (v_c - v_i, v_c - v_m) for the continuity profile (linear in xi).

    Eq. 17 with incompressibility gives du/dxi = 2 (Rdot_c + lam v_R) / r_c, a constant:
    the axial velocity is linear along the skirt, its mean (a + b) / 2 = W, and Eq. 19
    gives a - b = D. So a = W + D / 2, b = W - D / 2 for every state (no quadratic).
    """
    return W + 0.5 * D, W - 0.5 * D


def fluid_velocities(R_c, Rdot_c, v_c, p_x, p_r, lam, strict=True):
    """Captured-air velocities from the states, Eqs. 29 (corrected), 27 (rederived), 16.

    ``v_R = (3 p_r / (2 R_s R_c^2) - Rdot_c) / lam``; (a, b) from
    ``relative_axial_speeds``; ``v_i = v_c - a``, ``v_m = v_c - b``;
    ``v_x = v_c + Rdot_c - (b + Rdot_c) / lam`` (Eq. 16 solved for v_x).
    Returns PorousFlow(v_i, v_m, v_x, v_R).
    """
    _check_geometry(R_c, lam)
    R_s = 1.0 - R_c
    vol = R_s * R_c * R_c
    U = 1.5 * p_r / vol
    v_R = (U - Rdot_c) / lam
    a, b = relative_axial_speeds(2.0 * R_s * U / R_c, v_c - p_x / vol, strict)
    return PorousFlow(v_c - a, v_c - b, v_c + Rdot_c - (b + Rdot_c) / lam, v_R)


def pressure_functions(Rdot_c, v_c, v_i, v_m, v_x):
    """Pressure functions Q_i, Q_x, Q_0 (Eqs. 30-32) and the junction core pressure Q_m.

    ``Q_i = v_c^2 - (v_c - v_i)^2``; ``Q_x = (v_c + Rdot_c)^2 - (v_c + Rdot_c - v_x)^2``;
    ``Q_0 = (v_c + Rdot_c)^2``; ``Q_m = v_c^2 - (v_c - v_m)^2`` (end value of the linear
    axial pressure of Eq. 26, not in the paper; used by Eq. 28).
    """
    vc = v_c + Rdot_c
    Q_0 = vc * vc
    c = vc - v_x
    a = v_c - v_i
    b = v_c - v_m
    return v_c * v_c - a * a, Q_0 - c * c, Q_0, v_c * v_c - b * b


def normal_force_coefficient(v_R, w, alpha_max=ALPHA_STALL):
    """Ribbon normal-force coefficient, Eqs. 37-38 with a finite angle of attack.

    ``alpha = atan2(v_R, |w|)`` with w = v_c - v the axial relative speed (Eq. 38 printed
    ``tan alpha = v_R / (v_c - v)``, whose sign flips with w and is singular at w = 0);
    outward flow (v_R > 0) gives alpha > 0 and an outward load either way the air moves
    axially.  ``C_N = 2 pi sin(clamp(alpha, -alpha_max, alpha_max))`` (Eq. 37, saturated).
    """
    alpha = math.atan2(v_R, abs(w))
    if alpha > alpha_max:
        alpha = alpha_max
    elif alpha < -alpha_max:
        alpha = -alpha_max
    return _TWO_PI * math.sin(alpha)


def skirt_loading(v_R, w, alpha_max=ALPHA_STALL):
    """Porous-skirt loading per unit ribbon area, Eqs. 39-40: ``q_rel C_N``.

    ``q_rel = w^2 + v_R^2`` (relative dynamic pressure over (1/2) rho V^2), w = v_c - v.
    """
    return (w * w + v_R * v_R) * normal_force_coefficient(v_R, w, alpha_max)


def loadings(Rdot_c, v_c, v_i, v_m, v_R, alpha_max=ALPHA_STALL):
    """Porous loadings (dQ_i, dQ_s, dQ_c) for Eqs. 10 and 14.

    dQ_i (Eq. 39) at the inlet with v = v_i; dQ_s (Eq. 40) at the junction with v = v_m;
    both in the skirt frame v_c of Eqs. 26 and 38.  dQ_c = (pi/4) Q_0 (Eq. 34),
    Q_0 = (v_c + Rdot_c)^2.  All per unit ribbon (solid) area; Eqs. 10, 14 apply 1 - lam.
    """
    vc = v_c + Rdot_c
    return (skirt_loading(v_R, v_c - v_i, alpha_max), skirt_loading(v_R, v_c - v_m, alpha_max),
            _QUARTER_PI * vc * vc)


def porous_terms(R_c, Rdot_c, v_c, p_x, p_r, lam, alpha_max=ALPHA_STALL, strict=True,
                 profile='bernoulli'):
    """All captured-air terms for one right-hand-side evaluation (hot path).

    Velocities: ``fluid_velocities``.  Pressures: ``pressure_functions``.  Loadings:
    ``loadings``.  Rates (tau-derivatives):

    Eq. 25 (pressure term halved for this scaling)::

        dp_x = R_c^2 v_i (v_c - v_i) - lam R_c^2 v_x (v_c + Rdot_c - v_x)
               - 2 lam v_R p_x / R_c - (1/2) R_c^2 (Q_i - lam Q_x - (1 - lam) Q_0)

    Eq. 28 (rederived)::

        dp_r = p_r [(2 R_s - R_c) Rdot_c - lam R_s v_R] / (R_s R_c)
               + (1/3) R_c R_s [Q_i + Q_m - (1 - lam) (dQ_i + dQ_s)]

    Returns PorousTerms.  Raises PorousFlowError as ``fluid_velocities``.
    """
    _check_geometry(R_c, lam)
    R_s = 1.0 - R_c
    R_c2 = R_c * R_c
    vol = R_s * R_c2
    U = 1.5 * p_r / vol
    v_R = (U - Rdot_c) / lam
    if profile == 'linear':
        a, b = linear_relative_speeds(2.0 * R_s * U / R_c, v_c - p_x / vol)
    else:
        a, b = relative_axial_speeds(2.0 * R_s * U / R_c, v_c - p_x / vol, strict)
    vc = v_c + Rdot_c
    c = (b + Rdot_c) / lam
    v_i = v_c - a
    v_m = v_c - b
    v_x = vc - c
    Q_0 = vc * vc
    Q_i = v_c * v_c - a * a
    Q_x = Q_0 - c * c
    Q_m = v_c * v_c - b * b
    dQ_i = skirt_loading(v_R, a, alpha_max)
    dQ_s = skirt_loading(v_R, b, alpha_max)
    solid = 1.0 - lam
    dp_x = (R_c2 * (v_i * a - lam * v_x * c) - 2.0 * lam * v_R * p_x / R_c
            - 0.5 * R_c2 * (Q_i - lam * Q_x - solid * Q_0))
    dp_r = (p_r * ((2.0 * R_s - R_c) * Rdot_c - lam * R_s * v_R) / (R_s * R_c)
            + (R_c * R_s / 3.0) * (Q_i + Q_m - solid * (dQ_i + dQ_s)))
    return PorousTerms(v_i, v_m, v_x, v_R, Q_i, Q_x, Q_0, Q_m, dQ_i, dQ_s, _QUARTER_PI * Q_0,
                       dp_x, dp_r)


def momentum_rates(R_c, Rdot_c, v_c, p_x, p_r, lam, alpha_max=ALPHA_STALL, strict=True):
    """Return (dp_x/dtau, dp_r/dtau), Eqs. 25 and 28 as corrected (see ``porous_terms``)."""
    t = porous_terms(R_c, Rdot_c, v_c, p_x, p_r, lam, alpha_max, strict)
    return t.dp_x, t.dp_r


def initial_momenta(R_c, Rdot_c, v_c, v_air, lam, v_R=0.0, strict=True):
    """Consistent initial (p_x, p_r) for an air column whose canopy-end speed is ``v_air``.

    Sets v_m = v_air and the skirt flux v_R; v_i follows from Eq. 19 (v_i = v_m - D),
    p_x from Eq. 26 and p_r from Eq. 17 (corrected Eq. 29).  With Rdot_c = v_R = 0 the air
    moves uniformly at v_air; the paper's "no initial relative motion" case is
    v_air = v_c, giving ``p_x = R_s R_c^2 v_c`` and ``p_r = 0``.  Raises PorousFlowError if
    the state is outside the sqrt-profile domain (strict) and round-trips through
    ``fluid_velocities`` otherwise.
    """
    _check_geometry(R_c, lam)
    R_s = 1.0 - R_c
    b = v_c - v_air
    D = 2.0 * R_s * (Rdot_c + lam * v_R) / R_c
    a = b + D
    if strict and a * b < 0.0:
        raise PorousFlowError('v_c - v_i', a, f'sqrt-profile of Eq. 26 needs v_c - v_i and '
                              f'v_c - v_m (= {b!r}) of one sign')
    p_x = R_s * R_c * R_c * (v_c - profile_mean(a, b))
    return p_x, radial_momentum(R_c, Rdot_c, v_R, lam)


def steady_ratio(lam):
    """Steady-state ratio r = D / (v_c - v_m) (Rdot_c = 0, dp_x/dtau = 0), any lam in (0, 1].

    The real root of ``r^3 + 3 k r + 6 k = 0``, k = (1 - lam) / lam (Cardano; one real
    root since k >= 0; r <= 0, r < -1 iff lam < 3/4).
    """
    k = (1.0 - lam) / lam
    h = math.sqrt(9.0 * k * k + k ** 3)
    return _cbrt(h - 3.0 * k) - _cbrt(h + 3.0 * k)


def _cbrt(x):
    """Real cube root."""
    return math.copysign(abs(x) ** (1.0 / 3.0), x)


class SteadyState(NamedTuple):
    """Steady captured-air state (Rdot_c = 0, dp_x = dp_r = 0) from ``steady_state``."""

    v_i: float
    v_m: float
    v_x: float
    v_R: float
    p_x: float
    p_r: float
    dQ_i: float
    dQ_s: float
    dQ_c: float
    ratio: float
    admissible: bool


def steady_state(R_c, lam, v_c, alpha_max=ALPHA_STALL):
    """Steady state of the captured air for fixed R_c, lam, v_c (outward-skirt-flow branch).

    With Rdot_c = 0: b = v_c - v_m = lam c (Eq. 16), D = r b (r = ``steady_ratio(lam)``),
    v_R = g b with g = r R_c / (2 R_s lam), a = (1 + r) b; dp_r = 0 gives
    ``b^2 F = 2 v_c^2`` with
    ``F = 2 lam^2 g^2 + (1 + r)^2 + 1 + (1 - lam) [((1 + r)^2 + g^2) C_N(alpha_i)
    + (1 + g^2) C_N(alpha_s)]``, alpha_i = atan2(|g|, |1 + r|), alpha_s = atan2(|g|, 1).
    The branch with v_R > 0 (b < 0 since r < 0) is returned: only it loads the skirt
    outward against the line tension in Eq. 10.  ``admissible`` is False when a b < 0
    (lam < 3/4), where the sqrt profile of Eq. 26 does not exist: that steady state is then
    only a formal solution (reached with ``strict=False``).  Scales linearly with v_c.
    """
    _check_geometry(R_c, lam)
    R_s = 1.0 - R_c
    r = steady_ratio(lam)
    g = r * R_c / (2.0 * R_s * lam)
    ag = abs(g)
    one_r = 1.0 + r
    F = (2.0 * lam * lam * g * g + one_r * one_r + 1.0 + (1.0 - lam) * (
        (one_r * one_r + g * g) * normal_force_coefficient(ag, one_r, alpha_max)
        + (1.0 + g * g) * normal_force_coefficient(ag, 1.0, alpha_max)))
    b = -abs(v_c) * math.sqrt(2.0 / F)
    a = one_r * b
    v_R = g * b
    p_x = R_s * R_c * R_c * (v_c - profile_mean(a, b))
    dQ_i, dQ_s, dQ_c = loadings(0.0, v_c, v_c - a, v_c - b, v_R, alpha_max)
    return SteadyState(v_c - a, v_c - b, v_c - b / lam, v_R, p_x,
                       radial_momentum(R_c, 0.0, v_R, lam), dQ_i, dQ_s, dQ_c, r, a * b >= 0.0)
