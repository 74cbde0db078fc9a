"""Frequency response of vehicle models and python-control systems, with the exact wheelbase delay.

For a :class:`~motovert.models.VehicleModel` the response is computed straight from the
second-order form ``M q'' + C q' + K q = E_r r + E_v r' + E_f u``, for all frequencies (and
parameter sets) in one batched :func:`numpy.linalg.solve`
(:class:`~motovert.analysis.plant.Plant`)::

    Q(j w) = (K - w^2 M + j w C)^-1 (E_r + j w E_v)     (road inputs, [m] -> [m, rad])
    Q(j w) = (K - w^2 M + j w C)^-1 E_f                 (force inputs, [N] -> [m, rad])
    Y(j w) = (Y_q + j w Y_qd - w^2 Y_qdd) Q + direct terms (Y_road + j w Y_road_vel, Y_force)

This is exact: no state-space realisation, no Pade approximation, and tyre damping (a road
velocity input) needs no special care.  Any :class:`control.StateSpace` with named inputs and
outputs (e.g. a closed loop) is evaluated through its resolvent ``C (j w I - A)^-1 B + D``,
vectorised over frequencies (by an eigendecomposition of A when it is well conditioned, else
by batched solves).

A single road seen by both wheels at the speed V [m/s] has the exact transfer::

    H_road(j w) = H_front(j w) + H_rear(j w) exp(-j w tau),   tau = (a + b) / V  [s],

built from the ``road_front`` and ``road_rear`` columns; its input is called ``road`` (or
``road_vel`` for a system driven by road velocities).

Conventions: ``freq_hz`` is in Hz, ``omega`` in rad/s; results are stored python-control's
way, ``complex[output, input, frequency]``.
"""

__all__ = [
    "DEFAULT_FREQ_HZ",
    "TRANSMISSIBILITY_OUTPUTS",
    "FrequencyResponse",
    "Peak",
    "frequency_response",
    "log_frequency_grid",
    "transmissibility",
]

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from motovert._validate import (
    FREQ_RANGE_HZ,
    check_band,
    check_count,
    check_frequencies,
    check_speed,
)
from motovert.analysis.plant import Plant
from motovert.errors import InputError

#: Outputs :func:`transmissibility` reports by default, where the model has them: bounce,
#: pitch, their accelerations, suspension travel and dynamic tyre load.
TRANSMISSIBILITY_OUTPUTS = ("z_s", "theta", "acc_s", "acc_theta", "travel", "travel_front",
                            "travel_rear", "tire_force", "tire_force_front", "tire_force_rear")

#: Default frequency grid [Hz]: 1000 log-spaced points from 0.1 to 100 Hz.
DEFAULT_FREQ_HZ = (0.1, 100.0, 1000)

# --------------------------------------------------------------------------- validation




def log_frequency_grid(f_min=DEFAULT_FREQ_HZ[0], f_max=DEFAULT_FREQ_HZ[1],
                       n_points=DEFAULT_FREQ_HZ[2]):
    """Log-spaced frequencies from ``f_min`` to ``f_max`` [Hz].

    Parameters
    ----------
    f_min, f_max : float
        Band edges [Hz], 0 < f_min < f_max.
    n_points : int
        Number of frequencies, >= 2.

    Returns
    -------
    ndarray
        Frequencies [Hz], increasing.

    Raises
    ------
    InputError
        An empty, inverted or non-positive band, or too few points.

    Examples
    --------
    >>> log_frequency_grid(1.0, 100.0, 3)
    array([  1.,  10., 100.])
    """
    lo, hi = check_band((f_min, f_max))
    return np.geomspace(lo, hi, check_count(n_points, "number of frequencies n_points", 2))


def _grid(freq_hz, omega):
    """The frequency grid in Hz from exactly one of ``freq_hz`` [Hz] or ``omega`` [rad/s]."""
    if freq_hz is not None and omega is not None:
        raise InputError("give the frequency grid once: freq_hz [Hz] or omega [rad/s], not both")
    if freq_hz is None and omega is None:
        return log_frequency_grid()
    name, unit, values = ("freq_hz", "Hz", freq_hz) if omega is None else ("omega", "rad/s",
                                                                           omega)
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"frequency grid {name} must be numbers [{unit}], got "
                         f"{values!r}") from None
    arr = np.atleast_1d(arr)
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(f"frequency grid {name} must be a non-empty 1-D array [{unit}], "
                         f"got shape {np.shape(values)}")
    check_frequencies(arr, f"frequency grid {name}", unit, allow_zero=True)
    f = arr if omega is None else arr / (2 * np.pi)
    if np.any(f > FREQ_RANGE_HZ[1]):
        raise InputError(f"frequency grid {name} must be <= {FREQ_RANGE_HZ[1]:g} Hz "
                         f"({2 * np.pi * FREQ_RANGE_HZ[1]:.3g} rad/s), got max "
                         f"{float(arr.max()):g} [{unit}]")
    return f


