"""Input rules of ``inflation_node`` on plain numbers: no ROS import, testable alone.

Velocities are in a world frame with z up (REP 103). The model wants the speed |v| [m/s]
and the angle phi [rad] between the direction of travel and gravity (-z), so
phi = acos(-v_z / |v|): 0 straight down, pi/2 horizontal, pi straight up.
"""

import math

#: Rejection reasons, in the order the rules are applied (docs/node.md, "Bad input").
NON_FINITE = 'non_finite'
BAD_ORIENTATION = 'bad_orientation'
ZERO_STAMP = 'zero_stamp'
STAMP_NOT_AFTER_LAST = 'stamp_not_after_last'
FRAME_CHANGED = 'frame_changed'
GAP_TOO_LONG = 'gap_too_long'
SPEED_TOO_LOW = 'speed_too_low'
MODEL_DOMAIN = 'model_domain_error'
REASONS = (NON_FINITE, BAD_ORIENTATION, ZERO_STAMP, STAMP_NOT_AFTER_LAST, FRAME_CHANGED,
           GAP_TOO_LONG, SPEED_TOO_LOW, MODEL_DOMAIN)

#: Largest allowed | |q|^2 - 1 | of an odometry orientation (tf2's tolerance).
QUATERNION_TOLERANCE = 0.01

_isfinite = math.isfinite


def stamp_ns(sec, nanosec):
    """Return a ``builtin_interfaces/Time`` as integer nanoseconds (exact)."""
    return sec * 1_000_000_000 + nanosec


def finite3(x, y, z):
    """Return True if the three components are finite numbers."""
    return _isfinite(x) and _isfinite(y) and _isfinite(z)


def rotate(qx, qy, qz, qw, x, y, z):
    """Return (x, y, z) rotated by the unit quaternion (qx, qy, qz, qw): q v q*.

    Uses v' = v + w t + q_v x t with t = 2 q_v x v (no matrix is formed).
    """
    tx = 2.0 * (qy * z - qz * y)
    ty = 2.0 * (qz * x - qx * z)
    tz = 2.0 * (qx * y - qy * x)
    return (x + qw * tx + (qy * tz - qz * ty),
            y + qw * ty + (qz * tx - qx * tz),
            z + qw * tz + (qx * ty - qy * tx))


def unit_quaternion(qx, qy, qz, qw):
    """Return the normalised quaternion, or None if it is not finite or not near unit length.

    Accepts | |q|^2 - 1 | <= :data:`QUATERNION_TOLERANCE` and divides by |q|.
    """
    n2 = qx * qx + qy * qy + qz * qz + qw * qw
    if not _isfinite(n2) or abs(n2 - 1.0) > QUATERNION_TOLERANCE:
        return None
    n = math.sqrt(n2)
    return qx / n, qy / n, qz / n, qw / n


def speed_and_angle(x, y, z):
    """Return (speed [m/s], gravity angle phi [rad], unit vector) of a z-up velocity.

    For a zero velocity the angle and unit vector are None (no direction).
    """
    speed = math.sqrt(x * x + y * y + z * z)
    if speed == 0.0:
        return 0.0, None, None
    c = -z / speed
    phi = math.acos(1.0 if c > 1.0 else (-1.0 if c < -1.0 else c))
    return speed, phi, (x / speed, y / speed, z / speed)


class Throttle:
    """Decide whether to log about a key now: at most once per ``period`` [s] per key.

    ``due(key, now)`` returns the number of events suppressed since the last line
    (plus this one) when a line is due, else 0.
    """

    def __init__(self, period):
        """Log each key at most once per ``period`` seconds of the caller's clock."""
        self.period = period
        self._last = {}
        self._pending = {}

    def due(self, key, now):
        """Count one event of ``key`` at ``now`` [s]; return the count to report, or 0."""
        pending = self._pending.get(key, 0) + 1
        last = self._last.get(key)
        if last is not None and now - last < self.period:
            self._pending[key] = pending
            return 0
        self._last[key] = now
        self._pending[key] = 0
        return pending
