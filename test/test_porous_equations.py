"""Porous captured-air relations (purvis_ros.model.porous) against their derivation.

See docs/porous-derivation.md for the equations and the corrections to the paper.
"""

import math

import pytest

from purvis_ros.model import porous as P


def _states():
    """Admissible sweep: a, b of one sign, several geometries, porosities, speeds."""
    for R_c in (0.05, 0.3, 0.5, 0.7, 0.95):
        for lam in (0.05, 0.25, 0.6, 1.0):
            for v_c in (0.3, 1.0, 2.5):
                for b in (0.0, 0.02, 0.4, 1.1, -0.3):
                    for D in (0.0, 0.3 * b, -0.6 * b, -0.99 * b, 2.0 * b, 10.0 * b):
                        for Rdot in (0.0, 0.2, -0.1):
                            yield R_c, lam, v_c, b, D, Rdot


def _state_momenta(R_c, lam, v_c, b, D, Rdot):
    """Build (p_x, p_r, v_R) with v_c - v_m = b and a - b = D."""
    R_s = 1.0 - R_c
    v_R = (D * R_c / (2.0 * R_s) - Rdot) / lam
    p_x, p_r = P.initial_momenta(R_c, Rdot, v_c, v_c - b, lam, v_R)
    return p_x, p_r, v_R


def test_eq19_and_eq26_hold_to_rounding_over_sweep():
    n = 0
    for R_c, lam, v_c, b, D, Rdot in _states():
        p_x, p_r, v_R = _state_momenta(R_c, lam, v_c, b, D, Rdot)
        f = P.fluid_velocities(R_c, Rdot, v_c, p_x, p_r, lam)
        scale = 1.0 + abs(v_c) + abs(Rdot) + abs(D) + abs(b) + abs(lam * v_R)
        assert abs(P.mass_defect(R_c, Rdot, v_c, f.v_i, f.v_x, f.v_R, lam)) < 1e-12 * scale
        assert abs(P.axial_momentum(R_c, v_c, f.v_i, f.v_m) - p_x) < 1e-12 * scale
        # Eq. 16 and Eq. 29 are satisfied too.
        assert abs((1 - lam) * (v_c + Rdot) + lam * f.v_x - f.v_m) < 1e-12 * scale
        assert abs(P.radial_momentum(R_c, Rdot, f.v_R, lam) - p_r) < 1e-12 * scale
        # The root is the one we built the state from (round trip).
        assert abs(f.v_m - (v_c - b)) < 1e-12 * scale
        assert abs(f.v_R - v_R) < 1e-10 * scale / lam
        n += 1
    assert n > 1000


def test_eq26_closed_form_matches_quadrature_of_bernoulli_profile():
    R_c, v_c = 0.4, 1.3
    for a, b in ((0.7, 0.2), (0.1, 0.9), (-0.5, -0.05), (0.3, 0.3)):
        R_s = 1.0 - R_c
        n = 20000
        h = R_s / n
        # (v_c - v)^2 linear from b^2 at the junction to a^2 at the inlet (midpoint rule).
        w = [math.copysign(math.sqrt(b * b + (a * a - b * b) * (k + 0.5) / n), a + b)
             for k in range(n)]
        p_quad = R_c * R_c * sum((v_c - wk) * h for wk in w)
        assert P.axial_momentum(R_c, v_c, v_c - a, v_c - b) == pytest.approx(p_quad, rel=1e-7)


def test_root_is_uniform_velocity_when_D_is_zero():
    for W in (1.7, 0.3, 1e-9, -0.8):
        a, b = P.relative_axial_speeds(0.0, W)
        assert a == pytest.approx(W, rel=1e-15)
        assert b == pytest.approx(W, rel=1e-15)
    assert P.relative_axial_speeds(0.0, 0.0) == (0.0, 0.0)


def test_root_is_continuous_to_the_edge_of_the_domain():
    W = 0.9
    a, b = P.relative_axial_speeds(1.5 * W, W)
    assert b == pytest.approx(0.0, abs=1e-15)
    assert a == pytest.approx(1.5 * W, rel=1e-14)
    a, b = P.relative_axial_speeds(-1.5 * W, W)
    assert a == pytest.approx(0.0, abs=1e-15)
    assert b == pytest.approx(1.5 * W, rel=1e-14)


def test_no_real_root_raises_typed_error_not_nan():
    W = 0.5
    with pytest.raises(P.PorousFlowError) as err:
        P.relative_axial_speeds(2.0 * W, W, strict=False)
    assert err.value.quantity == 'discriminant'
    assert err.value.value == pytest.approx(W * W - 4.0 * W * W / 3.0)
    assert isinstance(err.value, ValueError)
    # Through the state interface: D = 2 R_s U / R_c far above sqrt(3) |W|.
    R_c, lam, v_c = 0.5, 0.25, 1.0
    p_x = (1 - R_c) * R_c ** 2 * (v_c - 0.1)
    p_r = P.radial_momentum(R_c, 0.5, 0.0, lam)
    with pytest.raises(P.PorousFlowError):
        P.porous_terms(R_c, 0.5, v_c, p_x, p_r, lam)