#: Largest wheelbase phase 2 pi f tau [rad] of a single road: a double resolves it to
#: 1.2e-4 rad there (its spacing at 1e12); beyond, the rear wheel's phase is noise and, at
#: an absurdly low speed, the product overflows.
MAX_DELAY_PHASE_RAD = 1e12


def _check_delay_phase(freq_hz, tau, speed):
    """Refuse a speed so low that the wheelbase phase at the top frequency is not resolved."""
    top = float(np.max(freq_hz)) * float(np.max(tau))
    if not top * 2 * np.pi <= MAX_DELAY_PHASE_RAD:  # also inf, from tau = L / 1e-308
        wheelbase = float(np.max(tau)) * float(np.min(speed))
        v_min = 2 * np.pi * float(np.max(freq_hz)) * wheelbase / MAX_DELAY_PHASE_RAD
        raise InputError(f"forward speed V must be >= {v_min:.3g} [m/s] on this frequency grid "
                         f"(up to {float(np.max(freq_hz)):g} Hz), got {float(np.min(speed)):g}: "
                         f"the wheelbase phase 2 pi f L/V would pass {MAX_DELAY_PHASE_RAD:g} "
                         "rad, beyond what double precision resolves")


def _combined_response(plant, freq_hz, inputs, outputs, speed):
    """Response for the user's input names (``road`` replaces a road pair when speed is set).

    Returns (H batch + (n_out, n_in, nf), inputs, tau or None).
    """
    pair = plant.roads is not None and plant.roads[1] is not None
    if speed is None or not pair:
        valid = plant.inputs
        inputs = plant.check_names(inputs, valid, "input")
        return plant.response(freq_hz, inputs, outputs), inputs, None
    front, rear, single = plant.roads
    valid = [single] + [n for n in plant.inputs if n not in (front, rear)]
    inputs = plant.check_names(inputs, valid, "input")
    tau = plant.delay(speed)
    _check_delay_phase(freq_hz, tau, speed)
    raw = [n for n in inputs if n != single]
    H = plant.response(freq_hz, [front, rear] + raw if single in inputs else raw, outputs)
    if single in inputs:
        tau_b = np.reshape(tau, np.shape(tau) + (1, 1))
        phase = np.exp(-2j * np.pi * np.asarray(freq_hz) * tau_b)  # batch + (1, nf)
        road = H[..., 0, :] + H[..., 1, :] * phase
        rest = iter(np.moveaxis(H[..., 2:, :], -2, 0))
        H = np.stack([road if name == single else next(rest) for name in inputs], axis=-2)
    return H, inputs, tau


# --------------------------------------------------------------------------- result


