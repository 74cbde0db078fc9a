"""Random-road ride response: output PSDs, RMS values and ride metrics on ISO 8608 roads.

Spectral method (default, exact wheelbase delay)
    A single road of displacement PSD ``G(f) = Gd(n0) n0^w V^(w-1) f^-w`` [m^2/Hz]
    (ISO 8608 seen at the speed V, :func:`~motovert.excitation.iso8608.temporal_psd`) feeds
    both wheels, the rear one delayed by ``tau = wheelbase / V``.  Each output has the
    one-sided PSD::

        S_y(f) = |H_f(j 2 pi f) + H_r(j 2 pi f) exp(-j 2 pi f tau)|^2 G(f)

    (:mod:`motovert.frequency`, exact) and the variance ``integral S_y df``, by the
    trapezoid rule on a log-spaced grid over the band ``band_hz`` (default 0.05-500 Hz,
    1000 points per decade, refined around lightly damped poles so that each resonance
    peak gets >= 4 points per half-width), plus analytic tails outside the band: near an
    edge the integrand follows a power law ``I(f) ~ I_e (f/f_e)^p`` (p measured between
    the edge and the grid point an octave inside), so the tail beyond ``f_hi`` is
    ``I_e f_hi / (-p - 1)`` and below ``f_lo`` it is ``I_e f_lo / (p + 1)``.  This makes
    the slowly converging tyre force exact: with no tyre damping its integrand tends to
    ``k_t^2 G(f)`` (p = -2), whose tail is ``k_t^2 Gd(n0) n0^2 V / f_hi``.  Above the
    band the front-rear cross term ``2 Re(H_f conj(H_r) exp(j 2 pi f tau))`` integrates
    to ``2 Re((X G)_e f_hi E_n(-j 2 pi f_hi tau))`` (E_n the exponential integral, n its
    power law): coherent for a short delay, averaging out for a long one.  An output
    whose tail diverges (p >= -1.5 above, p <= -0.5 below: the absolute displacements
    z_s, z_u ..., which follow the road at low frequency; a tyre force with tyre damping
    at high frequency) has no finite RMS on an ISO road: it is reported for the band
    without that tail and listed in ``band_limited``.  The grid resolves the delay
    ripple (period 1/tau in f) where the cross term matters if ``points_per_decade``
    exceeds ~8 f tau ln(10): the default suits V >= 1 m/s; give ``freq_hz`` otherwise.

Lyapunov method (cross-check, Pade delay)
    For w = 2 the road velocity is white noise of intensity ``W = 2 pi^2 n0^2 Gd(n0) V``
    (:func:`~motovert.excitation.iso8608.white_velocity_intensity`).  The road-displacement
    state space (with the rear delay replaced by a Pade approximant of order
    ``pade_order``) is
    ``x' = A x + B r``, ``y = C x + D r``, stable.  Driven by road velocity, the road
    heights would be integrator states whose common mode (every height shifted by a
    constant) makes the Lyapunov equation singular; it is unobservable in a *relative*
    output (acceleration, travel, pitch, tyre and suspension force: static gain
    ``H(0) = D - C A^-1 B = 0``), and removing it leaves exactly
    ``H(s) / s = C A^-1 (s I - A)^-1 B``: the velocity-driven system
    ``(A, B, C A^-1, 0)`` of the same order.  Then ``A P + P A' + W B B' = 0`` and
    ``E[y^2] = C A^-1 P A^-T C'``.  Outputs with ``H(0) != 0`` (absolute displacements)
    have infinite variance and are left out (``omitted``).  The two methods agree where
    the Pade delay is accurate (omega tau below ~2 x pade_order over the band that
    matters); for one road (the quarter car) they agree to round-off plus the spectral
    quadrature error.

Ride metrics: RMS of every output; ISO 2631-1 comfort at the comfort point (the rider's
``acc_r`` for a rider model, the CG's ``acc_s`` otherwise, or ``comfort_output``): the
Wk-weighted RMS ``a_w = sqrt(integral |Wk|^2 S_acc df)``, the We-weighted frame pitch
acceleration and their vector sum (k = 1 and 0.4 m/rad), the Annex C reaction (with the
bands' overlap), the estimated VDV ``1.4 a_w T^(1/4)`` and the Annex B health guidance
for a daily exposure T (:func:`motovert.comfort.spectral_comfort`); the dynamic
tyre-load ratio ``sigma_F / F_static`` per wheel, the Gaussian lift-off probability
``P(F_dyn < -F_static) = erfc(F_static / (sqrt(2) sigma_F)) / 2`` and the flag
``lift_off_likely`` (ratio >= 1/3, :data:`LIFT_OFF_LOAD_RATIO`): the linear tyre is
then not to be trusted.
"""