def test_mixed_sign_profile_raises_when_strict_only():
    W = 1.0
    for D in (1.6, -1.6, 1.7):
        with pytest.raises(P.PorousFlowError) as err:
            P.relative_axial_speeds(D, W)
        assert err.value.quantity in ('v_c - v_m', 'v_c - v_i')
        assert err.value.value * W < 0.0
        a, b = P.relative_axial_speeds(D, W, strict=False)
        assert a - b == pytest.approx(D)
        assert P.profile_mean(a, b) == pytest.approx(W)


def test_bad_geometry_and_solid_canopy_are_refused():
    for R_c, lam in ((0.0, 0.2), (1.0, 0.2), (0.5, 0.0), (0.5, -0.1), (0.5, 1.2),
                     (float('nan'), 0.2), (0.5, float('nan'))):
        with pytest.raises(P.PorousFlowError):
            P.fluid_velocities(R_c, 0.0, 1.0, 0.1, 0.0, lam)


def test_lam_to_zero_mass_balance_is_eq20():
    R_c, Rdot, v_c, v_i = 0.4, 0.3, 1.2, 0.7
    eq20 = (2.0 - 3.0 * R_c) * Rdot - R_c * v_c + R_c * v_i
    assert P.mass_defect(R_c, Rdot, v_c, v_i, 123.0, 456.0, 0.0) == pytest.approx(eq20)


def test_lam_to_zero_solid_consistent_state_gives_solid_velocities():
    # v_m = v_c + Rdot (solid canopy, Eq. 16) and v_R = 0; R_c > 2/3 keeps a b >= 0.
    R_c, Rdot, v_c = 0.8, 0.05, 1.0
    a_solid = (2.0 - 3.0 * R_c) * Rdot / R_c          # Eq. 20: v_c - v_i
    for lam in (0.3, 1e-3, 1e-8):
        p_x, p_r = P.initial_momenta(R_c, Rdot, v_c, v_c + Rdot, lam)
        t = P.porous_terms(R_c, Rdot, v_c, p_x, p_r, lam)
        assert t.v_i == pytest.approx(v_c - a_solid, rel=1e-12)
        assert t.v_m == pytest.approx(v_c + Rdot, rel=1e-12)
        # v_x = v_c + Rdot - (b + Rdot) / lam: rounding in b is amplified by 1/lam.
        assert lam * (t.v_x - (v_c + Rdot)) == pytest.approx(0.0, abs=1e-14)
        assert t.v_R == pytest.approx(0.0, abs=1e-9)
        assert t.Q_i == pytest.approx(v_c ** 2 - a_solid ** 2, rel=1e-12)
        assert t.Q_0 == pytest.approx((v_c + Rdot) ** 2)
        # Discontinuous: canopy load pi/4 of Eq. 33; skirt load 0 instead of Eqs. 35, 36.
        assert t.dQ_c == pytest.approx(math.pi / 4 * (v_c + Rdot) ** 2)
        assert t.dQ_i == pytest.approx(0.0, abs=1e-8)
        assert abs((t.Q_i - Rdot ** 2) - t.dQ_i) > 0.5


def test_lam_to_zero_pore_momentum_term_is_singular():
    # A pore flux b + Rdot = eps gives dp_x ~ (1/2) R_c^2 eps^2 / lam as lam -> 0.
    R_c, v_c, eps = 0.8, 1.0, 0.01
    out = []
    for lam in (1e-3, 1e-5, 1e-7):
        p_x, p_r = P.initial_momenta(R_c, 0.0, v_c, v_c - eps, lam)
        out.append(P.momentum_rates(R_c, 0.0, v_c, p_x, p_r, lam)[0] * lam)
    assert out[-1] == pytest.approx(0.5 * R_c ** 2 * eps ** 2, rel=1e-3)


def test_steady_ratio_solves_cubic_and_crosses_minus_one_at_three_quarters():
    for lam in (0.05, 0.25, 0.5, 0.75, 0.9, 1.0):
        k = (1 - lam) / lam
        r = P.steady_ratio(lam)
        assert r ** 3 + 3 * k * r + 6 * k == pytest.approx(0.0, abs=1e-12 * (1 + k))
    assert P.steady_ratio(0.75) == pytest.approx(-1.0, rel=1e-12)
    assert P.steady_ratio(0.25) < -1.0 < P.steady_ratio(0.9) < 0.0


@pytest.mark.parametrize('lam', [0.74, 0.8, 0.9, 0.99])
@pytest.mark.parametrize('R_c', [0.3, 0.6, 0.85])
def test_steady_state_is_a_rest_point(R_c, lam):
    v_c = 1.7
    s = P.steady_state(R_c, lam, v_c)
    assert s.admissible == (lam > 0.75)
    t = P.porous_terms(R_c, 0.0, v_c, s.p_x, s.p_r, lam, strict=False)
    assert abs(t.dp_x) < 1e-12 and abs(t.dp_r) < 1e-12
    assert t.v_R == pytest.approx(s.v_R, rel=1e-12) and s.v_R > 0.0
    assert t.v_m == pytest.approx(s.v_m, rel=1e-12)
    assert t.dQ_i == pytest.approx(s.dQ_i, rel=1e-12) and s.dQ_i > 0.0
    # Linear in v_c.
    s2 = P.steady_state(R_c, lam, 2 * v_c)
    assert s2.v_R == pytest.approx(2 * s.v_R) and s2.v_i == pytest.approx(2 * s.v_i)


