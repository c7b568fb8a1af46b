"""Smoke tests of docs/validation.py's functions (the report generator); writes no files."""

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parent.parent / 'docs' / 'validation.py'


@pytest.fixture(scope='module')
def val():
    spec = importlib.util.spec_from_file_location('validation_script', SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_verdict_inside_close_outside_and_directional(val):
    assert val.verdict(0.67, (0.64, 0.70)) == (pytest.approx(1.0), 'agrees (inside the range)')
    k, text = val.verdict(0.72, (0.64, 0.70))
    assert k == pytest.approx(0.72 / 0.70) and text.startswith('close')
    k, text = val.verdict(1.1, (8.0, 8.0))
    assert k == pytest.approx(1.1 / 8.0) and text.startswith('disagrees')
    assert val.verdict(1.07, (0.0, 1.0), directional=True)[1].startswith('disagrees')
    assert val.verdict(1.2, (1.0, math.inf), directional=True) == (
        pytest.approx(1.2), 'agrees (inside the range)')
    assert val.verdict(None, (1.0, 2.0)) == (None, 'not reached')


def test_time_helpers(val):
    t = np.linspace(0.0, 1.0, 101)
    x = 1.0 - np.exp(-5.0 * t)
    assert val.first_reach(t, x, 0.5) == pytest.approx(math.log(2.0) / 5.0, abs=0.01)
    assert val.first_reach(t, x, 2.0) is None
    assert val.settle_time(t, x, 1.0) == pytest.approx(-math.log(0.02) / 5.0, abs=0.01)
    tau = np.linspace(0.0, 20.0, 2001)
    assert val.oscillation_count(tau, 0.1 * np.sin(5.0 * tau)) >= 10
    assert val.oscillation_count(tau, 1.0 - np.exp(-tau)) == 0


def test_metrics_of_the_wind_tunnel_case(val):
    r = val.run('wt', val.params_of('wind_tunnel_solid'), True, duration_tau=12.0)
    assert r.ok
    m = val.metrics(r)
    # D0 = 2 s: the steady drag coefficient on nominal area is R^2 (C_D = 1 on the mouth).
    assert m['CD0'] == pytest.approx(m['steady_R'] ** 2, rel=1e-3)
    assert m['n_fill'] == pytest.approx(m['fill_tau'] / 2.0)
    assert m['Dp_D0'] == pytest.approx(m['steady_R'])
    assert m['Cx'] > 1.0 and m['t95_tau'] < m['fill_tau']
    shape = val.shape_of_fig5(r, m)
    assert shape['flat_start'] and shape['overshoot'] > 0.0


def test_a_model_error_is_kept_not_raised(val):
    # The wind-tunnel canopy starting at rest from a 2 cm mouth overshoots R_c = 1.
    p = val.params_of('wind_tunnel_solid', initial_speed_ratio=0.0, initial_radius=0.02)
    r = val.run('at rest', p, True, duration_tau=3.0)
    assert not r.ok and 'ModelDomainError' in r.error


def test_ribbon_failure_is_written_into_the_report(val):
    text = val.render_ribbon({'ribbon_free': {'error': 'ModelDomainError: X'},
                              'ribbon_infinite_mass': {'error': 'ModelDomainError: Y'}})
    assert 'Not reproduced' in text and 'ModelDomainError: X' in text


def test_largest_disagreements_one_per_quantity(val):
    rows = [{'quantity': q, 'case': c, 'ratio': k, 'verdict': v, 'group': g, 'reference': ''}
            for q, c, k, v, g in (('n', 'a', 0.1, 'disagrees', 'n'),
                                  ('n', 'b', 0.2, 'disagrees', 'n'),
                                  ('C_x', 'a', 1.7, 'disagrees', 'C_x'),
                                  ('D', 'a', 1.02, 'close', 'D'),
                                  ('C_D0', 'a', 0.7, 'disagrees', 'C_D0'))]
    rows.append({'quantity': 'C_x', 'case': 'ribbon', 'ratio': 1.9, 'verdict': 'disagrees',
                 'group': 'C_x', 'reference': '~1.05 (unchecked)'})
    worst = val.largest_disagreements(rows)
    assert [(r['quantity'], r['case']) for r in worst] == [('n', 'a'), ('C_x', 'a'),
                                                           ('C_D0', 'a')]
