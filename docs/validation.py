"""Regenerate the validation report: every figure and number of docs/validation.md.

Run ``make validation`` (or ``python docs/validation.py``) from the repository root. The
script simulates the shipped configs (``config/*.yaml``), writes the figures
``docs/validation/*.png``, all numbers to ``docs/validation/numbers.json`` and the whole
of ``docs/validation.md`` from the template at the end of this file: edit the script, not
the generated page.

Conventions (stated in the report): tau = V t / s and R = r_c / s, with V the forebody speed
at line stretch and s the constructed radial length. For the flat circular and flat ribbon
canopies shipped, the nominal diameter is the constructed diameter, D0 = 2 s, and the nominal
area S0 = pi D0^2 / 4, so R = r_c / s is also the inflated-to-nominal diameter ratio
2 r_c / D0.

A :class:`~purvis_ros.model.stepper.ModelDomainError` in any run is caught, recorded and
written into the report; the figures of a failed run are not drawn (and stale copies are
removed), so the page never shows a picture the current model did not produce.
"""

import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from purvis_ros.config import load  # noqa: E402
from purvis_ros.model.parameters import groups  # noqa: E402
from purvis_ros.model.simulate import simulate  # noqa: E402
from purvis_ros.model.steady import steady_state  # noqa: E402
from purvis_ros.model.stepper import ModelDomainError  # noqa: E402

CONFIG = ROOT / 'config'
OUT = ROOT / 'docs' / 'validation'
REPORT = ROOT / 'docs' / 'validation.md'

#: Design-manual values (Knacke, Table 5-1, as transcribed in READING-NOTES.md).
KNACKE_FLAT = {'CD0': (0.75, 0.80), 'Dp_D0': (0.64, 0.70), 'Cx': (1.7, 1.7), 'n': (8.0, 8.0)}
#: Ribbon opening-force coefficient often quoted; not checked against the table.
RIBBON_CX = (1.05, 1.05)
#: Paper, Fig. 5: the damped oscillation has died out for tau between 3.5 and 4.0.
PAPER_FILL_TAU = (3.5, 4.0)
#: Paper, Fig. 5: predicted steady diameter about 10 % larger than the experiment.
PAPER_DIAMETER_EXCESS = 1.10

RADIUS_FACTORS = (0.5, 0.75, 1.0, 1.5, 2.0, 3.0)
SPEED_RATIOS = (0.0, 0.25, 0.5, 0.8, 1.0, 1.2)
#: Sweep cases: (label, config, infinite mass).
SWEEP_CASES = (
    ('wind tunnel, infinite mass', 'wind_tunnel_solid', True),
    ('full scale, infinite mass', 'full_scale_solid', True),
    ('full scale, free forebody', 'full_scale_solid', False),
)
#: Fraction of the run at its end over which a porous run's "steady" values are averaged.
TAIL = 0.25
MAX_PNG_BYTES = 150_000


# ---------------------------------------------------------------------------- running


def params_of(name, **changes):
    """Return the Parameters of ``config/<name>.yaml`` with fields replaced by ``changes``."""
    params, _ = load(CONFIG / f'{name}.yaml')
    return dataclasses.replace(params, **changes)


@dataclasses.dataclass
class Run:
    """One simulation: its parameters, mode, result (or None) and error text (or None)."""

    label: str
    params: object
    infinite_mass: bool
    result: object = None
    error: str = None

    @property
    def ok(self):
        """Whether the run finished without a model error."""
        return self.result is not None


def run(label, params, infinite_mass, duration_tau=None):
    """Simulate ``params``; a ModelDomainError is caught and kept in ``Run.error``."""
    duration = None
    if duration_tau is not None:
        duration = duration_tau * params.radial_length / params.forebody_speed
    try:
        result = simulate(params, duration, infinite_mass=infinite_mass)
    except ModelDomainError as exc:
        return Run(label, params, infinite_mass, error=f'ModelDomainError: {exc}')
    return Run(label, params, infinite_mass, result=result)


# ---------------------------------------------------------------------------- metrics


def time_scale(p):
    """Return s / V [s], the unit of tau."""
    return p.radial_length / p.forebody_speed


def first_reach(t, x, level):
    """Return the first time [s] at which ``x`` reaches ``level``, else None."""
    hit = np.nonzero(x >= level)[0]
    return float(t[hit[0]]) if hit.size else None


def settle_time(t, x, target, band=0.02):
    """Return the time [s] after which ``x`` stays within ``band`` of ``target``, or None."""
    outside = np.nonzero(np.abs(x - target) > band * target)[0]
    if outside.size == 0:
        return float(t[0])
    if outside[-1] < x.size - 1:
        return float(t[outside[-1] + 1])
    return None


def tail_mean(x):
    """Return the mean of the last :data:`TAIL` of ``x``."""
    k = int(len(x) * (1.0 - TAIL))
    return float(np.mean(x[k:]))


def infinite_mass_steady_tension(p):
    """Return the analytic steady tension [N] at constant speed V (solid canopy)."""
    force = 0.5 * p.air_density * p.forebody_speed ** 2 * math.pi * p.radial_length ** 2
    return steady_state(groups(p)).sigma * force


def tau_or_none(x, ts):
    """Return ``x / ts`` or None."""
    return None if x is None else x / ts


def metrics(r):
    """Return the figures of a finished run as a dict (SI and nondimensional).

    Steady values: the analytic steady state of the summary for a solid canopy; for a
    porous one (no analytic steady state in ``steady.py``) the mean over the last quarter
    of the run. ``Cx`` is peak over steady tension (meaningful at infinite mass);
    ``X1`` is peak tension over the infinite-mass steady tension at V (finite mass).
    """
    p, res = r.params, r.result
    t, rad, T = res['time_s'], res['canopy_radius_m'], res['line_tension_N']
    ts, s, V = time_scale(p), p.radial_length, p.forebody_speed
    D0 = 2.0 * s
    q, S0 = 0.5 * p.air_density * V * V, math.pi * D0 * D0 / 4.0
    porous = p.porosity > 0.0
    if porous:
        r_ss, T_ss, fill_summary = tail_mean(rad), tail_mean(T), None
        settle = settle_time(t, rad, r_ss)
    else:
        summ = res.summary()
        r_ss, T_ss = summ.steady_radius_m, summ.steady_tension_N
        fill_summary, settle = summ.fill_time_s, summ.settling_time_s
    fill = fill_summary if not porous else first_reach(t, rad, r_ss)
    t95 = first_reach(t, rad, 0.95 * r_ss)
    k = int(np.argmax(T))
    R_ss, R_s = r_ss / s, 1.0 - r_ss / s
    drag_ss = tail_mean(res['drag_N']) if porous else float(res['drag_N'][-1])
    if not r.infinite_mass:   # steady drag at the final (terminal) speed
        q = 0.5 * p.air_density * float(res['forebody_speed_mps'][-1]) ** 2
    out = {
        'label': r.label, 'infinite_mass': r.infinite_mass, 'V_mps': V, 's_m': s, 'D0_m': D0,
        'tau_unit_s': ts, 'R0': p.initial_radius / s, 'steady_radius_m': r_ss,
        'steady_R': R_ss, 'Dp_D0': 2.0 * r_ss / D0,
        # hemisphere of the cylinder's cloth area pi r_c (r_c + 2 r_s): the paper's remark
        'Dh_D0': math.sqrt(R_ss * (R_ss + 2.0 * R_s) / 2.0),
        'max_R': float(rad.max()) / s, 'min_R': float(rad.min()) / s,
        'overshoot': float(rad.max()) / r_ss - 1.0,
        'fill_s': fill, 'fill_tau': tau_or_none(fill, ts),
        't95_s': t95, 't95_tau': tau_or_none(t95, ts),
        'settle_s': settle, 'settle_tau': tau_or_none(settle, ts),
        'n_fill': None if fill is None else fill * V / D0,
        'n_95': None if t95 is None else t95 * V / D0,
        'peak_tension_N': float(T[k]), 'peak_tau': float(t[k]) / ts,
        'steady_tension_N': T_ss,
        'Cx': float(T[k]) / T_ss if r.infinite_mass else None,
        'steady_drag_N': drag_ss, 'CD0': drag_ss / (q * S0),
    }
    out['X1'] = None if porous else float(T[k]) / infinite_mass_steady_tension(p)
    out['terminal_speed_mps'] = float(res['forebody_speed_mps'][-1])
    return out