def test_low_porosity_steady_state_is_outside_the_profile_domain():
    for lam in (0.1, 0.25, 0.6):
        s = P.steady_state(0.6, lam, 1.0)
        assert not s.admissible
        assert (1.0 - s.v_i) * (1.0 - s.v_m) < 0.0
    # lam = 0.6: the physical root is the mixed-sign steady flow, refused when strict.
    s = P.steady_state(0.6, 0.6, 1.0)
    with pytest.raises(P.PorousFlowError):
        P.fluid_velocities(0.6, 0.0, 1.0, s.p_x, s.p_r, 0.6)
    # lam = 0.25: the steady flow sits on the other root; the physical root at the same
    # momenta is an admissible flow that is not a rest point.
    s = P.steady_state(0.6, 0.25, 1.0)
    t = P.porous_terms(0.6, 0.0, 1.0, s.p_x, s.p_r, 0.25)
    assert abs(t.v_m - s.v_m) > 0.1 and abs(t.dp_x) + abs(t.dp_r) > 1e-3


def test_alpha_sign_and_stall_clamp():
    cn_max = 2 * math.pi * math.sin(P.ALPHA_STALL)
    small = 2 * math.pi * math.sin(math.atan(0.05))
    assert P.normal_force_coefficient(0.05, 1.0) == pytest.approx(small)
    assert P.normal_force_coefficient(0.05, -1.0) == pytest.approx(small)  # outward both ways
    assert P.normal_force_coefficient(-0.05, 1.0) == pytest.approx(-small)
    assert P.normal_force_coefficient(1.0, 1.0) == pytest.approx(cn_max)
    assert P.normal_force_coefficient(-1.0, -0.2) == pytest.approx(-cn_max)
    assert P.normal_force_coefficient(0.3, 0.0) == pytest.approx(cn_max)   # tan alpha singular
    assert P.normal_force_coefficient(0.0, 0.0) == 0.0
    # Continuous through v_c - v = 0.
    for w in (1e-9, -1e-9):
        assert P.skirt_loading(0.3, w) == pytest.approx(0.09 * cn_max, rel=1e-12)
    assert P.normal_force_coefficient(1.0, 1.0, alpha_max=math.pi / 2) == pytest.approx(
        2 * math.pi * math.sin(math.pi / 4))


def test_initial_momenta_no_relative_motion_and_round_trip():
    R_c, lam, v_c = 0.1, 0.25, 1.0
    p_x, p_r = P.initial_momenta(R_c, 0.0, v_c, v_c, lam)
    assert p_x == pytest.approx((1 - R_c) * R_c ** 2 * v_c) and p_r == 0.0
    f = P.fluid_velocities(R_c, 0.0, v_c, p_x, p_r, lam)
    assert f == pytest.approx((v_c, v_c, v_c, 0.0), abs=1e-15)
    t = P.porous_terms(R_c, 0.0, v_c, p_x, p_r, lam)
    assert t.dp_x == pytest.approx(0.0, abs=1e-15)
    # Stagnation pressure inside, freestream outside: the air is pushed outward.
    assert t.dp_r == pytest.approx((2.0 / 3.0) * R_c * (1 - R_c) * v_c ** 2)
    # Air at rest, canopy moving: uniform v = 0.
    p_x, p_r = P.initial_momenta(R_c, 0.0, v_c, 0.0, lam)
    assert P.fluid_velocities(R_c, 0.0, v_c, p_x, p_r, lam) == pytest.approx(
        (0.0, 0.0, v_c - v_c / lam, 0.0))


def test_momentum_rates_match_porous_terms_and_are_finite():
    for R_c, lam, v_c, b, D, Rdot in _states():
        p_x, p_r, _ = _state_momenta(R_c, lam, v_c, b, D, Rdot)
        t = P.porous_terms(R_c, Rdot, v_c, p_x, p_r, lam)
        assert all(math.isfinite(x) for x in t)
        assert P.momentum_rates(R_c, Rdot, v_c, p_x, p_r, lam) == (t.dp_x, t.dp_r)
        f = P.fluid_velocities(R_c, Rdot, v_c, p_x, p_r, lam)
        assert tuple(f) == tuple(t[:4])
        assert P.pressure_functions(Rdot, v_c, f.v_i, f.v_m, f.v_x) == pytest.approx(
            (t.Q_i, t.Q_x, t.Q_0, t.Q_m))
        assert P.loadings(Rdot, v_c, f.v_i, f.v_m, f.v_R) == pytest.approx(
            (t.dQ_i, t.dQ_s, t.dQ_c))
