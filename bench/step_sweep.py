"""Substep sweep: purvis-simulate's accuracy and cost against ``solver.max_step_tau``.

The evidence behind keeping the two step defaults (``solver.max_step_tau`` = 0.01 and the
line-mode fraction 0.2 / omega of ``stepper.line_mode_step``): for each solid config and
forebody mode, ``simulate()`` with larger substeps against the DOP853 reference of
``offline_accuracy.py``. Per case: wall time, peak-tension error as purvis-simulate reports
it, and the largest tension error at the substeps over the run (in % of the peak), which
shows the early stiff radial mode losing stability. The fraction is changed for the sweep
only, by wrapping ``line_mode_step`` in this process.

Run: ``python bench/step_sweep.py``.
"""

import math
import time

import numpy as np

import offline_accuracy as oa
from common import CONFIG_DIR, load_configs, print_machine
from purvis_ros import config
from purvis_ros.model import stepper as stepper_module
from purvis_ros.model.simulate import simulate

STEPS = (0.01, 0.0125, 0.015, 0.0175, 0.02)
FRACTIONS = (0.2, 0.3, 0.5)


def cases():
    """Return [(label, config path, infinite_mass, reference, peak)] of the solid configs."""
    out = []
    for name, params in load_configs():
        if params.porosity > 0.0:
            continue
        for infinite_mass in ((False, True) if math.isfinite(params.forebody_mass)
                              else (True,)):
            free = not infinite_mass
            ref, _ = oa.integrate(params, free, oa.REF)
            label = f'{name} {"free" if free else "inf. mass"}'
            out.append((label, f'{CONFIG_DIR}/{name}.yaml', infinite_mass, ref,
                        ref.peak()[0]))
    return out


def run(path, step, infinite_mass, ref, peak):
    """Return the printable figures of one simulate() run with ``step``."""
    params, _ = config.load(path, [f'solver.max_step_tau={step}'])
    t0 = time.perf_counter()
    try:
        res = simulate(params, infinite_mass=infinite_mass)
    except ArithmeticError as exc:
        return f'fails: {str(exc)[:60]}'
    wall = time.perf_counter() - t0
    T = res['line_tension_N']
    worst = np.max(np.abs(T - ref.tension(res['time_s']))) / peak
    return (f'{1e3 * wall:6.1f} ms, peak {oa.rel(float(T.max()), peak):+.4f} %, '
            f'worst {100 * worst:.1e} %')


def main():
    """Print the sweep over step fraction and max_step_tau."""
    print_machine()
    original = stepper_module.line_mode_step
    table = cases()
    for fraction in FRACTIONS:
        stepper_module.line_mode_step = \
            lambda g, free, f=fraction: f / 0.2 * original(g, free)
        for step in STEPS:
            print(f'line-mode fraction {fraction} / omega, max_step_tau {step}:')
            for label, path, infinite_mass, ref, peak in table:
                print(f'  {label:<28} {run(path, step, infinite_mass, ref, peak)}')
    stepper_module.line_mode_step = original


if __name__ == '__main__':
    main()