__all__ = [
    "LIFT_OFF_LOAD_RATIO",
    "DEFAULT_BAND_HZ",
    "DEFAULT_POINTS_PER_DECADE",
    "RideResult",
    "SweepResult",
    "ride_frequency_grid",
    "ride_response",
    "ride_sweep",
]

import numpy as np

from motovert._iso2631_verdicts import (
    DEFAULT_EXPOSURE_S,
    check_exposure,
    comfort_reaction,
    vector_sum,
)
from motovert._validate import check_choice
from motovert.analysis.ride_lyapunov import lyapunov_response
from motovert.analysis.ride_results import RideResult, SweepResult
from motovert.analysis.ride_setup import (
    LIFT_OFF_LOAD_RATIO,
    check_speeds,
    comfort_fields,
    lift_off_verdicts,
    road_values,
    setup_ride,
    tyre_metrics,
)
from motovert.analysis.ride_spectral import (
    DEFAULT_BAND_HZ,
    DEFAULT_POINTS_PER_DECADE,
    overflow_guard,
    ride_frequency_grid,
    spectral_sweep,
)
from motovert.analysis.weighting import weighting_magnitude
from motovert.errors import InputError
from motovert.excitation import iso8608

_METHODS = ("spectral", "lyapunov")

def ride_sweep(system_or_model, params=None, *, speeds, road_classes="ABCDEFGH", gd_n0=None,
               bound="mean", waviness=2.0, outputs=None, band_hz=DEFAULT_BAND_HZ,
               points_per_decade=DEFAULT_POINTS_PER_DECADE, freq_hz=None, wheelbase=None,
               static_loads=None, comfort_output=None):
    """Ride metrics over speeds x road classes in one vectorised spectral computation.

    The responses ``H_f``, ``H_r`` are computed once on the grid; ``|H_f|^2 + |H_r|^2`` and
    the cross term ``H_f conj(H_r)`` are combined with ``exp(j 2 pi f tau_V)`` for all
    speeds in one matrix product, and the classes enter exactly as the factor Gd(n0) of
    the variance (the PSD is proportional to it).

    Parameters
    ----------
    system_or_model : VehicleModel, str or control.StateSpace
        With road inputs ``road`` or ``road_front`` + ``road_rear`` (displacements [m], or
        ``*_vel`` road velocities [m/s]).
    params : optional
        Parameter set of a model.
    speeds : array_like
        Forward speeds V [m/s], each > 0.
    road_classes : str or sequence of str
        ISO 8608 class letters (default all, "ABCDEFGH").
    gd_n0 : array_like, optional
        Gd(n0) values [m^3] instead of classes.
    bound : {"mean", "lower", "upper"}
        Which class value (default the geometric mean, see
        :func:`~motovert.excitation.iso8608.gd_n0`).
    waviness : float
        Road waviness w [-] (ISO 8608: 2).
    outputs : list of str, optional
        Outputs (default all).
    band_hz, points_per_decade, freq_hz
        Integration grid (see :func:`ride_response`).
    wheelbase : float, optional
        Distance between the road inputs [m] of a two-road state space.
    static_loads : mapping, optional
        Static tyre loads [N] by tyre-force output or wheel name (state spaces; a model
        computes its own).
    comfort_output : str, optional
        Vertical acceleration output weighted with Wk (default the model's comfort point:
        ``acc_r`` for a rider model, else ``acc_s``).  With ``acc_theta`` among the outputs
        the vector sum adds the We-weighted pitch acceleration (k = 0.4 m/rad).

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> from motovert.ride import ride_sweep
    >>> sw = ride_sweep("quarter_car", speeds=[10.0, 20.0], road_classes="AB")
    >>> sw.shape, sw.rms["acc_s"].shape
    ((2, 2), (2, 2))
    """
    setup = setup_ride(system_or_model, params, outputs, wheelbase, static_loads, waviness,
                   comfort_output)
    V = check_speeds(speeds)
    labels, gds = road_values(road_classes, gd_n0, check_choice(bound, "road class bound",
                                                                 iso8608.BOUNDS))
    with overflow_guard(V, gds, setup.waviness, band_hz, freq_hz):
        f, _, _, rms, _, limited = spectral_sweep(setup, V, gds, band_hz, points_per_decade,
                                                   freq_hz)
        aw = rms.pop("weighted_acc_wk", None)
        awe = rms.pop("weighted_acc_we", None)
        total = None if aw is None else np.vectorize(
            lambda z, ry: vector_sum({"z": z} if ry is None else {"z": z, "ry": ry}),
            otypes=[float])(aw, awe)
        comfort = None if aw is None else np.vectorize(comfort_reaction,
                                                       otypes=[object])(total)
        loads, ratio, lift = tyre_metrics(setup, rms)
    plant = setup.plant
    return SweepResult(plant.name, plant.params, V, labels, gds, rms,
                       {o: plant.units.get(o, "") for o in rms}, aw, comfort, loads, ratio,
                       lift, (float(f[0]), float(f[-1])), limited,
                       comfort_point=None if aw is None else setup.comfort_output,
                       weighted_acc_total=total,
                       lift_off_likely={k: r >= LIFT_OFF_LOAD_RATIO for k, r in ratio.items()})