def shape_of_fig5(r, m):
    """Return the shape figures of the Fig. 5 run: flat start, rise, overshoot, oscillation.

    ``t10``/``t90``: tau at 10 % and 90 % of the rise from R0 to the steady radius. The start
    is flat when the mean dR/dtau over the first quarter of tau_90 is below a quarter of the
    steepest dR/dtau. ``peaks``: the local maxima of R more than 1e-4 above the steady radius,
    in tau and R.
    """
    res, ts, s = r.result, m['tau_unit_s'], m['s_m']
    tau, R = res['time_s'] / ts, res['canopy_radius_m'] / s
    R0, Rss = m['R0'], m['steady_R']
    t10 = first_reach(tau, R, R0 + 0.1 * (Rss - R0))
    t90 = first_reach(tau, R, R0 + 0.9 * (Rss - R0))
    # maxima at least 1e-4 Rss above steady: below that are the integrator's
    # tolerance-level wiggles in the settled tail, not the oscillation
    inner = (R[1:-1] > R[:-2]) & (R[1:-1] >= R[2:]) & (R[1:-1] > Rss * (1.0 + 1e-4))
    idx = np.nonzero(inner)[0] + 1
    peaks = [(float(tau[i]), float(R[i])) for i in idx]
    amplitudes = [p_R - Rss for _, p_R in peaks]
    damped = len(amplitudes) >= 2 and all(b < a for a, b in zip(amplitudes, amplitudes[1:]))
    slope = np.gradient(R, tau)
    early = (float(np.interp(t90 / 4, tau, R)) - R0) / (t90 / 4) if t90 else None
    return {'t10': t10, 't90': t90, 'early_slope': early,
            'flat_start': early is not None and early < 0.25 * float(slope.max()),
            'max_slope': float(slope.max()), 'max_slope_tau': float(tau[int(np.argmax(slope))]),
            'peaks': peaks[:6], 'damped': damped, 'overshoot': m['overshoot']}


def compare_fig6(base, longer):
    """Return the Fig. 6 comparison figures (line length doubled) of two metric dicts."""
    return {'fill_ratio': ratio(longer['t95_tau'], base['t95_tau']),
            'steady_R_ratio': longer['steady_R'] / base['steady_R']}


def drop_after_max(r):
    """Return (max R - lowest R after it) / steady R of a finished run."""
    tau, R = tau_R(r)
    k = int(np.argmax(R))
    return float(R[k] - R[k:].min()) / (r.result.summary().steady_radius_m
                                         / r.params.radial_length)


def compare_fig7(moving, at_rest, r_moving, r_rest):
    """Return the Fig. 7 comparison figures (canopy and air starting at rest)."""
    return {'deinflation_rel': 1.0 - at_rest['min_R'] / at_rest['R0'],
            'fill_ratio': ratio(at_rest['t95_tau'], moving['t95_tau']),
            'max_R_ratio': at_rest['max_R'] / moving['max_R'],
            'drop_after_max': drop_after_max(r_rest),
            'drop_after_max_moving': drop_after_max(r_moving)}


def oscillation_count(tau, x, after=1.0, prominence=0.01):
    """Return the number of local maxima of ``x`` after ``tau`` = ``after``.

    Only maxima standing out by ``prominence`` (in units of x) count: a high-frequency
    oscillation such as the paper's Fig. 11 gives many, a smooth history none or one.
    """
    from scipy.signal import find_peaks
    keep = tau > after
    peaks, _ = find_peaks(x[keep], prominence=prominence)
    return int(peaks.size)


def ratio(a, b):
    """Return a / b, or None if either is None."""
    return None if a is None or b is None else a / b


def verdict(value, ref, close=0.10, directional=False):
    """Return (ratio, verdict text) of ``value`` against the range ``ref`` = (lo, hi).

    The ratio is over the mid-range when inside a finite range, else over the nearest
    finite bound. ``directional`` ranges state a direction ("larger", "faster"): there is no
    "close", only agrees or disagrees.
    """
    if value is None:
        return None, 'not reached'
    lo, hi = ref
    finite = [b for b in ref if math.isfinite(b) and b != 0.0]
    if lo <= value <= hi:
        mid = 0.5 * (lo + hi) if len(finite) == 2 else finite[0]
        return value / mid, 'agrees (inside the range)'
    bound = lo if value < lo else hi
    k = value / bound
    if directional:
        return k, 'disagrees (opposite direction)'
    if abs(k - 1.0) <= close:
        return k, 'close (within 10 % of the range)'
    return k, f'disagrees (x{k:.2f} of the nearest bound)'


# ---------------------------------------------------------------------------- figures


def pyplot():
    """Return matplotlib.pyplot on the Agg backend."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    plt.rcParams.update({'font.size': 9, 'axes.grid': True, 'grid.alpha': 0.3})
    return plt


def save(fig, name):
    """Save ``fig`` as docs/validation/<name> and check its size; return the file name."""
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / name
    fig.savefig(path, dpi=100, bbox_inches='tight')
    fig.clf()
    size = path.stat().st_size
    if size > MAX_PNG_BYTES:
        raise RuntimeError(f'{path} is {size} bytes, over {MAX_PNG_BYTES}')
    return name


def tau_R(r):
    """Return (tau, R) arrays of a finished run."""
    p, res = r.params, r.result
    return res['time_s'] / time_scale(p), res['canopy_radius_m'] / p.radial_length


def fig5(r, m, shape):
    """Plot Fig. 5: R against tau, wind-tunnel solid canopy at infinite mass."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    tau, R = tau_R(r)
    ax.axvspan(*PAPER_FILL_TAU, color='C2', alpha=0.15,
               label=r'paper: oscillation died out, $\tau$ = 3.5-4.0')
    ax.axhspan(*KNACKE_FLAT['Dp_D0'], color='C1', alpha=0.15,
               label=r'design manual $D_p/D_0$ = 0.64-0.70 (flat circular)')
    ax.plot(tau, R, color='C0', lw=1.8, label='model $R = r_c/s = D_p/D_0$')
    ax.axhline(m['steady_R'], color='0.4', ls='--', lw=1,
               label=f"model steady $R$ = {m['steady_R']:.3f}")
    ax.axhline(m['steady_R'] / PAPER_DIAMETER_EXCESS, color='C3', ls='-.', lw=1,
               label=f"experiment implied by the paper (model / 1.1) = "
                     f"{m['steady_R'] / PAPER_DIAMETER_EXCESS:.3f}")
    ax.axhline(m['Dh_D0'], color='C4', ls=':', lw=1.2,
               label=f"hemisphere of equal cloth area: {m['Dh_D0']:.3f}")
    for key, mark, text in (('fill_tau', 'o', 'fill (summary)'), ('t95_tau', 's', '95 %'),
                            ('settle_tau', 'D', 'settled (2 %)')):
        x = m[key]
        if x is not None:
            ax.plot([x], [np.interp(x, tau, R)], mark, color='k', ms=5, mfc='none',
                    label=f'{text}: $\\tau$ = {x:.2f}')
    ax.set_xlim(0, 10)
    ax.set_ylim(0, max(1.0, float(R.max()) * 1.1))
    ax.set_xlabel(r'nondimensional time $\tau = V t / s$ [-]')
    ax.set_ylabel(r'canopy radius $R = r_c / s$ [-]')
    ax.set_title('Fig. 5 reproduced: wind_tunnel_solid, infinite mass, '
                 f"s = {m['s_m']:g} m, V = {m['V_mps']:g} m/s")
    ax.legend(fontsize=7.5, loc='lower right')
    return save(fig, 'fig5_wind_tunnel.png')