class Peak(NamedTuple):
    """The largest gain of one transmissibility, named so the order cannot be confused.

    Unpacks as ``frequency_hz, gain = response.peak(output, input)``.
    """

    frequency_hz: float
    """Frequency of the peak [Hz]."""
    gain: float
    """``abs(H)`` at the peak, in the unit of :meth:`FrequencyResponse.unit`."""


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Frequency response of a system: complex gains per output, input and frequency.

    Attributes
    ----------
    freq_hz : ndarray, shape (n_freq,)
        Frequencies [Hz].
    complex : ndarray, shape batch + (n_out, n_in, n_freq)
        Complex gains (python-control's layout; batch dimensions lead when the model was
        evaluated for arrays of parameters).  Units: output unit per input unit.
    output_labels, input_labels : list of str
        Signal names (input ``road`` is the single road at ``speed``).
    output_units, input_units : dict of str -> str
    model : str
        Model or system name.
    params : str or None
        Parameter set name (None for a state space).
    speed : float or None
        Forward speed V [m/s] of a single road seen by both wheels.
    delay_s : float, ndarray or None
        Wheelbase delay tau = wheelbase / V [s] applied to the rear road.
    """

    freq_hz: np.ndarray
    complex: np.ndarray
    output_labels: list
    input_labels: list
    output_units: dict
    input_units: dict
    model: str
    params: str | None = None
    speed: float | None = None
    delay_s: object = field(default=None)

    @property
    def omega(self):
        """Frequencies [rad/s]."""
        return 2 * np.pi * self.freq_hz

    @property
    def magnitude(self):
        """``abs(H)``, shaped like :attr:`complex` [output unit / input unit]."""
        return np.abs(self.complex)

    @property
    def phase(self):
        """Phase of H [rad], unwrapped along frequency."""
        return np.unwrap(np.angle(self.complex), axis=-1)

    def get(self, output, input):
        """Complex gains from ``input`` to ``output``, shape batch + (n_freq,)."""
        for name, labels, kind in ((output, self.output_labels, "output"),
                                   (input, self.input_labels, "input")):
            if name not in labels:
                raise InputError(f"unknown {kind} {name!r}; valid: {', '.join(labels)}")
        return self.complex[..., self.output_labels.index(output),
                            self.input_labels.index(input), :]

    def unit(self, output, input):
        """Unit of the gain from ``input`` to ``output``, e.g. ``"m/s^2 / m"``."""
        out, inp = self.output_units.get(output, ""), self.input_units.get(input, "")
        return f"{out or '-'} / {inp or '-'}"

    def peak(self, output, input):
        """The largest gain from ``input`` to ``output`` on this response's frequency grid.

        The grid's own maximum, not a refined resonance: the true peak lies within one
        grid step of ``frequency_hz``, and its gain is at least ``gain`` (a lightly damped
        mode between two grid points is higher; a finer grid near the peak refines both).

        Returns
        -------
        Peak
            ``Peak(frequency_hz, gain)``: the frequency [Hz] and ``abs(H)`` there.
        """
        mag = np.abs(self.get(output, input))
        if mag.ndim != 1:
            raise InputError("peak needs a single parameter set, got a batch of shape "
                             f"{mag.shape[:-1]}")
        k = int(np.argmax(mag))
        return Peak(frequency_hz=float(self.freq_hz[k]), gain=float(mag[k]))

    def to_frd(self):
        """The response as a named :class:`control.FrequencyResponseData` (omega in rad/s)."""
        if self.complex.ndim != 3:
            raise InputError("to_frd needs a single parameter set, got a batch of shape "
                             f"{self.complex.shape[:-3]}")
        import control

        return control.frd(self.complex, self.omega, inputs=list(self.input_labels),
                           outputs=list(self.output_labels), name=self.model)

    def to_dict(self):
        """JSON-ready dict: grid, names, units, magnitude and phase [deg] per output and input."""
        mag, ph = self.magnitude, np.degrees(self.phase)

        def nested(arr):
            return {o: {i: np.moveaxis(arr, (-3, -2), (0, 1))[k, j].tolist()
                        for j, i in enumerate(self.input_labels)}
                    for k, o in enumerate(self.output_labels)}

        delay = self.delay_s
        return {
            "model": self.model, "params": self.params, "speed_m_s": self.speed,
            "wheelbase_delay_s": None if delay is None else np.asarray(delay).tolist(),
            "freq_hz": self.freq_hz.tolist(), "outputs": list(self.output_labels),
            "inputs": list(self.input_labels), "output_units": dict(self.output_units),
            "input_units": dict(self.input_units), "magnitude": nested(mag),
            "phase_deg": nested(ph),
        }

    def table(self):
        """Text table of the peak gain of every output/input pair."""
        lines = [f"frequency response of {self.model}"
                 + (f" ({self.params})" if self.params else "")
                 + (f", single road at V = {self.speed:g} m/s" if self.speed else "")
                 + f": {self.freq_hz.size} frequencies, {self.freq_hz.min():g}-"
                 f"{self.freq_hz.max():g} Hz",
                 f"{'output':<18}{'input':<14}{'peak |H|':>12}{'at [Hz]':>10}  unit"]
        batched = self.complex.ndim > 3
        for o in self.output_labels:
            for i in self.input_labels:
                if batched:
                    mag = np.abs(self.get(o, i)).reshape(-1, self.freq_hz.size)[0]
                    k = int(np.argmax(mag))
                    f, m = self.freq_hz[k], mag[k]
                else:
                    f, m = self.peak(o, i)  # Peak unpacks as (frequency_hz, gain)
                lines.append(f"{o:<18}{i:<14}{m:>12.4g}{f:>10.3f}  {self.unit(o, i)}")
        return "\n".join(lines)

    __str__ = table

    def plot(self, outputs=None, inputs=None, **kwargs):
        """Bode plot (see :func:`motovert.plotting.frequency.bode_plot`); returns the Figure."""
        from motovert.plotting.frequency import bode_plot

        return bode_plot(self, outputs=outputs, inputs=inputs, **kwargs)


# --------------------------------------------------------------------------- analyses


def frequency_response(system_or_model, params=None, *, freq_hz=None, omega=None, inputs=None,
                       outputs=None, speed=None, wheelbase=None, param_arrays=None):
    """Frequency response of any outputs to any inputs of a model or a state space.

    Parameters
    ----------
    system_or_model : VehicleModel, str or control.StateSpace
        A model (or the name of a built-in one), or any continuous-time python-control
        system with named inputs and outputs (a ``TransferFunction`` is converted).
    params : str, path, mapping or ParameterSet, optional
        Parameter set of a model (default: its default set).
    freq_hz : array_like, optional
        Frequencies [Hz], >= 0.  Default: 1000 log-spaced points, 0.1-100 Hz.
    omega : array_like, optional
        Frequencies [rad/s], instead of ``freq_hz``.
    inputs, outputs : list of str, optional
        Signal names (default: all).  With ``speed``, the road pair ``road_front``,
        ``road_rear`` is replaced by the single road ``road`` [m].
    speed : float, optional
        Forward speed V [m/s], > 0: one road seen by both wheels, the rear one delayed
        exactly by tau = wheelbase / V.  Ignored (but checked) for a one-road system.
    wheelbase : float, optional
        Distance between the road inputs [m] of a two-road state space (models know theirs).
    param_arrays : mapping of str -> array_like, optional
        Parameters of a model given as arrays, evaluated as one batch (leading dimensions
        of :attr:`FrequencyResponse.complex`), e.g. ``{"c_sr": np.linspace(500, 3000, 20)}``.

    Returns
    -------
    FrequencyResponse
        ``.complex[output, input, frequency]``, ``.magnitude``, ``.phase`` [rad],
        ``.to_frd()``, ``.to_dict()``, ``.plot()``.

    Raises
    ------
    InputError
        Unknown signal names, a bad frequency grid (empty, negative, NaN; both or neither
        unit), a speed <= 0 or NaN, a two-road state space without ``wheelbase``.

    Examples
    --------
    >>> from motovert.frequency import frequency_response
    >>> fr = frequency_response("quarter_car", "sport", freq_hz=[0.0, 1.0],
    ...                         inputs=["road"], outputs=["z_s"])
    >>> round(float(fr.magnitude[0, 0, 0]), 12)  # static: the body follows the road
    1.0
    >>> fr = frequency_response("motorcycle", freq_hz=[1.0, 2.0], speed=20.0)
    >>> fr.input_labels
    ['road', 'force_front', 'force_rear']
    """
    plant = Plant(system_or_model, params, wheelbase=wheelbase, param_arrays=param_arrays)
    return _frequency_response(plant, _grid(freq_hz, omega), inputs, outputs, speed)


def _frequency_response(plant, f, inputs, outputs, speed):
    V = None if speed is None else check_speed(speed)
    outputs = plant.check_names(outputs, plant.outputs, "output")
    H, inputs, tau = _combined_response(plant, f, inputs, outputs, V)
    units = dict(plant.input_units)
    if plant.roads is not None:
        units.setdefault(plant.roads[2], plant.input_unit(plant.roads[2]))
    return FrequencyResponse(
        freq_hz=f, complex=H, output_labels=list(outputs),
        input_labels=list(inputs), output_units={o: plant.units[o] for o in outputs},
        input_units={i: units[i] for i in inputs}, model=plant.name, params=plant.params,
        speed=V, delay_s=tau)


def transmissibility(system_or_model, params=None, *, freq_hz=None, omega=None, speed=None,
                     outputs=None, wheelbase=None, param_arrays=None):
    """Road transmissibilities: bounce, pitch, accelerations, travel and tyre load per road.

    The frequency response from the road input(s) only (per wheel, or the single road
    ``road`` at ``speed`` with the exact wheelbase delay) to the outputs a suspension
    engineer expects: :data:`TRANSMISSIBILITY_OUTPUTS` present in the system (body bounce
    z_s [m/m], pitch theta [rad/m], body and pitch acceleration [m/s^2 / m, rad/s^2 / m],
    suspension travel [m/m], dynamic tyre load [N/m]).

    Parameters
    ----------
    system_or_model, params, freq_hz, omega, speed, wheelbase, param_arrays
        As for :func:`frequency_response`.
    outputs : list of str, optional
        Other outputs instead of the default set.

    Returns
    -------
    FrequencyResponse

    Examples
    --------
    >>> from motovert.frequency import transmissibility
    >>> tr = transmissibility("motorcycle", freq_hz=[1.0], speed=20.0)
    >>> tr.input_labels, tr.output_labels[:4]
    (['road'], ['z_s', 'theta', 'acc_s', 'acc_theta'])
    """
    plant = Plant(system_or_model, params, wheelbase=wheelbase, param_arrays=param_arrays)
    plant.require_roads()
    if outputs is None:
        outputs = [o for o in TRANSMISSIBILITY_OUTPUTS if o in plant.outputs]
        if not outputs:
            raise InputError(f"{plant.name} has none of the transmissibility outputs "
                             f"{', '.join(TRANSMISSIBILITY_OUTPUTS)}; give outputs=")
    front, rear, single = plant.roads
    pair = rear is not None
    inputs = [single] if (pair and speed is not None) else [front] + ([rear] if pair else [])
    return _frequency_response(plant, _grid(freq_hz, omega), inputs, outputs, speed)
