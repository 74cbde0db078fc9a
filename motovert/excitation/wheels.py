"""What each wheel sees: the road under the front and the rear wheel at constant speed.

The front wheel is at x = 0 at t = 0, moving forward at the constant speed V; the rear
wheel trails by the wheelbase p, so it meets every point of the road p / V later.  The
road velocities are V * slope, exactly.
"""

__all__ = ["WheelInputs", "wheel_inputs"]

from dataclasses import dataclass

import numpy as np

from motovert.errors import InputError
from motovert.excitation.profile import Profile, positive_value, real_value
from motovert.excitation.spec import PROFILE_CLASSES


# --------------------------------------------------------------------------- wheels
@dataclass(frozen=True, eq=False)
class WheelInputs:
    """The road under each wheel of a bike riding over a profile (see :func:`wheel_inputs`).

    Attributes
    ----------
    t : numpy.ndarray
        Time [s].
    road_front, road_rear : numpy.ndarray
        Road height under the front and the rear wheel [m].
    road_front_vel, road_rear_vel : numpy.ndarray
        Their time derivatives V * slope [m/s].
    speed : float
        Forward speed V [m/s].
    wheelbase : float
        Wheelbase p [m].
    """

    t: np.ndarray
    road_front: np.ndarray
    road_rear: np.ndarray
    road_front_vel: np.ndarray
    road_rear_vel: np.ndarray
    speed: float
    wheelbase: float

    @property
    def delay(self):
        """Time p / V the rear wheel lags the front one [s]."""
        return self.wheelbase / self.speed


def wheel_inputs(profile, t, speed, wheelbase):
    """Road heights and velocities under both wheels of a bike at constant speed.

    The front wheel is at x = 0 at t = 0 and at x = V t later; the rear wheel is at
    x = V t - p, so it meets every point of the road p / V after the front one.

    Parameters
    ----------
    profile : Profile
        The road.
    t : array_like
        Times [s]: 1-D, finite, non-decreasing.
    speed : float
        Forward speed V > 0 [m/s].
    wheelbase : float
        Wheelbase p > 0 [m].

    Returns
    -------
    WheelInputs
        ``road_front = r(V t)``, ``road_rear = r(V t - p)`` [m] and their time
        derivatives ``road_*_vel = V r'(x)`` [m/s], from the profile's analytic slope
        (for :class:`Samples`, the slope of the interpolant; for a sharp
        :class:`Step`, without its impulse: see its Notes).

    Raises
    ------
    InputError
        If the profile is not a :class:`Profile`, V or p is not > 0, or t is not a
        finite, non-decreasing 1-D array.

    Examples
    --------
    >>> from motovert.profiles import CosineBump
    >>> bump = CosineBump(0.05, length=0.5, x0=1.0)
    >>> inputs = wheel_inputs(bump, [0.05, 0.125, 0.2], speed=10.0, wheelbase=1.5)
    >>> inputs.road_front, inputs.road_rear
    (array([0.  , 0.05, 0.  ]), array([0., 0., 0.]))
    >>> wheel_inputs(bump, [0.275], speed=10.0, wheelbase=1.5).road_rear
    array([0.05])
    """
    if not isinstance(profile, Profile):
        raise InputError(f"profile must be a road profile (one of "
                         f"{', '.join(c.__name__ for c in PROFILE_CLASSES)}), got {profile!r}")
    speed = real_value(speed, "V", "m/s", "forward speed")
    if speed == 0:
        raise InputError("forward speed V must be > 0 [m/s], got 0.0: the road input of a "
                         "standing bike is undefined (it does not travel along the road)")
    if speed < 0:
        raise InputError(f"forward speed V must be > 0 [m/s], got {speed}: the bike rides "
                         "forwards, front wheel first")
    wheelbase = positive_value(wheelbase, "p", "m", "wheelbase")
    t = _times(t)
    x_front = speed * t
    x_rear = x_front - wheelbase
    return WheelInputs(
        t=t,
        road_front=profile._height(x_front),
        road_rear=profile._height(x_rear),
        road_front_vel=speed * profile._slope(x_front),
        road_rear_vel=speed * profile._slope(x_rear),
        speed=speed,
        wheelbase=wheelbase,
    )


def _times(t):
    try:
        arr = np.array(t, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"time t must be real numbers [s], got {t!r}") from exc
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(f"time t must be a non-empty 1-D array [s], got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        i = int(np.argmax(~np.isfinite(arr)))
        raise InputError(f"time t must be finite [s]; t[{i}] = {float(arr[i])!r}")
    back = np.diff(arr) < 0
    if np.any(back):
        i = int(np.argmax(back))
        raise InputError(f"time t must be non-decreasing [s]; t[{i + 1}] = {float(arr[i + 1])!r} "
                         f"< t[{i}] = {float(arr[i])!r}")
    return arr