def pair_figure(pairs, name, title, reference_text):
    """Plot R against tau for pairs of runs (one panel per case); return the file name.

    ``pairs`` is a list of (panel title, [(Run, style label), ...]).
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, len(pairs), figsize=(11, 4.2))
    for ax, (panel, runs) in zip(np.atleast_1d(axes), pairs):
        for (r, text), style in zip(runs, ('-', '--')):
            if r.ok:
                tau, R = tau_R(r)
                ax.plot(tau, R, style, lw=1.6, label=text)
            else:
                ax.text(0.5, 0.5, f'{text}: model error\n(see report)', ha='center',
                        transform=ax.transAxes, color='C3')
        ax.set_xlim(0, 12)
        ax.set_ylim(0, 1.0)
        ax.set_xlabel(r'$\tau = V t / s$ [-]')
        ax.set_ylabel(r'$R = r_c / s$ [-]')
        ax.set_title(panel, fontsize=9)
        ax.legend(fontsize=8, loc='lower right')
    fig.suptitle(title + '\n' + reference_text, fontsize=9.5)
    fig.tight_layout()
    return save(fig, name)


def ribbon_figures(r):
    """Plot Figs. 8, 9 and 11 of the ribbon run; return the three file names."""
    plt = pyplot()
    res, p = r.result, r.params
    t = res['time_s']
    names = []
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, res['canopy_radius_m'], label='model $r_c$')
    r_ss = tail_mean(res['canopy_radius_m'])
    ax.axhline(r_ss, color='0.4', ls='--', lw=1,
               label=f'model steady $r_c$ = {r_ss:.2f} m '
                     f'($D_p/D_0$ = {r_ss / p.radial_length:.3f})')
    ax.axhline(p.radial_length, color='0.5', ls=':', lw=1,
               label=f'$s = D_0/2$ = {p.radial_length:g} m')
    ax.set_xlabel('time from line stretch $t$ [s]')
    ax.set_ylabel('canopy radius $r_c$ [m]')
    ax.set_title(f'Fig. 8 reproduced: ribbon_46ft, free forebody, V = {p.forebody_speed:g} m/s, '
                 f'porosity {p.porosity:g}')
    ax.legend(fontsize=8)
    names.append(save(fig, 'fig8_ribbon_radius.png'))
    fig, ax = plt.subplots(figsize=(7, 4))
    decel = -np.gradient(res['forebody_speed_mps'], t) / p.gravity
    ax.plot(t, decel, color='C1', label='model forebody deceleration')
    ax.set_xlabel('time from line stretch $t$ [s]')
    ax.set_ylabel('deceleration $-du_B/dt$ [g]')
    ax.set_title('Fig. 9 reproduced: ribbon_46ft forebody deceleration')
    ax.legend(fontsize=8)
    names.append(save(fig, 'fig9_ribbon_deceleration.png'))
    fig, ax = plt.subplots(figsize=(7, 4))
    ts = time_scale(p)
    ax.plot(t / ts, res['radial_flux_speed_mps'] / p.forebody_speed, color='C2', lw=1,
            label='model $v_R = u_R / V$')
    ax.set_xlabel(r'$\tau = V t / s$ [-]')
    ax.set_ylabel('radial flux velocity $v_R$ [-]')
    ax.set_title('Fig. 11 reproduced: ribbon_46ft radial flux velocity')
    ax.legend(fontsize=8)
    names.append(save(fig, 'fig11_ribbon_vR.png'))
    return names


def sweep_figure(rows, xkey, xlabel, name, title):
    """Plot fill tau, peak tension (normalised) and C_x / X1 against the swept value."""
    plt = pyplot()
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(12, 4))
    a1.axhspan(*PAPER_FILL_TAU, color='0.6', alpha=0.25, label=r'paper, Fig. 5: $\tau$ = 3.5-4.0')
    a3.axhline(KNACKE_FLAT['Cx'][0], color='k', ls='--', lw=1,
               label='design manual $C_x$ = 1.7')
    for k, (label, _, _) in enumerate(SWEEP_CASES):
        pts = [row for row in rows if row['case'] == label]
        base = next((row for row in pts if row['baseline'] and row['ok']), None)
        x = [row[xkey] for row in pts]
        fill = [row['t95_tau'] if row['ok'] else np.nan for row in pts]
        peak = [row['peak_tension_N'] / base['peak_tension_N'] if row['ok'] and base
                else np.nan for row in pts]
        cx = [(row['Cx'] if row['infinite_mass'] else row['X1']) if row['ok'] else np.nan
              for row in pts]
        kw = {'marker': 'os^'[k], 'color': f'C{k}', 'lw': 1.3}
        a1.plot(x, [np.nan if v is None else v for v in fill], label=label, **kw)
        a2.plot(x, peak, label=label, **kw)
        a3.plot(x, cx, label=label + (' ($C_x$)' if pts[0]['infinite_mass'] else ' ($X_1$)'),
                **kw)
        bad = [row[xkey] for row in pts if not row['ok']]
        if bad:
            a2.plot(bad, [1.0] * len(bad), 'x', color=f'C{k}', ms=9,
                    label=f'{label}: model error')
    a1.set_ylabel(r'time to 95 % of steady radius, $\tau$ [-]')
    a2.set_ylabel('peak line tension / shipped-config peak [-]')
    a3.set_ylabel(r'$C_x$ (infinite mass) or $X_1$ (free) [-]')
    a3.set_yscale('log')
    a3.yaxis.set_major_formatter(ScalarFormatter())
    a3.yaxis.set_minor_formatter(NullFormatter())
    a3.set_yticks([0.5, 1.0, 1.7, 3, 5, 10, 20])
    for ax in (a1, a2, a3):
        ax.set_xlabel(xlabel)
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save(fig, name)


def manual_figure(rows):
    """Plot model / reference for the design-manual comparison (log scale), one dot a row."""
    plt = pyplot()
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    fig, ax = plt.subplots(figsize=(8, 0.35 * len(rows) + 1.5))
    y = np.arange(len(rows))[::-1]
    ax.axvspan(0.9, 1.1, color='C2', alpha=0.15, label='within 10 % of the range')
    ax.plot([], [], 'o', color='C0', label='agrees or close')
    ax.plot([], [], 'o', color='C3', label='disagrees')
    ax.axvline(1.0, color='0.4', lw=1)
    for yy, row in zip(y, rows):
        if row['ratio'] is not None:
            bad = row['verdict'].startswith('disagrees')
            ax.plot([row['ratio']], [yy], 'o', color='C3' if bad else 'C0', ms=6)
    ax.set_yticks(y)
    ax.set_yticklabels([f"{row['quantity']} ({row['case']})" for row in rows], fontsize=7.5)
    ax.set_xscale('log')
    ax.set_xlabel('model / reference (nearest bound of a range; mid-range when inside) [-]')
    ax.set_title('Model against the paper (Fig. 5) and the design manual (flat circular)')
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks([0.1, 0.2, 0.5, 1.0, 2.0])
    ax.legend(fontsize=7.5, loc='upper center', bbox_to_anchor=(0.5, -0.1), ncol=3)
    return save(fig, 'conclusion_ratios.png')


def remove_stale(names):
    """Delete figures that the current run could not produce."""
    for name in names:
        (OUT / name).unlink(missing_ok=True)


# ---------------------------------------------------------------------------- sweeps


def sweep(kind):
    """Run the sensitivity sweep ``kind`` ('radius' or 'speed'); return table rows."""
    rows = []
    for label, name, inf in SWEEP_CASES:
        base = params_of(name)
        values = RADIUS_FACTORS if kind == 'radius' else SPEED_RATIOS
        for v in values:
            if kind == 'radius':
                p = dataclasses.replace(base, initial_radius=v * base.initial_radius)
                baseline = v == 1.0
            else:
                p = dataclasses.replace(base, initial_speed_ratio=v)
                baseline = v == base.initial_speed_ratio
            r = run(label, p, inf)
            row = {'case': label, 'config': name, 'infinite_mass': inf, 'factor': v,
                   'speed_ratio': p.initial_speed_ratio, 'R0': p.initial_radius /
                   p.radial_length, 'baseline': baseline, 'ok': r.ok, 'error': r.error}
            if r.ok:
                row.update({k: val for k, val in metrics(r).items() if k != 'label'})
            rows.append(row)
    return rows


# ---------------------------------------------------------------------------- main


def fmt(x, spec='.3g'):
    """Format a number, or a dash for None."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return '-'
    return format(x, spec)


