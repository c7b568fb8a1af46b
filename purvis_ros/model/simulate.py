"""Offline simulation of one inflation from line stretch, and its summary figures (SI)."""

import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from .parameters import Parameters, Scales, groups
from .steady import porous_rest_point, steady_state, terminal_state
from .stepper import Estimate, Stepper

#: Default simulated time, in units of the reference time s / V.
DEFAULT_DURATION_TAU = 40.0


@dataclass
class Summary:
    """Figures of one run, SI units; None where a figure does not exist."""

    peak_tension_N: float
    peak_tension_time_s: float
    steady_radius_m: float          # steady state (docs/model.md, section 6)
    steady_tension_N: float
    final_radius_m: float           # simulated radius at the end of the run
    fill_time_s: Optional[float]    # first time the radius reaches the steady radius
    settling_time_s: Optional[float]  # from then on within 2 % of the steady radius
    max_radius_m: float
    opening_force_ratio: float      # peak over steady tension

    def lines(self):
        """Return the summary as printable lines."""
        def t(x):
            return 'not reached' if x is None else f'{x:.4f} s'
        return [
            f'peak line tension   {self.peak_tension_N:12.1f} N at t = '
            f'{self.peak_tension_time_s:.4f} s',
            f'steady tension      {self.steady_tension_N:12.1f} N '
            f'(opening-force ratio {self.opening_force_ratio:.3f})',
            f'fill time           {t(self.fill_time_s):>14}  (radius first reaches steady)',
            f'settling time (2 %) {t(self.settling_time_s):>14}',
            f'steady radius       {self.steady_radius_m:12.4f} m  '
            f'(final {self.final_radius_m:.4f} m, max {self.max_radius_m:.4f} m)',
        ]


@dataclass
class SimulationResult:
    """Time histories of one run (arrays, SI) and the parameters that produced them."""

    params: Parameters
    free_forebody: bool
    columns: dict = field(default_factory=dict)
    final_state: list = field(default_factory=list)   # nondimensional y at the end

    def __getitem__(self, name):
        """Return the column ``name`` (an :class:`Estimate` field) as an array."""
        return self.columns[name]

    def summary(self) -> Summary:
        """Return the figures of the run (see :class:`Summary`)."""
        t = self['time_s']
        r = self['canopy_radius_m']
        T = self['line_tension_N']
        r_ss, T_ss = steady_values(self.params, self.free_forebody, self.final_state)
        k = int(np.argmax(T))
        reached = np.nonzero(r >= r_ss)[0]
        fill = float(t[reached[0]]) if reached.size else None
        outside = np.nonzero(np.abs(r - r_ss) > 0.02 * r_ss)[0]
        settle = None
        if outside.size == 0:
            settle = float(t[0])
        elif outside[-1] < r.size - 1:
            settle = float(t[outside[-1] + 1])
        return Summary(
            peak_tension_N=float(T[k]), peak_tension_time_s=float(t[k]),
            steady_radius_m=r_ss, steady_tension_N=T_ss, final_radius_m=float(r[-1]),
            fill_time_s=fill, settling_time_s=settle, max_radius_m=float(r.max()),
            opening_force_ratio=float(T[k]) / T_ss)


def steady_values(params, free_forebody, final_state):
    """Return the steady (radius [m], tension [N]) the run approaches.

    Solid canopy, analytic (:mod:`.steady`): infinite mass, the steady state at the final
    forebody speed; free forebody, the terminal descent when there is gravity along the
    path, else the steady state at the final speed. Porous canopy: the rest point of the
    equations nearest the final state (prescribed speed, or terminal descent if free).
    """
    g = groups(params)
    free = free_forebody and g.G > 0.0
    if g.lam > 0.0:
        st = porous_rest_point(g, final_state, free)
    elif free:
        st = terminal_state(g)
    else:
        st = steady_state(g, final_state[4])
    return st.R_c * params.radial_length, st.sigma * Scales.of(params).force


def simulate(params: Parameters, duration_s=None, infinite_mass=False) -> SimulationResult:
    """Simulate from line stretch for ``duration_s`` [s] and return every substep.

    ``infinite_mass`` (or ``forebody.mass = inf``) holds the forebody at its initial speed;
    otherwise it is free (Eq. 15). ``duration_s`` defaults to 40 s / V.
    """
    free = not infinite_mass and math.isfinite(params.forebody_mass)
    stepper = Stepper(params, free_forebody=free)
    if duration_s is None:
        duration_s = DEFAULT_DURATION_TAU * stepper.scales.time
    dt = stepper.h_max * stepper.scales.time
    n = max(1, math.ceil(duration_s / dt - 1e-9))
    dt = duration_s / n
    rows = [stepper.estimate()]
    for _ in range(n):
        rows.append(stepper.advance(dt))
    columns = {name: np.array(col) for name, col in zip(Estimate._fields, zip(*rows))}
    return SimulationResult(params, free, columns, list(stepper.y))