def ride_response(system_or_model, params=None, *, road_class="C", speed=20.0, gd_n0=None,
                  bound="mean", waviness=2.0, outputs=None, method="spectral",
                  band_hz=DEFAULT_BAND_HZ, points_per_decade=DEFAULT_POINTS_PER_DECADE,
                  freq_hz=None, pade_order=None, wheelbase=None,
                  static_loads=None, comfort_output=None, exposure_s=DEFAULT_EXPOSURE_S):
    """PSD and RMS of every output on an ISO 8608 road at a speed, and the ride metrics.

    Parameters
    ----------
    system_or_model : VehicleModel, str or control.StateSpace
        A model (or a built-in model's name), or a python-control system (e.g. a closed
        loop) with road inputs named ``road`` or ``road_front`` and ``road_rear``.
    params : str, path, mapping or ParameterSet, optional
        Parameter set of a model.
    road_class : str
        ISO 8608 class letter "A".."H" (default "C").
    speed : float
        Forward speed V [m/s], > 0 (default 20).
    gd_n0 : float, optional
        Gd(n0) [m^3] instead of a class.
    bound : {"mean", "lower", "upper"}
        Class value used (default the geometric mean).
    waviness : float
        Road waviness w [-] (ISO 8608: 2; the Lyapunov method needs 2).
    outputs : list of str, optional
        Outputs (default all).
    method : {"spectral", "lyapunov"}
        Spectral integration with the exact delay (default), or the Lyapunov cross-check
        with a Pade delay (see the module docstring).
    band_hz : (float, float)
        Spectral integration band [Hz] (default 0.05-500 Hz; tails added outside).
    points_per_decade : int
        Log-grid density (default 1000).
    freq_hz : array_like, optional
        A custom increasing integration grid [Hz] instead of ``band_hz``.
    pade_order : int, optional
        Order of the Pade delay of the Lyapunov method; by default the lowest order
        (at least 10) that follows the delay up to the fastest pole
        (:func:`motovert.lti.pade_order_for`).
    wheelbase : float, optional
        Distance between the road inputs [m] of a two-road state space.
    static_loads : mapping, optional
        Static tyre loads [N] by tyre-force output or wheel name (state spaces).
    comfort_output : str, optional
        Vertical acceleration output weighted with Wk, the comfort point (default the
        model's: ``acc_r`` for a rider model, else ``acc_s``).  With ``acc_theta`` among
        the outputs the vector sum adds the We-weighted pitch acceleration (k = 0.4 m/rad).
    exposure_s : float
        Daily exposure duration [s] of the estimated VDV and the ISO 2631-1 Annex B health
        guidance (default 3600).

    Returns
    -------
    RideResult

    Raises
    ------
    InputError
        Unknown road class or output, speed <= 0 or NaN, an empty or inverted band.
    UnstableSystemError
        An unstable or undamped system (no finite RMS).

    Examples
    --------
    >>> from motovert.ride import ride_response
    >>> r = ride_response("motorcycle", road_class="C", speed=20.0)
    >>> r.comfort_point, r.comfort, round(r.weighted_acc_wk, 2)
    ('acc_s', 'very uncomfortable / extremely uncomfortable', 2.06)
    >>> sorted(r.tire_load_ratio)
    ['front', 'rear']
    """
    method = check_choice(method, "ride method", _METHODS)
    exposure_s = check_exposure(exposure_s)
    setup = setup_ride(system_or_model, params, outputs, wheelbase, static_loads, waviness,
                   comfort_output)
    V = check_speeds(speed)
    if V.size != 1:
        raise InputError("ride_response takes one speed V [m/s]; use ride_sweep for many")
    bound = check_choice(bound, "road class bound", iso8608.BOUNDS)
    labels, gds = road_values(road_class, None if gd_n0 is None else [gd_n0], bound)
    if gds.size != 1:
        raise InputError("ride_response takes one road class; use ride_sweep for many")
    plant = setup.plant
    common = {"model": plant.name, "params": plant.params, "method": method,
              "road_class": labels[0], "gd_n0": float(gds[0]), "waviness": setup.waviness,
              "speed": float(V[0])}
    if method == "lyapunov":
        return lyapunov_response(setup, common, pade_order, exposure_s)
    with overflow_guard(V, gds, setup.waviness, band_hz, freq_hz):
        f, spectra, taus, rms, tail, limited = spectral_sweep(setup, V, gds, band_hz,
                                                               points_per_decade, freq_hz)
        rms = {c: float(a[0, 0]) for c, a in rms.items()}
        aw = rms.pop("weighted_acc_wk", None)
        awe = rms.pop("weighted_acc_we", None)
        loads, ratio, lift = tyre_metrics(setup, rms)
        G = gds[0] * V[0] ** (setup.waviness - 1) * spectra.g
        Hs = spectra.H_front if spectra.H_rear is None else (
            spectra.H_front + spectra.H_rear * np.exp(-2j * np.pi * f * taus[0]))
        psd = {o: np.abs(Hs[k]) ** 2 * G for k, o in enumerate(setup.outputs)}
        if aw is not None:
            psd["weighted_acc_wk"] = (psd[setup.comfort_output]
                                      * weighting_magnitude("Wk", f) ** 2)
    return RideResult(
        **common, delay_s=None if plant.roads[1] is None else float(taus[0]),
        band_hz=(float(f[0]), float(f[-1])), rms=rms,
        units={o: plant.units.get(o, "") for o in rms}, weighted_acc_wk=aw,
        static_tire_load=loads,
        tire_load_ratio={k: float(v) for k, v in ratio.items()},
        lift_off_probability={k: float(v) for k, v in lift.items()},
        band_limited=[c for c in limited if c in rms], omitted=[],
        tail_fraction={c: float(t[0]) for c, t in tail.items()}, freq_hz=f, psd=psd,
        lift_off_likely=lift_off_verdicts(ratio, lift),
        **comfort_fields(setup, aw, awe, exposure_s))