def main():
    """Run everything, write the figures, numbers.json and docs/validation.md."""
    OUT.mkdir(parents=True, exist_ok=True)
    figs, errors, numbers = {}, [], {}

    wt = run('wind_tunnel_solid, infinite mass', params_of('wind_tunnel_solid'), True)
    fs_inf = run('full_scale_solid, infinite mass', params_of('full_scale_solid'), True)
    fs_free = run('full_scale_solid, free forebody', params_of('full_scale_solid'), False)
    for r in (wt, fs_inf, fs_free):
        if not r.ok:
            errors.append((r.label, r.error))
    m_wt = metrics(wt) if wt.ok else None
    m_fs = metrics(fs_inf) if fs_inf.ok else None
    m_ff = metrics(fs_free) if fs_free.ok else None
    numbers['wind_tunnel_solid'] = m_wt
    numbers['full_scale_solid_infinite_mass'] = m_fs
    numbers['full_scale_solid_free'] = m_ff
    if wt.ok:
        numbers['fig5_shape'] = shape_of_fig5(wt, m_wt)
        figs['fig5'] = fig5(wt, m_wt, numbers['fig5_shape'])

    # Fig. 6: line length doubled; Fig. 7: canopy and air starting at rest.
    fig6_runs, fig7_runs = {}, {}
    for key, name, inf, base_run in (('full_scale', 'full_scale_solid', False, fs_free),
                                     ('wind_tunnel', 'wind_tunnel_solid', True, wt)):
        p = params_of(name)
        longer = run(f'{name}, lines x 2', dataclasses.replace(p, line_length=2 *
                                                                 p.line_length), inf)
        at_rest = run(f'{name}, at rest', dataclasses.replace(p, initial_speed_ratio=0.0),
                      inf)
        fig6_runs[key], fig7_runs[key] = (base_run, longer), (base_run, at_rest)
        for r in (longer, at_rest):
            if not r.ok:
                errors.append((r.label, r.error))
    numbers['fig6'], numbers['fig7'] = {}, {}
    for key, (base_run, longer) in fig6_runs.items():
        if base_run.ok and longer.ok:
            mb, ml = metrics(base_run), metrics(longer)
            numbers['fig6'][key] = {'base': mb, 'lines_x2': ml, **compare_fig6(mb, ml)}
    for key, (base_run, at_rest) in fig7_runs.items():
        if base_run.ok and at_rest.ok:
            mb, mr = metrics(base_run), metrics(at_rest)
            comp = compare_fig7(mb, mr, base_run, at_rest)
            numbers['fig7'][key] = {'base': mb, 'at_rest': mr, **comp}
    figs['fig6'] = pair_figure(
        [('full_scale_solid, free forebody (finite mass)',
          [(fig6_runs['full_scale'][0], 'shipped lines, $L_0$ = 1.57'),
           (fig6_runs['full_scale'][1], 'lines doubled, $L_0$ = 3.14')]),
         ('wind_tunnel_solid, infinite mass',
          [(fig6_runs['wind_tunnel'][0], 'shipped lines, $L_0$ = 2'),
           (fig6_runs['wind_tunnel'][1], 'lines doubled, $L_0$ = 4')])],
        'fig6_line_length.png', 'Fig. 6 reproduced: suspension-line length doubled',
        'paper: no significant change in inflation time; larger steady radius')
    figs['fig7'] = pair_figure(
        [('full_scale_solid, free forebody (finite mass)',
          [(fig7_runs['full_scale'][0], 'canopy and air at forebody speed ($v_c$ = 1)'),
           (fig7_runs['full_scale'][1], 'canopy and air at rest ($v_c$ = 0)')]),
         ('wind_tunnel_solid, infinite mass',
          [(fig7_runs['wind_tunnel'][0], 'canopy and air at tunnel speed ($v_c$ = 1)'),
           (fig7_runs['wind_tunnel'][1], 'canopy and air at rest ($v_c$ = 0)')])],
        'fig7_initial_speed.png', 'Fig. 7 reproduced: canopy initial velocity',
        'paper: slight de-inflation, then faster inflation, larger maximum, instability '
        'after the maximum')

    # Figs. 8, 9, 11: the porous ribbon canopy.
    ribbon_names = ['fig8_ribbon_radius.png', 'fig9_ribbon_deceleration.png',
                    'fig11_ribbon_vR.png']
    rb_free = run('ribbon_46ft, free forebody', params_of('ribbon_46ft'), False)
    rb_inf = run('ribbon_46ft, infinite mass', params_of('ribbon_46ft'), True)
    numbers['ribbon_free'] = metrics(rb_free) if rb_free.ok else {'error': rb_free.error}
    numbers['ribbon_infinite_mass'] = metrics(rb_inf) if rb_inf.ok else {'error': rb_inf.error}
    for r in (rb_free, rb_inf):
        if not r.ok:
            errors.append((r.label, r.error))
    if rb_free.ok:
        figs['ribbon'] = ribbon_figures(rb_free)
        res = rb_free.result
        decel = -np.gradient(res['forebody_speed_mps'], res['time_s']) / 9.80665
        numbers['ribbon_free']['peak_deceleration_g'] = float(decel.max())
        vR = res['radial_flux_speed_mps'] / rb_free.params.forebody_speed
        numbers['ribbon_free']['vR_range'] = [float(vR.min()), float(vR.max())]
        numbers['ribbon_free']['vR_oscillations'] = oscillation_count(
            res['time_s'] / time_scale(rb_free.params), vR)
    else:
        remove_stale(ribbon_names)

    # Sensitivity sweeps.
    numbers['sweep_radius'] = sweep('radius')
    numbers['sweep_speed'] = sweep('speed')
    figs['sweep_radius'] = sweep_figure(
        numbers['sweep_radius'], 'factor', 'initial radius / shipped initial radius [-]',
        'sensitivity_initial_radius.png',
        'Sensitivity to the initial radius (wind tunnel R0 = 0.1, full scale R0 = 0.047)')
    figs['sweep_speed'] = sweep_figure(
        numbers['sweep_speed'], 'speed_ratio',
        'initial speed of canopy and air / forebody speed [-]',
        'sensitivity_speed_ratio.png', 'Sensitivity to the initial speed ratio')

    numbers['provenance'] = provenance()
    numbers['conclusion'] = conclusion_rows(numbers)
    figs['conclusion'] = manual_figure([r for r in numbers['conclusion']
                                        if r['ratio'] is not None
                                        and not r['group'].startswith('Fig.')])
    numbers['errors'] = [{'run': a, 'error': b} for a, b in errors]
    numbers['figures'] = figs
    with open(OUT / 'numbers.json', 'w', encoding='utf-8') as stream:
        json.dump(numbers, stream, indent=1, default=float)
    REPORT.write_text(render(numbers), encoding='utf-8')
    print(f'wrote {REPORT.relative_to(ROOT)}, {OUT.relative_to(ROOT)}/numbers.json and '
          f'{sum(1 for _ in OUT.glob("*.png"))} figures')
    for a, b in errors:
        print(f'  model error in {a}: {b}')
    return 0


