"""``forebody_sim``'s parameters and how it reads the shared config (see forebody_sim.py)."""

import math

from .ros_params import model_defaults
from ..config import ConfigError, model_values, params_file_indices, read_file
from ..model import deployment_keys
from ..model.parameters import ParameterError, Parameters
from ..model.spec import Spec
from ..onboard.truth import FAILURES, HOLDS, NONE

INF = math.inf
ON_TIMEOUT = ('retry', 'zero_force')

#: The model keys the forebody uses, read like the node reads them.
MODEL_KEYS = ('forebody.mass', 'forebody.initial_speed', 'forebody.gravity_angle', 'gravity')

#: Numeric parameters of the simulator itself.
SIM_SPECS = (
    Spec('rate', 'rate', 'Hz', 'state rate 1/dt: a twist every dt of simulated time',
         0.0, 1.0e5, low_open=True, default=1000.0),
    Spec('duration', 'duration', 's', 'simulated time after line stretch at which the '
         'run ends (it ends earlier at ground contact)', 0.0, INF, low_open=True,
         default=3.0),
    Spec('initial_altitude', 'initial_altitude', 'm', 'altitude z at line stretch; the run '
         'ends when z < 0 (ground contact)', 0.0, INF, high_open=True, default=1000.0),
    Spec('heading', 'heading', 'rad', 'direction of the horizontal part of the initial '
         'velocity, counter-clockwise from +x (east); matters when gravity_angle > 0',
         -math.pi, math.pi, default=0.0),
    Spec('start_time', 'start_time', 's', 'stamp of the line-stretch state k = 0 (the '
         'node rejects a zero stamp); also the first /clock time', 0.0, 1.0e9,
         low_open=True, default=1.0),
    Spec('response_timeout', 'response_timeout', 's', 'wall time to wait for the riser '
         'force of the last state before a timeout (see on_timeout)', 0.0, 3600.0,
         low_open=True, default=2.0),
    Spec('startup_delay', 'startup_delay', 's', 'wall time between both topics matching '
         'the inflation node and the first state (lets discovery settle)', 0.0, 60.0,
         default=0.5),
    Spec('min_subscribers', 'min_subscribers', '-', 'matched subscriptions of the twist '
         'needed before the first state (the node, plus any recorder that must see all)',
         1, 1000, integer=True, default=1),
    Spec('velocity_noise', 'velocity_noise', 'm/s', 'standard deviation of white noise '
         'added to each axis of the published velocity (the sensor); the truth is clean',
         0.0, INF, high_open=True, default=0.0),
    Spec('noise_seed', 'noise_seed', '-', 'seed of the velocity noise (random.Random)',
         0, 2 ** 31 - 1, integer=True, default=0),
    Spec('diagnostics_period', 'diagnostics_period', 's', 'wall time between two '
         '/diagnostics reports (also sent when the run ends)', 0.0, 3600.0,
         low_open=True, default=1.0),
)

#: String parameters: key -> (default, allowed values or None, description).
SIM_STRINGS = {
    'force_hold': ('linear', HOLDS, 'force between answers: linear (extrapolated from the '
                   'last two, 2nd order) or zoh (held, 1st order)'),
    'on_timeout': ('retry', ON_TIMEOUT, 'after a timeout: retry (publish the same state '
                   'again) or zero_force (step on with zero riser force)'),
    'failure': (NONE, FAILURES, "truth canopy: none (the node's riser force pushes the "
                "forebody), or a failure mode of the simulator's own canopy (truth.py)"),
    'frame_id': ('map', None, 'header.frame_id of the twist: a world frame, z up'),
}

#: Boolean parameters: key -> (default, description).
SIM_FLAGS = {
    'publish_clock': (False, 'publish /clock (rosgraph_msgs/Clock) at every state stamp, '
                             'so that nodes with use_sim_time run on the simulated time'),
}


def params_files(argv):
    """Return the ``--params-file`` paths among the ROS arguments of ``argv``."""
    return [argv[i] for i in params_file_indices(argv)]


def shared_defaults(argv):
    """
    Return ({model key: value}, [sources]) for :data:`MODEL_KEYS`.

    The shipped full-scale config first, then the ``inflation_node`` (or ``/**``) section
    of each ``--params-file`` in ``argv``; unreadable files are left to rcl to report.
    With a ``deployment.*`` block in those files the initial speed is the stage's
    (:func:`deployment_speed`); raises ValueError if the block cannot give one.
    """
    merged, sources = {}, []
    for path in params_files(argv):
        try:
            flat = model_values(read_file(path))
        except (ConfigError, OSError):
            continue
        merged.update(flat)
        if deployment_keys.given(flat) or any(k in flat for k in MODEL_KEYS):
            sources.append(path)
    found = {k: v for k, v in {**model_defaults()[0], **merged}.items() if k in MODEL_KEYS}
    found.update(deployment_speed(merged, sources))
    return found, sources


def deployment_speed(flat, sources=()):
    """
    Return {'forebody.initial_speed': the deployment stage's line-stretch speed} or {}.

    A config with a ``deployment.*`` block leaves ``forebody.initial_speed`` out (the stage
    gives it, docs/model.md 17): the forebody starts at the speed the stage hands over, not
    at another config's. ``flat`` is the dotted keys of the ``--params-file`` sections
    ``sources`` (later files win). {} without a block; a block the model refuses
    (incomplete, out of range, or beside ``forebody.initial_speed``) raises ValueError
    naming the files and the key: the simulator has no speed to start from.
    """
    if not deployment_keys.given(flat):
        return {}
    try:
        return {'forebody.initial_speed': Parameters.from_keys(flat).forebody_speed}
    except ParameterError as exc:
        raise ValueError(f'the deployment.* block of {", ".join(sources) or "the config"} '
                         f'gives no line-stretch speed: {exc}') from None


def truth_params(argv, forebody):
    """
    Return the Parameters of the truth canopy (a failure mode needs the whole model).

    The model keys of the ``inflation_node`` sections of the ``--params-file`` paths in
    ``argv`` (later files win), with ``forebody`` {key: value} (the simulator's forebody
    keys) on top. Raises ValueError naming the missing file or the bad key.
    """
    values = model_defaults()[0]
    for path in params_files(argv):
        values.update(model_values(read_file(path)))
    values.update(forebody)
    try:
        return Parameters.from_keys(values)
    except ParameterError as exc:
        raise ValueError(f'the truth canopy (failure mode) needs the model parameters: '
                         f'{exc}') from None
