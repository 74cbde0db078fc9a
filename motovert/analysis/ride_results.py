"""Result objects of the ride analysis, public through :mod:`motovert.analysis.ride`.

:class:`RideResult` holds one road and speed, :class:`SweepResult` a sweep over speeds
and road classes.
"""

from dataclasses import dataclass, field

import numpy as np

__all__ = ["RideResult", "SweepResult"]


@dataclass(frozen=True, eq=False)
class RideResult:
    """Random-road response of one system at one speed on one road.

    Attributes
    ----------
    model, params : str
        System name and parameter set (None for a state space).
    method : {"spectral", "lyapunov"}
    road_class : str or None
        ISO 8608 class letter (None when Gd(n0) was given as a number).
    gd_n0 : float
        Road roughness Gd(n0) [m^3] at n0 = 0.1 cycles/m.
    waviness : float
        Road waviness w [-].
    speed : float
        Forward speed V [m/s].
    delay_s : float or None
        Wheelbase delay tau [s] (None for one road).
    band_hz : (float, float)
        Integration band [Hz] (spectral; tails added outside, see ``tail_fraction``).
    rms : dict of str -> float
        RMS of each output [its unit].
    units : dict of str -> str
    weighted_acc_wk : float or None
        ISO 2631-1 Wk-weighted RMS vertical acceleration a_w [m/s^2] at the comfort point.
    comfort : str or None
        ISO 2631-1 Annex C reaction to the vector sum, the bands' overlap shown
        (``"fairly uncomfortable / uncomfortable"``).
    static_tire_load, tire_load_ratio, lift_off_probability : dict of str -> float
        Per wheel: static load [N], sigma_F / F_static [-], P(F_dyn < -F_static) [-].
    band_limited : list of str
        Outputs without a finite RMS on the road, reported for the band (spectral).
    omitted : list of str
        Outputs left out (Lyapunov: absolute displacements, infinite variance).
    tail_fraction : dict of str -> float
        Share of each variance from the analytic tails outside the band (spectral).
    pade_order : int or None
        Order of the Pade delay (Lyapunov).
    comfort_point : str or None
        The output weighted with Wk (``acc_r`` on a rider model, else ``acc_s``).
    weighted_acc_we : float or None
        We-weighted RMS pitch acceleration of the frame [rad/s^2].
    weighted_acc_total : float or None
        Vector sum ``sqrt(a_wk^2 + (0.4 m/rad a_we)^2)`` [m/s^2].
    vdv_estimated : float or None
        Estimated VDV ``1.4 a_wk T^(1/4)`` for the exposure [m/s^1.75] (an estimate).
    exposure_s : float
        Daily exposure duration T [s].
    comfort_detail : dict or None
        The full verdict (:func:`motovert.comfort.spectral_comfort`), health guidance
        included.
    lift_off_likely : dict of str -> dict
        Per wheel: ``likely`` (sigma_F / F_static >= 1/3: the linear tyre would pull
        more than 0.13 % of the time, so this linear result is not to be trusted; use
        the nonlinear simulation), ``probability``, ``load_ratio``, ``threshold_ratio``.
    freq_hz : ndarray or None
        Integration grid [Hz] (spectral).
    psd : dict of str -> ndarray
        One-sided output PSDs [unit^2/Hz] on ``freq_hz`` (spectral); also
        ``"weighted_acc_wk"`` (the Wk-weighted acceleration PSD).
    """

    model: str
    params: str | None
    method: str
    road_class: str | None
    gd_n0: float
    waviness: float
    speed: float
    delay_s: float | None
    band_hz: tuple | None
    rms: dict
    units: dict
    weighted_acc_wk: float | None
    comfort: str | None
    static_tire_load: dict
    tire_load_ratio: dict
    lift_off_probability: dict
    band_limited: list
    omitted: list
    tail_fraction: dict
    pade_order: int | None = None
    freq_hz: np.ndarray | None = field(default=None, repr=False)
    psd: dict = field(default_factory=dict, repr=False)
    comfort_point: str | None = None
    weighted_acc_we: float | None = None
    weighted_acc_total: float | None = None
    vdv_estimated: float | None = None
    exposure_s: float = 3600.0
    comfort_detail: dict | None = field(default=None, repr=False)
    lift_off_likely: dict = field(default_factory=dict)

    @property
    def valid(self):
        """False if a tyre's lift-off is likely (the linear tyre result is then invalid)."""
        return not any(v["likely"] for v in self.lift_off_likely.values())

    def to_dict(self):
        """JSON-ready dict (the ``motovert ride --json`` payload)."""
        return {
            "model": self.model, "params": self.params, "method": self.method,
            "road_class": self.road_class, "gd_n0": self.gd_n0, "waviness": self.waviness,
            "speed_m_s": self.speed, "wheelbase_delay_s": self.delay_s,
            "band_hz": None if self.band_hz is None else list(self.band_hz),
            "n_freq": None if self.freq_hz is None else int(self.freq_hz.size),
            "pade_order": self.pade_order,
            "rms": dict(self.rms), "units": dict(self.units),
            "comfort_point": self.comfort_point,
            "weighted_acc_wk": self.weighted_acc_wk, "weighted_acc_we": self.weighted_acc_we,
            "weighted_acc_total": self.weighted_acc_total, "comfort": self.comfort,
            "vdv_estimated": self.vdv_estimated, "exposure_s": self.exposure_s,
            "comfort_iso2631": None if self.comfort_detail is None else _plain(
                self.comfort_detail),
            "lift_off_likely": {k: dict(v) for k, v in self.lift_off_likely.items()},
            "valid": self.valid,
            "static_tire_load_n": dict(self.static_tire_load),
            "tire_load_ratio": dict(self.tire_load_ratio),
            "lift_off_probability": dict(self.lift_off_probability),
            "band_limited": list(self.band_limited), "omitted": list(self.omitted),
            "tail_fraction": dict(self.tail_fraction),
        }

    def table(self):
        """A readable text table of the ride metrics."""
        road = self.road_class or "Gd(n0)"
        head = (f"ride of {self.model}" + (f" ({self.params})" if self.params else "")
                + f": ISO 8608 road {road}, Gd(n0) = {self.gd_n0:.4g} m^3, "
                f"V = {self.speed:g} m/s, {self.method}")
        if self.band_hz is not None:
            head += f", band {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz"
        if self.pade_order is not None:
            head += f", Pade order {self.pade_order}"
        lines = [head, f"{'output':<20}{'RMS':>12}  unit"]
        for o, v in self.rms.items():
            note = "  (band-limited)" if o in self.band_limited else ""
            lines.append(f"{o:<20}{v:>12.4g}  {self.units.get(o, '')}{note}")
        if self.weighted_acc_wk is not None:
            lines += self._comfort_lines()
        for k, r in self.tire_load_ratio.items():
            lines.append(f"{'tyre ' + k:<20}{r:>12.4g}  sigma_F/F_static, lift-off "
                         f"probability {self.lift_off_probability[k]:.3g}")
        likely = [k for k, v in self.lift_off_likely.items() if v["likely"]]
        if likely:
            lines.append(f"WARNING: {' and '.join(likely)} tyre lift-off likely "
                         f"(sigma_F/F_static >= 1/3): this linear result assumes a tyre that "
                         f"can pull and is not valid there; simulate with --nonlinear")
        if self.omitted:
            lines.append(f"omitted (no finite variance): {', '.join(self.omitted)}")
        return "\n".join(lines)

    def _comfort_lines(self):
        point = self.comfort_point
        lines = [f"comfort at {point} (ISO 2631-1):",
                 f"{'  a_w Wk ' + point:<20}{self.weighted_acc_wk:>12.4g}  m/s^2"]
        if self.weighted_acc_we is not None:
            lines.append(f"{'  a_w We acc_theta':<20}{self.weighted_acc_we:>12.4g}  rad/s^2")
            lines.append(f"{'  vector sum':<20}{self.weighted_acc_total:>12.4g}  m/s^2 "
                         f"(k_z = 1, k_ry = 0.4 m/rad)")
        lines.append(f"{'  reaction':<20}  {self.comfort} (Annex C)")
        lines.append(f"{'  eVDV':<20}{self.vdv_estimated:>12.4g}  m/s^1.75 (estimated, "
                     f"1.4 a_w T^1/4, T = {self.exposure_s:g} s)")
        detail = self.comfort_detail or {}
        health = detail.get("health")
        if health:
            extrapolated = "" if health["within_figure"] else ", extrapolated beyond Fig. B.1"
            lines.append(f"{'  health':<20}  {health['zone']} ({health['lower']:.3g}-"
                         f"{health['upper']:.3g} m/s^2 for {self.exposure_s:g} s daily, "
                         f"Annex B{extrapolated})")
        return lines

    __str__ = table

    def plot(self, outputs=None, **kwargs):
        """Output PSDs (see :func:`motovert.plotting.ride.psd_plot`); returns the Figure."""
        from motovert.plotting.ride import psd_plot

        return psd_plot(self, outputs=outputs, **kwargs)


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Ride metrics over a grid of speeds x road classes (arrays of shape (n_speed, n_road)).

    Attributes
    ----------
    model, params : str
    speeds : ndarray, shape (n_speed,)
        Forward speeds [m/s].
    road_classes : list of str or None
        Class letters (None entries where Gd(n0) was given as numbers).
    gd_n0 : ndarray, shape (n_road,)
        Gd(n0) [m^3].
    rms : dict of str -> ndarray
        RMS of each output [its unit].
    units : dict of str -> str
    weighted_acc_wk : ndarray or None
        Wk-weighted RMS body acceleration [m/s^2].
    comfort : ndarray of str or None
        Annex C reaction to the vector sum (bands' overlap shown).
    static_tire_load : dict of str -> float
    tire_load_ratio, lift_off_probability : dict of str -> ndarray
    band_hz : (float, float)
    band_limited : list of str
    comfort_point : str or None
        The output weighted with Wk.
    weighted_acc_total : ndarray or None
        Vector sum with the We-weighted pitch (k = 0.4 m/rad) [m/s^2].
    lift_off_likely : dict of str -> ndarray of bool
        Per wheel: sigma_F / F_static >= 1/3 (the linear result is not to be trusted).
    """

    model: str
    params: str | None
    speeds: np.ndarray
    road_classes: list
    gd_n0: np.ndarray
    rms: dict
    units: dict
    weighted_acc_wk: np.ndarray | None
    comfort: np.ndarray | None
    static_tire_load: dict
    tire_load_ratio: dict
    lift_off_probability: dict
    band_hz: tuple
    band_limited: list
    comfort_point: str | None = None
    weighted_acc_total: np.ndarray | None = None
    lift_off_likely: dict = field(default_factory=dict)

    @property
    def shape(self):
        """(n_speed, n_road)."""
        return (self.speeds.size, self.gd_n0.size)

    def _road_label(self, j):
        return self.road_classes[j] or f"{self.gd_n0[j]:.3g}"

    def rows(self):
        """One dict per (speed, road): speed_m_s, road_class, gd_n0 and every metric."""
        out = []
        for i, v in enumerate(self.speeds):
            for j, g in enumerate(self.gd_n0):
                row = {"speed_m_s": float(v), "road_class": self.road_classes[j],
                       "gd_n0": float(g)}
                row.update({f"rms_{o}": float(a[i, j]) for o, a in self.rms.items()})
                if self.weighted_acc_wk is not None:
                    row["comfort_point"] = self.comfort_point
                    row["weighted_acc_wk"] = float(self.weighted_acc_wk[i, j])
                    row["weighted_acc_total"] = float(self.weighted_acc_total[i, j])
                    row["comfort"] = str(self.comfort[i, j])
                row.update({f"tire_load_ratio_{k}": float(a[i, j])
                            for k, a in self.tire_load_ratio.items()})
                row.update({f"lift_off_probability_{k}": float(a[i, j])
                            for k, a in self.lift_off_probability.items()})
                row.update({f"lift_off_likely_{k}": bool(a[i, j])
                            for k, a in self.lift_off_likely.items()})
                out.append(row)
        return out

    def to_dict(self):
        """JSON-ready dict: the axes, then each metric as nested lists [speed][road]."""
        return {
            "model": self.model, "params": self.params, "speeds_m_s": self.speeds.tolist(),
            "road_classes": list(self.road_classes), "gd_n0": self.gd_n0.tolist(),
            "band_hz": list(self.band_hz), "units": dict(self.units),
            "rms": {o: a.tolist() for o, a in self.rms.items()},
            "weighted_acc_wk": None if self.weighted_acc_wk is None
            else self.weighted_acc_wk.tolist(),
            "comfort_point": self.comfort_point,
            "weighted_acc_total": None if self.weighted_acc_total is None
            else self.weighted_acc_total.tolist(),
            "comfort": None if self.comfort is None else self.comfort.tolist(),
            "lift_off_likely": {k: a.tolist() for k, a in self.lift_off_likely.items()},
            "static_tire_load_n": dict(self.static_tire_load),
            "tire_load_ratio": {k: a.tolist() for k, a in self.tire_load_ratio.items()},
            "lift_off_probability": {k: a.tolist()
                                     for k, a in self.lift_off_probability.items()},
            "band_limited": list(self.band_limited),
        }

    def table(self, outputs=None):
        """Text table, one row per speed and road: a_w, comfort, RMS of ``outputs``, tyres."""
        if outputs is None:
            outputs = [o for o in self.rms if o.startswith(("acc_", "travel"))]
        cols = [(f"rms {o}", self.rms[o]) for o in outputs]
        if self.weighted_acc_wk is not None:
            cols.insert(0, ("a_w Wk", self.weighted_acc_wk))
            cols.insert(1, ("a_v total", self.weighted_acc_total))
        cols += [(f"F/F0 {k}", a) for k, a in self.tire_load_ratio.items()]
        cols += [(f"P lift {k}", a) for k, a in self.lift_off_probability.items()]
        width = max([12] + [len(c) + 2 for c, _ in cols])
        head = f"{'V [m/s]':>8} {'road':>6}" + "".join(f"{c:>{width}}" for c, _ in cols)
        if self.comfort is not None:
            head += "  comfort"
        lines = [f"ride sweep of {self.model}" + (f" ({self.params})" if self.params else "")
                 + f", band {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz"
                 + (f", comfort at {self.comfort_point}" if self.comfort_point else ""), head]
        for i, v in enumerate(self.speeds):
            for j in range(self.gd_n0.size):
                line = f"{v:>8.3g} {self._road_label(j):>6}" + "".join(
                    f"{a[i, j]:>{width}.4g}" for _, a in cols)
                if self.comfort is not None:
                    line += f"  {self.comfort[i, j]}"
                lines.append(line)
        return "\n".join(lines)

    __str__ = table

    def plot(self, metric="weighted_acc_wk", **kwargs):
        """A metric against speed, one line per road (see :func:`plotting.ride.sweep_plot`)."""
        from motovert.plotting.ride import sweep_plot

        return sweep_plot(self, metric=metric, **kwargs)




def _plain(value):
    """Plain JSON types of a nested verdict dict."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, np.generic):
        return value.item()
    return value