def conclusion_rows(nb):
    """Return the conclusion table: quantity, case, model, reference, ratio, verdict."""
    rows = []

    def add(quantity, case, value, ref, ref_text, group, directional=False):
        k, v = verdict(value, ref, directional=directional)
        rows.append({'quantity': quantity, 'case': case, 'model': value, 'reference': ref_text,
                     'ratio': k, 'verdict': v, 'group': group})

    for case, m in (('wind tunnel', nb['wind_tunnel_solid']),
                    ('full scale', nb['full_scale_solid_infinite_mass'])):
        if m is None:
            continue
        if case == 'wind tunnel':
            add('settling time tau (2 %)', case, m['settle_tau'], PAPER_FILL_TAU,
                'paper Fig. 5: 3.5-4.0', 'fill tau vs paper')
            add('fill time tau (summary)', case, m['fill_tau'], PAPER_FILL_TAU,
                'paper Fig. 5: 3.5-4.0', 'fill tau vs paper')
            add('steady diameter / manual mid-range 0.67', case,
                m['Dp_D0'] / np.mean(KNACKE_FLAT['Dp_D0']), (1.05, 1.15),
                'paper: about 1.10 (taken as 1.05-1.15)', 'diameter vs paper')
        add('inflated diameter 2 r_c / D0', case, m['Dp_D0'], KNACKE_FLAT['Dp_D0'],
            'manual 0.64-0.70', 'Dp/D0')
        add('hemisphere-equivalent D / D0', case, m['Dh_D0'], KNACKE_FLAT['Dp_D0'],
            'manual 0.64-0.70', 'Dh/D0')
        add('drag coefficient C_D0', case, m['CD0'], KNACKE_FLAT['CD0'],
            'manual 0.75-0.80', 'C_D0')
        add('opening-force coefficient C_x', case, m['Cx'], KNACKE_FLAT['Cx'],
            'manual 1.7', 'C_x')
        add('fill constant n (summary fill)', case, m['n_fill'], KNACKE_FLAT['n'],
            'manual 8', 'n')
        add('fill constant n (95 %)', case, m['n_95'], KNACKE_FLAT['n'], 'manual 8', 'n')
    for key, case in (('full_scale', 'full scale, free'), ('wind_tunnel', 'wind tunnel')):
        f6 = nb['fig6'].get(key)
        if f6:
            add('Fig. 6: fill time ratio, lines x 2 (95 %)', case, f6['fill_ratio'],
                (0.9, 1.1), 'paper: about the same (~1)', 'Fig. 6 fill')
            add('Fig. 6: steady radius ratio, lines x 2', case, f6['steady_R_ratio'],
                (1.0, math.inf), 'paper: larger (> 1)', 'Fig. 6 radius', True)
        f7 = nb['fig7'].get(key)
        if f7:
            add('Fig. 7: min R / R0, at rest', case, 1.0 - f7['deinflation_rel'],
                (0.0, 1.0), 'paper: slight de-inflation (< 1)', 'Fig. 7 de-inflation', True)
            add('Fig. 7: fill time ratio, at rest / moving (95 %)', case, f7['fill_ratio'],
                (0.0, 1.0), 'paper: faster (< 1)', 'Fig. 7 fill', True)
            add('Fig. 7: max radius ratio, at rest / moving', case, f7['max_R_ratio'],
                (1.0, math.inf), 'paper: larger (> 1)', 'Fig. 7 max', True)
            add('Fig. 7: drop after max, at rest / moving', case,
                ratio(f7['drop_after_max'], f7['drop_after_max_moving']), (1.0, math.inf),
                'paper: instability after max (> 1)', 'Fig. 7 instability', True)
    rb = nb['ribbon_infinite_mass']
    if 'error' in rb:
        rows.append({'quantity': 'opening-force coefficient C_x', 'case': 'ribbon',
                     'model': None, 'reference': '~1.05 (unchecked)', 'ratio': None,
                     'verdict': 'not computed: the porous model failed (section 4)',
                     'group': 'ribbon'})
    else:
        rf = nb['ribbon_free']
        if 'vR_oscillations' in rf:
            k = rf['vR_oscillations']
            rows.append({'quantity': 'Fig. 11: v_R maxima after tau 1 (prominence 0.01)',
                         'case': 'ribbon, free', 'model': k,
                         'reference': 'paper: high-frequency oscillation (many)',
                         'ratio': None, 'verdict': 'agrees' if k >= 5 else
                         'disagrees (no high-frequency oscillation)', 'group': 'Fig. 11'})
        add('opening-force coefficient C_x', 'ribbon', rb['Cx'], RIBBON_CX,
            '~1.05 (unchecked)', 'C_x')
        rows.append({'quantity': 'inflated diameter 2 r_c / D0', 'case': 'ribbon',
                     'model': rb['Dp_D0'], 'reference': 'none in the notes', 'ratio': None,
                     'verdict': 'no reference', 'group': 'ribbon Dp'})
    for row in rows:
        if math.isinf(row['ratio'] or 0.0):
            row['ratio'] = None
    return rows


def largest_disagreements(rows, count=3):
    """Return the ``count`` worst rows, one per quantity group, by |log(ratio)|.

    Rows against a reference marked unchecked (the ribbon's C_x) are not ranked.
    """
    worst = {}
    for row in rows:
        if row['ratio'] is None or not row['verdict'].startswith('disagrees') \
                or 'unchecked' in row['reference']:
            continue
        score = abs(math.log(row['ratio']))
        if row['group'] not in worst or score > worst[row['group']][0]:
            worst[row['group']] = (score, row)
    ranked = sorted(worst.values(), key=lambda pair: -pair[0])
    return [row for _, row in ranked[:count]]


# ---------------------------------------------------------------------------- report


def table(head, rows):
    """Return a Markdown table."""
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    lines += ['| ' + ' | '.join(str(c) for c in row) + ' |' for row in rows]
    return '\n'.join(lines)


def metric_table(cases):
    """Return the design-manual table of (name, metrics) pairs."""
    head = ['quantity', 'definition'] + [name for name, _ in cases] + ['design manual']
    spec = (
        ('steady R = D_p / D0', 'steady_R', '2 r_c / D0 = r_c / s', '.3f', '0.64-0.70'),
        ('hemisphere-equivalent D / D0', 'Dh_D0', 'equal cloth area', '.3f', '0.64-0.70'),
        ('C_D0', 'CD0', 'steady drag / (q S0), q at the final speed', '.3f', '0.75-0.80'),
        ('C_x', 'Cx', 'peak / steady tension, infinite mass', '.2f', '1.7 (ribbon ~1.05)'),
        ('X_1', 'X1', 'peak / infinite-mass steady tension at V', '.3f', '-'),
        ('fill time tau (summary)', 'fill_tau', 'first r_c >= steady', '.2f', '-'),
        ('fill time tau (95 %)', 't95_tau', 'first r_c >= 0.95 steady', '.2f', '-'),
        ('settling tau (2 %)', 'settle_tau', 'stays within 2 %', '.2f', 'paper 3.5-4.0'),
        ('n (summary fill)', 'n_fill', 't_f V / D0', '.2f', '8'),
        ('n (95 %)', 'n_95', 't_95 V / D0', '.2f', '8'),
        ('peak tension [N]', 'peak_tension_N', 'all lines', '.4g', '-'),
        ('steady tension [N]', 'steady_tension_N', 'all lines', '.4g', '-'),
        ('steady drag [N]', 'steady_drag_N', 'canopy pressure drag', '.4g', '-'),
    )
    rows = []
    for text, key, definition, f, ref in spec:
        rows.append([text, definition] + [fmt(m.get(key), f) if m else '-' for _, m in cases]
                    + [ref])
    return table(head, rows)


def sweep_table(rows, xkey, xhead):
    """Return the Markdown table of a sensitivity sweep."""
    out = []
    for row in rows:
        if not row['ok']:
            out.append([row['case'], fmt(row[xkey], '.2f'), fmt(row['R0'], '.3f'),
                        'model error (section 7)', '-', '-', '-', '-'])
            continue
        load = row['Cx'] if row['infinite_mass'] else row['X1']
        out.append([row['case'] + (' (shipped)' if row['baseline'] else ''),
                    fmt(row[xkey], '.2f'), fmt(row['R0'], '.3f'), fmt(row['fill_tau'], '.2f'),
                    fmt(row['t95_tau'], '.2f'), fmt(row['settle_tau'], '.2f'),
                    fmt(row['peak_tension_N'], '.4g'),
                    fmt(load, '.3f') + (' (C_x)' if row['infinite_mass'] else ' (X_1)')])
    return table([xhead, 'value', 'R0', 'fill tau (summary)', 'tau 95 %', 'settle tau (2 %)',
                  'peak tension [N]', 'C_x or X_1'], out)


def spread(rows, case, key):
    """Return (min, max) of ``key`` over the finished rows of ``case``."""
    vals = [row[key] for row in rows if row['case'] == case and row['ok']
            and row.get(key) is not None]
    return (min(vals), max(vals)) if vals else (None, None)


def yes(flag):
    """Return 'yes' or 'no'."""
    return 'yes' if flag else 'no'


def provenance():
    """Return the last commit of the model and configs, and their uncommitted files."""
    import subprocess

    def git(*args):
        try:
            return subprocess.run(('git', '-C', str(ROOT)) + args, capture_output=True,
                                  text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return ''
    files = ('purvis_ros/model', 'config')
    dirty = git('status', '--porcelain', '--', *files).splitlines()
    return {'commit': git('log', '-1', '--format=%h', '--', *files) or 'unknown',
            'uncommitted': [line[3:] for line in dirty]}


def render(nb):
    """Return the text of docs/validation.md from the numbers ``nb``."""
    m, sh = nb['wind_tunnel_solid'], nb.get('fig5_shape', {})
    fs, ff = nb['full_scale_solid_infinite_mass'], nb['full_scale_solid_free']
    ranked = largest_disagreements(nb['conclusion'], count=4)
    worst, fourth = ranked[:3], ranked[3:]
    prov = nb['provenance']
    changed = ', '.join(f'`{f}`' for f in prov['uncommitted'])
    parts = [HEADER + f"\nModel and configs as of commit `{prov['commit']}`"
             + (f"; uncommitted changes in {changed} were included." if changed else '.')
             + '\n']
    parts.append(SECTION_CONVENTIONS)
    if m:
        parts.append(SECTION_FIG5.format(
            m=m, fig5_table=fig5_table(m, sh), shape_text=shape_text(sh),
            implied=m['steady_R'] / PAPER_DIAMETER_EXCESS))
    parts.append(render_fig6_7(nb))
    parts.append(render_ribbon(nb))
    cases = [('wind_tunnel_solid (infinite mass)', m), ('full_scale_solid (infinite mass)', fs),
             ('full_scale_solid (free forebody)', ff)]
    rb = nb['ribbon_infinite_mass']
    cases.append(('ribbon_46ft (infinite mass)', None if 'error' in rb else rb))
    parts.append(SECTION_MANUAL.format(
        table=metric_table(cases), X1=fmt(ff and ff['X1'], '.3f'),
        vt=ff['terminal_speed_mps'] if ff else math.nan))
    sr, ss = nb['sweep_radius'], nb['sweep_speed']
    wt_label, fi_label, ff_label = (c[0] for c in SWEEP_CASES)
    parts.append(SECTION_SWEEP.format(
        radius_table=sweep_table(sr, 'factor', 'case'),
        speed_table=sweep_table(ss, 'speed_ratio', 'case'),
        wt_fill=spread(sr, wt_label, 't95_tau'), fi_fill=spread(sr, fi_label, 't95_tau'),
        ff_fill=spread(sr, ff_label, 't95_tau'),
        wt_cx=spread(ss, wt_label, 'Cx'), wt_cx_r=spread(sr, wt_label, 'Cx'),
        fi_cx=spread(ss, fi_label, 'Cx'), ff_x1=spread(ss, ff_label, 'X1'),
        speed_err=', '.join(f"{row['case']} at {row['speed_ratio']:g}" for row in ss
                            if not row['ok']) or 'none',
        f=fmt))
    concl = table(['quantity', 'case', 'model', 'reference', 'ratio', 'verdict'],
                  [[r['quantity'], r['case'], fmt(r['model'], '.3g'), r['reference'],
                    fmt(r['ratio'], '.2f'), r['verdict']] for r in nb['conclusion']])
    worst_text = '\n'.join(
        f"{k + 1}. **{r['quantity']}** ({r['case']}): model {fmt(r['model'], '.3g')} against "
        f"{r['reference']}, ratio {fmt(r['ratio'], '.2f')} (all rows of this quantity: "
        + '; '.join(f"{o['case']} {fmt(o['model'], '.3g')}"
                    + (f" ({o['quantity']})" if o['quantity'] != r['quantity'] else '')
                    for o in nb['conclusion'] if o['group'] == r['group'])
        + f"). {WHY.get(r['group'], '')}"
        for k, r in enumerate(worst))
    parts.append(render_errors(nb))
    if fourth:
        r = fourth[0]
        worst_text += (f"\n\nNext in size: **{r['quantity']}** ({r['case']}), model "
                       f"{fmt(r['model'], '.3g')} against {r['reference']}, ratio "
                       f"{fmt(r['ratio'], '.2f')}. {WHY.get(r['group'], '')}")
    others = sorted({r['quantity'] + f" ({r['case']})" for r in nb['conclusion']
                     if r['verdict'].startswith('disagrees') and r not in ranked})
    parts.append(SECTION_CONCLUSION.format(table=concl, worst=worst_text,
                                           others='; '.join(others) or 'none',
                                           agrees='; '.join(
                                               r['quantity'] + f" ({r['case']})"
                                               for r in nb['conclusion']
                                               if r['verdict'].startswith(('agrees', 'close')))
                                           or 'nothing'))
    return '\n'.join(parts)


def fig5_table(m, sh):
    """Return the Fig. 5 table: each figure of the model beside the paper's statement."""
    peaks = ', '.join(f'tau {a:.2f}: R {b:.3f}' for a, b in sh['peaks'][:4]) or 'none'
    over = sh['overshoot']
    rows = [
        ['fill time, summary (first R = steady)',
         f"tau {fmt(m['fill_tau'], '.2f')} ({fmt(m['fill_s'], '.4f')} s)", 'tau 3.5-4.0',
         verdict(m['fill_tau'], PAPER_FILL_TAU)[1]],
        ['time to 95 % of steady radius', f"tau {fmt(m['t95_tau'], '.2f')}", '-', '-'],
        ['settling time (within 2 %)', f"tau {fmt(m['settle_tau'], '.2f')}",
         'oscillations died out by tau 3.5-4.0', verdict(m['settle_tau'], PAPER_FILL_TAU)[1]],
        ['flat start (mean slope over the first quarter of tau_90 below a quarter of the '
         'steepest)', f"{yes(sh['flat_start'])}: {sh['early_slope']:.3f} over tau "
         f"0-{sh['t90'] / 4:.2f} (tau_10 = {sh['t10']:.2f}, tau_90 = {sh['t90']:.2f})",
         'initially flat', 'agrees' if sh['flat_start'] else 'disagrees'],
        ['steep, almost linear rise', f"steepest dR/dtau = {sh['max_slope']:.3f} at tau "
         f"{sh['max_slope_tau']:.2f}", 'steep, almost linear', '-'],
        ['overshoot', f"{over:.1%} (max R {m['max_R']:.3f})", 'slight over-inflation',
         'agrees' if 0.0 < over <= 0.05 else 'larger than slight' if over > 0.05
         else 'disagrees'],
        ['damped oscillation', f"{yes(sh['damped'])}; maxima above steady: {peaks}",
         'low-amplitude, low-frequency, damped', 'agrees' if sh['damped'] else 'disagrees'],
        ['steady D_p / D0 = R', f"{m['steady_R']:.3f}", 'about 10 % larger than experiment',
         f"{100 * (m['Dp_D0'] / np.mean(KNACKE_FLAT['Dp_D0']) - 1):.0f} % above the "
         "manual's mid-range 0.67"],
        ['against the manual', f"{m['Dp_D0']:.3f}", '0.64-0.70',
         verdict(m['Dp_D0'], KNACKE_FLAT['Dp_D0'])[1]],
        ['hemisphere of equal cloth area', f"{m['Dh_D0']:.3f}", '"much closer to experiment"',
         verdict(m['Dh_D0'], KNACKE_FLAT['Dp_D0'])[1]],
    ]
    return table(['figure', 'model', 'paper', 'verdict'], rows)


def shape_text(sh):
    """Return a sentence on the Fig. 5 shape, from the shape figures."""
    said = []
    said.append('a flat start while the captured air is accelerated' if sh['flat_start']
                else 'no flat start')
    said.append(f"a steep rise (steepest dR/dtau {sh['max_slope']:.2f})")
    if sh['overshoot'] > 0.0:
        size = 'slight ' if sh['overshoot'] <= 0.05 else ''
        said.append(f"{'a slight' if size else 'an'} overshoot of {sh['overshoot']:.0%}"
                    + ('' if size else ', more than the "slight" over-inflation the paper '
                       'describes'))
    said.append('a damped oscillation' if sh['damped'] else 'no damped oscillation')
    return 'The model shows ' + ', '.join(said[:-1]) + ' and ' + said[-1] + '.'


def render_fig6_7(nb):
    """Return the Figs. 6 and 7 section."""
    rows6, rows7 = [], []
    for key, case in (('full_scale', 'full_scale_solid, free'),
                      ('wind_tunnel', 'wind_tunnel_solid, infinite mass')):
        f6 = nb['fig6'].get(key)
        if f6:
            rows6.append([case, fmt(f6['base']['t95_tau'], '.2f'),
                          fmt(f6['lines_x2']['t95_tau'], '.2f'), fmt(f6['fill_ratio'], '.2f'),
                          fmt(f6['base']['steady_R'], '.3f'),
                          fmt(f6['lines_x2']['steady_R'], '.3f'),
                          fmt(f6['steady_R_ratio'], '.3f')])
        else:
            rows6.append([case, 'model error (section 7)', '', '', '', '', ''])
        f7 = nb['fig7'].get(key)
        if f7:
            rows7.append([case, fmt(f7['at_rest']['min_R'], '.4f') + ' (R0 '
                          + fmt(f7['at_rest']['R0'], '.4f') + ')',
                          fmt(100 * f7['deinflation_rel'], '.1f'),
                          fmt(f7['base']['t95_tau'], '.2f'), fmt(f7['at_rest']['t95_tau'], '.2f'),
                          fmt(f7['base']['max_R'], '.3f'), fmt(f7['at_rest']['max_R'], '.3f'),
                          fmt(f7['drop_after_max_moving'], '.3f'),
                          fmt(f7['drop_after_max'], '.3f')])
        else:
            rows7.append([case, 'model error (section 7)', '', '', '', '', '', '', ''])
    t6 = table(['case', 'tau 95 % shipped', 'tau 95 % lines x 2', 'ratio', 'steady R shipped',
                'steady R lines x 2', 'ratio'], rows6)
    t7 = table(['case', 'min R at rest', 'de-inflation [%]', 'tau 95 % moving',
                'tau 95 % at rest', 'max R moving', 'max R at rest',
                'drop after max / steady R, moving', 'same, at rest'], rows7)
    return SECTION_FIG67.format(t6=t6, t7=t7)


def render_ribbon(nb):
    """Return the ribbon section: figures if the porous model ran, else what failed."""
    rf, ri = nb['ribbon_free'], nb['ribbon_infinite_mass']
    if 'error' in rf:
        return SECTION_RIBBON_FAILED.format(free=rf['error'], inf=ri.get('error', 'ran'))
    names = (('steady_R', 'steady R = D_p / D0'), ('CD0', 'C_D0 (q at the final speed)'),
             ('Cx', 'C_x'), ('fill_s', 'fill time (summary definition) [s]'),
             ('fill_tau', 'fill time tau'), ('t95_s', 'time to 95 % of steady radius [s]'),
             ('t95_tau', 'tau 95 %'), ('settle_tau', 'settling tau (2 %)'), ('n_95', 'n (95 %)'),
             ('peak_tension_N', 'peak tension [N]'), ('steady_tension_N', 'steady tension [N]'))
    rows = [[text, fmt(rf.get(k), '.4g'), fmt(ri.get(k), '.4g')] for k, text in names]
    inf_text = ri['error'] if 'error' in ri else 'ran'
    return SECTION_RIBBON.format(table=table(['quantity', 'free forebody', 'infinite mass'],
                                             rows),
                                 decel=rf['peak_deceleration_g'], vR=rf['vR_range'],
                                 osc=rf['vR_oscillations'],
                                 inf_text=inf_text)


def render_errors(nb):
    """Return the list of model errors met in this run."""
    sweep_err = [row for row in nb['sweep_radius'] + nb['sweep_speed'] if not row['ok']]
    if not nb['errors'] and not sweep_err:
        return '## 7. Model errors met\n\nNone: every run finished.\n'
    items = '\n'.join(f"- `{e['run']}`: {e['error']}" for e in nb['errors'])
    items += ''.join(f"\n- sweep `{row['case']}`, initial radius R0 = {row['R0']:.3f}, speed "
                     f"ratio {row['speed_ratio']:g}: {row['error']}" for row in sweep_err)
    return ('## 7. Model errors met\n\nEach is a `ModelDomainError` raised by the stepper, '
            'caught by the script and reported here; the run contributes no figure or '
            'number.\n\n' + items + '\n')


WHY = {
    'n': 'The model fills in about tau = 2-5 (n = tau_f / 2 since D0 = 2 s) from the '
         'shipped mouth radius, like the paper\'s own experiment (tau 3.5-4.0, n ~ 2), '
         'while the manual\'s n = 8 for flat circular canopies comes from full-scale drops '
         'that include the mouth opening from closed: the model starts from an open mouth '
         'and has no cloth or air-permeability delay.',
    'C_x': 'The model\'s opening load follows the line stiffness more than the canopy: the '
           'stiff lines of the wind-tunnel model (kappa ~ 460) and of the Kevlar ribbon '
           'carry the canopy\'s overshoot into the lines, while the compliant full-scale '
           'nylon lines (kappa ~ 1.7) absorb it; no case matches its manual value (the '
           'ribbon\'s 1.05 is itself unchecked).',
    'C_D0': 'The steady drag is the stagnation pressure on the mouth area (C_D = 1 on the '
            'inflated area, so C_D0 = R^2): the model takes the wake at freestream static '
            'pressure (Eq. 33), while the manual\'s flat circular canopy has about '
            '0.78 / 0.67^2 = 1.7 on its projected area, the base suction of its wake.',
    'fill tau vs paper': "The model's radius rises earlier than the paper's curve and "
                         'overshoots more, so it reaches steady sooner and settles later '
                         'than tau 3.5-4.0; with no printed model dimensions for Fig. 5 the '
                         'shipped R0 = 0.1 and line stiffness are our guesses, and the fill '
                         'time scales with R0 (section 6).',
    'Dp/D0': 'The cylinder of the model is wider than a real canopy, as the paper says (about '
             '10 %).',
}


HEADER = """\
# Validation: the model against the paper and the design manual

*Generated by `docs/validation.py` (`make validation`) from the shipped configs; do not edit
by hand. Every number below is also in
[validation/numbers.json](validation/numbers.json).*

This report compares the implementation of J. W. Purvis, "Theoretical Analysis of Parachute
Inflation Including Fluid Kinetics", AIAA 81-1925R (1981), with the paper's own figures
(Figs. 5 to 11; the paper prints no numeric tables, so its statements are quoted) and with
design-manual values for flat circular canopies (Knacke, *Parachute Recovery Systems Design
Manual*, Table 5-1, as transcribed in `../shared/paper/READING-NOTES.md`; not checked against
the manual itself). The configs are our own guesses at the paper's cases: the paper gives no
model dimensions for Fig. 5 and only diameter and porosity for the ribbon case.
"""

SECTION_CONVENTIONS = """\
## 1. Conventions

- tau = V t / s, R = r_c / s, with V the forebody speed at line stretch and s the
  constructed radial length (apex to skirt).
- **Nominal diameter.** For the flat circular and flat ribbon canopies shipped, the nominal
  diameter is the constructed diameter, **D0 = 2 s**, and the nominal area is
  **S0 = pi D0^2 / 4**. Hence R = r_c / s = 2 r_c / D0 is also the inflated (projected)
  diameter ratio D_p / D0, and n = t_f V / D0 = tau_f / 2.
- **Opening-force coefficient** C_x = peak line tension / steady line tension, both at
  infinite mass (constant speed V), as in the manual's definition of C_x at infinite mass.
  For a free forebody the report gives X_1 = peak tension / infinite-mass steady tension at
  V (the manual's force-reduction factor), not compared with a reference.
- **Fill time.** The summary's fill time (`Summary.fill_time_s`) is the first time the
  radius reaches its steady value. The design manual, as we understand it, defines the
  filling time as the time from line stretch to the first full inflation of the canopy,
  which is the same event; the model starts at line stretch with the mouth already open to
  R0. Because a radius that creeps up to its steady value reaches it late (or never), the
  report also gives the time to first reach 95 % of the steady radius, and the settling time
  (the radius stays within 2 % of steady from then on), which is what the paper's "the
  oscillations have essentially died out" describes.
- **Steady values** of the solid canopy are the analytic steady states of
  `purvis_ros/model/steady.py` (solid canopy only); for the ribbon they are the mean over
  the last quarter of the run.
- C_D0 = steady canopy drag / (q S0), q = rho V^2 / 2.
"""

SECTION_FIG5 = """\
## 2. Fig. 5: solid canopy, infinite mass (`config/wind_tunnel_solid.yaml`)

![Fig. 5](validation/fig5_wind_tunnel.png)

s = {m[s_m]:g} m, V = {m[V_mps]:g} m/s, so one unit of tau is {m[tau_unit_s]:.4f} s;
R0 = {m[R0]:.3f}.

{fig5_table}

{shape_text} The model first reaches its steady radius at tau {m[fill_tau]:.2f} and settles
within 2 % at tau {m[settle_tau]:.2f}, against the paper's tau 3.5-4.0 for both the
experiment's fill time and its model's dying oscillation. The experiment implied by the
paper's "10 % larger" statement would be R = {implied:.3f}; the hemisphere of equal cloth
area, which the paper says is "much closer to experiment", gives {m[Dh_D0]:.3f}.
"""

SECTION_FIG67 = """\
## 3. Figs. 6 and 7: line length and canopy initial velocity

The paper ran Figs. 6 and 7 at finite mass with a configuration it does not print; we show
the full-scale solid canopy with a free forebody (finite mass) and the wind-tunnel canopy at
infinite mass. Fill times are the 95 % times (the summary's fill time is not reached by
every run).

![Fig. 6](validation/fig6_line_length.png)

Paper: "The change has no significant influence on the inflation time; however, a larger
steady-state radius is obtained."

{t6}

![Fig. 7](validation/fig7_initial_speed.png)

Paper: "Note the slight deinflation as the canopy and air mass are snatched up to speed. The
canopy then inflates much faster than the previous case, with a different shape to the
inflation curve, and has a larger maximum inflation. There is a noticeable instability
following maximum inflation as part of the accelerating air mass is expelled."

{t7}

The drop after the maximum (maximum minus the lowest radius after it, over the steady
radius) measures the post-maximum instability against the same figure for the canopy
starting at forebody speed. The wind-tunnel canopy shows the effects the paper describes
for Fig. 7 (see the conclusion's Fig. 7 rows); the full-scale canopy with a free forebody
barely responds to its initial speed, probably because its compliant nylon lines
(kappa ~ 1.7 against ~ 460) soften the snatch of canopy and air up to speed.
"""

SECTION_RIBBON = """\
## 4. Figs. 8, 9 and 11: 46-ft ribbon canopy (`config/ribbon_46ft.yaml`)

The porous model ran. Figures from the free-forebody run (the paper's flight tests);
the infinite-mass run gives C_x (infinite-mass run: {inf_text}).

![Fig. 8](validation/fig8_ribbon_radius.png)

![Fig. 9](validation/fig9_ribbon_deceleration.png)

![Fig. 11](validation/fig11_ribbon_vR.png)

Peak forebody deceleration {decel:.1f} g; v_R between {vR[0]:.3f} and {vR[1]:.3f}, with
{osc} local maxima after tau = 1 standing out by more than 0.01 (the paper's Fig. 11 shows a
high-frequency oscillation).

{table}

Paper: inflation time of the right order, steady radius slightly larger than experiment,
shape not well predicted (Fig. 8); forebody deceleration "probably better than should be
expected" (Fig. 9); a high-frequency oscillation of v_R like ribbon flutter (Fig. 11). The
paper prints no numbers for these; compare the pictures.
"""

SECTION_RIBBON_FAILED = """\
## 4. Figs. 8, 9 and 11: 46-ft ribbon canopy (`config/ribbon_46ft.yaml`)

**Not reproduced: the porous model failed on the shipped ribbon config.** The porous model
(`purvis_ros/model/porous.py`) was being finished when this report was generated. The
script draws Figs. 8 (radius), 9 (forebody deceleration) and 11 (v_R) and computes the
ribbon's C_x as soon as the runs finish; regenerate with `make validation`. What failed:

- free forebody (Figs. 8, 9, 11): `{free}`
- infinite mass (C_x): `{inf}`

No ribbon figure is shown and no ribbon number enters the conclusion.
"""

SECTION_MANUAL = """\
## 5. Against the design manual

{table}

The manual column is for flat circular canopies; the ribbon's only reference is a C_x near
1.05 (unchecked). The design manual's C_x is defined at infinite mass, so the free-forebody
column has none;
its force-reduction factor X_1 (peak over the infinite-mass steady tension at V) is {X1}.
Its steady values are those of terminal descent (at {vt:.1f} m/s).
"""

SECTION_SWEEP = """\
## 6. Sensitivity to the initial conditions

The paper: "initial conditions exert a strong, if not dominant, influence on inflation".
Sweeps of the initial radius (0.5x to 3x the shipped one) and of the initial speed of canopy
and air over the forebody speed. Peak tensions in the figure are over the shipped config's
peak of the same case; C_x at infinite mass, X_1 with a free forebody.

![initial radius](validation/sensitivity_initial_radius.png)

{radius_table}

![speed ratio](validation/sensitivity_speed_ratio.png)

{speed_table}

Over the radius sweep the 95 % fill time spans tau {wt_fill[0]:.2f}-{wt_fill[1]:.2f} (wind
tunnel), {fi_fill[0]:.2f}-{fi_fill[1]:.2f} (full scale, infinite mass) and
{ff_fill[0]:.2f}-{ff_fill[1]:.2f} (full scale, free): the initial radius sets the fill time.
It leaves the opening load almost unchanged (wind tunnel C_x {wt_cx_r[0]:.2f}-{wt_cx_r[1]:.2f}).
The initial speed ratio dominates the wind-tunnel load: C_x {wt_cx[0]:.2f}-{wt_cx[1]:.2f}
over the sweep, because a canopy with relative motion at line stretch snatches its stiff
lines. The full-scale canopy, on compliant lines, barely notices (C_x
{fi_cx[0]:.3f}-{fi_cx[1]:.3f} at infinite mass, X_1 {ff_x1[0]:.3f}-{ff_x1[1]:.3f} free).
Runs that failed with a model error: {speed_err}.
"""

SECTION_CONCLUSION = """\
## 8. Conclusion

![conclusion](validation/conclusion_ratios.png)

Ratio: model over the nearest bound of the reference range (mid-range when inside it).
"agrees": inside the range; "close": within 10 %; "disagrees" otherwise.

{table}

**The three largest disagreements** (one per quantity, by |log ratio|, among checked
references; the ribbon's C_x is compared with an unchecked 1.05 and is not ranked):

{worst}

Other rows marked "disagrees": {others}.

What agrees: {agrees}.
"""


if __name__ == '__main__':
    sys.exit(main())
