"""Frequency-domain studies of the motorcycle: speed, road, parameters, active suspension.

The studies a ride engineer runs on a vertical-dynamics model, on the realistic
``sport`` set (a road sports motorcycle with rider) unless stated:

1. **Modes** of the ``sport`` and ``paper`` sets (:func:`motovert.modal.modal_analysis`).
2. **Speed x road sweep**: ISO 2631-1 Wk-weighted body acceleration a_w, suspension
   travel and dynamic tyre-load ratio on ISO 8608 roads A-E (geometric-mean class
   values) at 5-40 m/s, in one vectorised call (:func:`motovert.ride.ride_sweep`,
   single road, exact wheelbase delay).  On a road of waviness 2 the road velocity
   is white with a level proportional to V, so every metric grows with speed, and
   doubles from one class to the next (Gd(n0) quadruples).
3. **Parameter sweeps** on an ISO class C road at 20 m/s: front and rear stiffness
   (0.5-2 x), front and rear damping (0.25-4 x) and the mass ratio m_s / m_u
   (unsprung masses 0.5-2 x).  The matrices of every variant come from one batched
   ``model.numeric(params, k_sf=array)``; the eigenfrequencies from a batched
   eigenproblem, the frequency responses from one batched
   :func:`motovert.frequency.frequency_response` (``param_arrays``), and the RMS
   values from integrating |H|^2 times the road PSD (with the analytic tail above
   the band), checked against :func:`motovert.ride.ride_response` at the nominal
   point.  The damping sweeps show the classic conflict: the damping that minimises
   a_w is not the one that minimises the tyre-load fluctuation.
4. **Passive against active**: skyhook, groundhook, LQR and H-infinity from
   :mod:`motovert.active` (:func:`motovert.active.compare`) on class C at 20 m/s, and
   the LQR loop against passive over speed (:func:`ride_sweep` of the closed loop).

Run::

    python analyses/frequency_studies.py [--out DIR]

(default ``analyses/output/``).  It writes ``speed_sweep.png``,
``sweep_<parameter>.png``, ``active_vs_passive.png`` and
``frequency_studies.json``; about 15 s.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as sla
from scipy.optimize import linear_sum_assignment

from motovert.active import active_plant, close_loop, compare, lqr_design
from motovert.comfort import weighting_magnitude
from motovert.frequency import frequency_response
from motovert.modal import MODE_NAMES, modal_analysis
from motovert.models import get_model
from motovert.ride import ride_response, ride_sweep
from motovert.road import gd_n0, temporal_psd

__all__ = ["SPEEDS", "CLASSES", "SWEEPS", "CONTROLLERS", "batched_modes", "batched_ride",
           "parameter_sweep", "main"]

SPEEDS = np.arange(5.0, 40.0 + 1e-9, 2.5)   #: speeds of the sweep [m/s]
CLASSES = "ABCDE"                              #: ISO 8608 classes of the sweep
ROAD_CLASS, SPEED = "C", 20.0                  #: road and speed of the parameter studies
N_POINTS = 25                                  #: variants per parameter sweep
#: Parameter sweeps: (name, label, {parameter: factors of its nominal value}).
SWEEPS = (
    ("k_sf", "front suspension stiffness k_sf", ("k_sf",), (0.5, 2.0)),
    ("k_sr", "rear suspension stiffness k_sr", ("k_sr",), (0.5, 2.0)),
    ("c_sf", "front suspension damping c_sf", ("c_sf",), (0.25, 4.0)),
    ("c_sr", "rear suspension damping c_sr", ("c_sr",), (0.25, 4.0)),
    ("mass_ratio", "mass ratio m_s / m_u (unsprung masses scaled)", ("m_uf", "m_ur"),
     (0.5, 2.0)),
)
CONTROLLERS = ("skyhook", "groundhook", "lqr", "hinf")
RIDE_OUTPUTS = ["acc_s", "travel_front", "travel_rear", "tire_force_front", "tire_force_rear"]
#: Integration grid of the batched ride [Hz] (the analytic tail is added above it).
FREQ_HZ = np.geomspace(0.05, 500.0, 3000)
#: ISO 2631-1 Annex C: a_w above this is "uncomfortable" (the lower bound of that range).
UNCOMFORTABLE = 0.8
#: Dynamic tyre-load ratio above which a Gaussian load lifts the tyre off > 0.13 % of the time.
LINEAR_TYRE_LIMIT = 1.0 / 3.0


# --------------------------------------------------------------------------- helpers
def batched_modes(model, numeric):
    """Undamped modes of a batch of numeric models, named like :func:`modal_analysis`.

    Returns ``{name: {"frequency_hz": array, "damping_ratio": array}}``; the damping
    ratio is the classical estimate phi' C phi / (2 omega) with mass-normalised phi
    (exact for proportional damping, close for light damping).
    """
    n = len(model.coordinates)
    M, C, K = (np.asarray(x).reshape(-1, n, n) for x in (numeric.M, numeric.C, numeric.K))
    coords = model.coordinates
    names = [MODE_NAMES.get(c, c) for c in coords]
    out = {n: {"frequency_hz": np.empty(M.shape[0]), "damping_ratio": np.empty(M.shape[0])}
           for n in names}
    for b in range(M.shape[0]):
        w2, phi = sla.eigh(K[b], M[b])
        mass = np.diag(M[b])
        energy = (mass[:, None] * phi ** 2).T  # [mode, coordinate]
        rows, cols = linear_sum_assignment(-energy / energy.sum(axis=1, keepdims=True))
        omega = np.sqrt(np.clip(w2, 0.0, None))
        zeta = np.einsum("im,ij,jm->m", phi, C[b], phi) / (2.0 * omega)
        for r, c in zip(rows, cols, strict=True):
            out[names[c]]["frequency_hz"][b] = omega[r] / (2 * np.pi)
            out[names[c]]["damping_ratio"][b] = zeta[r]
    return out


def _band_integral(integrand, f):
    """Trapezoid integral over f plus the power-law tail above f[-1] (if it decays)."""
    total = np.trapezoid(integrand, f, axis=-1)
    i1, i2 = integrand[..., -2], integrand[..., -1]
    with np.errstate(divide="ignore", invalid="ignore"):
        p = -np.log(i2 / i1) / np.log(f[-1] / f[-2])
        tail = np.where((p > 1.0) & (i2 > 0), i2 * f[-1] / (p - 1.0), 0.0)
    return total + np.nan_to_num(tail)


def batched_ride(model, params, arrays, *, road_class=ROAD_CLASS, speed=SPEED, f=FREQ_HZ):
    """Ride metrics of a batch of parameter variants on an ISO 8608 road at one speed.

    Parameters
    ----------
    model : VehicleModel
    params : str or ParameterSet
        The nominal set.
    arrays : dict of str -> ndarray
        Parameters given as arrays (one batch, broadcast together).
    road_class : str
        ISO 8608 class (its geometric mean Gd(n0)).
    speed : float
        Forward speed [m/s].
    f : ndarray
        Integration grid [Hz].

    Returns
    -------
    dict of str -> ndarray
        ``weighted_acc_wk`` [m/s^2], ``rms_<output>`` [unit], ``tire_load_ratio_front``,
        ``tire_load_ratio_rear`` [-] (RMS dynamic load over the static load).
    """
    fr = frequency_response(model, params, freq_hz=f, inputs=["road"], outputs=RIDE_OUTPUTS,
                            speed=speed, param_arrays=arrays)
    G = temporal_psd(f, speed, road_class)
    power = np.abs(fr.complex[..., :, 0, :]) ** 2 * G          # (..., n_out, n_f)
    rms = np.sqrt(_band_integral(power, f))
    aw = np.sqrt(_band_integral(power[..., 0, :] * weighting_magnitude("Wk", f) ** 2, f))
    static = model.numeric(params, **arrays).static_forces
    out = {"weighted_acc_wk": aw}
    out.update({f"rms_{o}": rms[..., i] for i, o in enumerate(RIDE_OUTPUTS)})
    out["tire_load_ratio_front"] = out["rms_tire_force_front"] / static["K1"]
    out["tire_load_ratio_rear"] = out["rms_tire_force_rear"] / static["K2"]
    return out


def parameter_sweep(model, params, names, factors):
    """One parameter sweep: the variants' values, modes and ride metrics.

    ``names`` are the parameters scaled together by ``factors`` (times nominal).
    """
    pset = model.params(params)
    arrays = {n: pset[n] * factors for n in names}
    numeric = model.numeric(pset, **arrays)
    return {"factors": factors, "values": arrays, "modes": batched_modes(model, numeric),
            "ride": batched_ride(model, pset, arrays)}


# --------------------------------------------------------------------------- studies
def study_modes(bike):
    print("1. Modes")
    out = {}
    for name in ("sport", "paper"):
        modes = modal_analysis(bike, name)
        print(modes.table())
        out[name] = modes.to_dict()
    return out


def study_speed(bike, out_dir):
    import matplotlib.pyplot as plt

    print(f"\n2. Speed x road sweep (sport): V = {SPEEDS[0]:g}-{SPEEDS[-1]:g} m/s, ISO 8608 "
          f"classes {', '.join(CLASSES)} (geometric means)")
    sweep = ride_sweep(bike, "sport", speeds=SPEEDS, road_classes=CLASSES)
    paper = ride_sweep(bike, "paper", speeds=SPEEDS, road_classes=ROAD_CLASS)
    head = f"{'V [m/s]':>8}" + "".join(f"{'a_w ' + c:>9}" for c in CLASSES)
    head += f"{'travel_r C':>12}{'F/F0 f C':>10}{'F/F0 r C':>10}{'a_w paper C':>13}"
    print("a_w [m/s^2] (ISO 2631-1 Wk), rear travel RMS [mm], tyre load ratios [-] on class C")
    print(head)
    jc = CLASSES.index(ROAD_CLASS)
    for i, v in enumerate(sweep.speeds):
        row = "".join(f"{sweep.weighted_acc_wk[i, j]:>9.3f}" for j in range(len(CLASSES)))
        row += (f"{1e3 * sweep.rms['travel_rear'][i, jc]:>12.2f}"
                f"{sweep.tire_load_ratio['front'][i, jc]:>10.3f}"
                f"{sweep.tire_load_ratio['rear'][i, jc]:>10.3f}"
                f"{paper.weighted_acc_wk[i, 0]:>13.3f}")
        print(f"{v:>8.1f}{row}")
    limits = {}
    for j, c in enumerate(CLASSES):
        above = np.flatnonzero(sweep.weighted_acc_wk[:, j] > UNCOMFORTABLE)
        limits[c] = None if above.size == 0 else float(sweep.speeds[above[0]])
    print(f"first speed with a_w > {UNCOMFORTABLE} m/s^2 ('uncomfortable', ISO 2631-1 "
          f"Annex C): " + ", ".join(f"{c}: {_limit(v)}" for c, v in limits.items()))
    for wheel in ("front", "rear"):
        over = np.flatnonzero(sweep.tire_load_ratio[wheel][:, jc] > LINEAR_TYRE_LIMIT)
        where = "nowhere" if over.size == 0 else f"from {sweep.speeds[over[0]]:g} m/s"
        lift = 0.5 * math.erfc(1.0 / (LINEAR_TYRE_LIMIT * math.sqrt(2.0)))
        print(f"class {ROAD_CLASS}, {wheel} tyre: sigma_F / F_static > {LINEAR_TYRE_LIMIT:.2f} "
              f"(lift-off more than {100 * lift:.2f} % of the time, the linear tyre no longer "
              f"valid) {where}")
    ratio = sweep.weighted_acc_wk[:, 1:] / sweep.weighted_acc_wk[:, :-1]
    print(f"a_w ratio between neighbouring classes: {ratio.min():.4f}-{ratio.max():.4f} "
          f"(sqrt(4) = 2: the variance is proportional to Gd(n0))")

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    sweep.plot("weighted_acc_wk", ax=axes[0, 0])
    for y in (0.315, 0.63, 1.0, 1.6, 2.5):
        axes[0, 0].axhline(y, color="0.6", lw=0.5, ls=":")
    sweep.plot("travel_rear", ax=axes[0, 1])
    sweep.plot("tire_load_ratio_front", ax=axes[1, 0])
    sweep.plot("tire_load_ratio_rear", ax=axes[1, 1])
    for ax in axes.flat:
        ax.title.set_fontsize("small")
    fig.suptitle("sport motorcycle on ISO 8608 roads: ride against speed", fontsize="medium")
    fig.tight_layout()
    fig.savefig(out_dir / "speed_sweep.png", dpi=110)
    plt.close(fig)
    check = ride_response(bike, "sport", road_class=ROAD_CLASS, speed=SPEED)
    i20 = int(np.argmin(np.abs(sweep.speeds - SPEED)))
    print(f"check: ride_sweep a_w(C, {SPEED:g} m/s) = {sweep.weighted_acc_wk[i20, jc]:.6f}, "
          f"ride_response {check.weighted_acc_wk:.6f} m/s^2")
    return {"speeds_m_s": sweep.speeds.tolist(), "classes": list(CLASSES),
            "weighted_acc_wk": sweep.weighted_acc_wk.tolist(),
            "paper_weighted_acc_wk_C": paper.weighted_acc_wk[:, 0].tolist(),
            "rms_travel_rear_C": sweep.rms["travel_rear"][:, jc].tolist(),
            "tire_load_ratio_front_C": sweep.tire_load_ratio["front"][:, jc].tolist(),
            "tire_load_ratio_rear_C": sweep.tire_load_ratio["rear"][:, jc].tolist(),
            "first_uncomfortable_speed_m_s": limits,
            "ride_response_weighted_acc_wk_C_20": check.weighted_acc_wk}


def _limit(v):
    if v is None:
        return f"none up to {SPEEDS[-1]:g} m/s"
    return f"{v:g} m/s" if v > SPEEDS[0] else f"already at {v:g} m/s"


def study_parameters(bike, out_dir):
    import matplotlib.pyplot as plt

    pset = bike.params("sport")
    print(f"\n3. Parameter sweeps (sport, ISO class {ROAD_CLASS} at {SPEED:g} m/s; "
          f"{N_POINTS} variants each, one batched evaluation per sweep)")
    nominal = ride_response(bike, pset, road_class=ROAD_CLASS, speed=SPEED, outputs=RIDE_OUTPUTS)
    base = batched_ride(bike, pset, {"k_sf": np.array([pset["k_sf"]])})
    base_modes = batched_modes(bike, bike.numeric(pset))
    ref_modes = modal_analysis(bike, pset)
    dev_aw = abs(float(base["weighted_acc_wk"][0]) / nominal.weighted_acc_wk - 1)
    dev_rms = max(abs(float(base[f"rms_{o}"][0]) / nominal.rms[o] - 1) for o in RIDE_OUTPUTS)
    dev_f = max(abs(base_modes[m.name]["frequency_hz"][0] / m.undamped_frequency_hz - 1)
                for m in ref_modes.modes)
    print(f"check at the nominal set: a_w {float(base['weighted_acc_wk'][0]):.5f} against "
          f"ride_response {nominal.weighted_acc_wk:.5f} m/s^2 (rel. {dev_aw:.1e}); RMS values "
          f"within {dev_rms:.1e}; frequencies against modal_analysis within {dev_f:.1e}")
    out = {"check": {"weighted_acc_wk_batched": float(base["weighted_acc_wk"][0]),
                     "weighted_acc_wk_ride_response": nominal.weighted_acc_wk,
                     "max_rel_rms": dev_rms, "max_rel_frequency": dev_f}}
    mode_names = [m.name for m in ref_modes.modes]
    for key, label, names, (lo, hi) in SWEEPS:
        factors = np.geomspace(lo, hi, N_POINTS)
        sw = parameter_sweep(bike, pset, names, factors)
        ride, modes = sw["ride"], sw["modes"]
        if key == "mass_ratio":
            x = pset["m_s"] / (sw["values"]["m_uf"] + sw["values"]["m_ur"])
            xlabel, x_nom = "m_s / (m_uf + m_ur) [-]", pset["m_s"] / (pset["m_uf"] + pset["m_ur"])
        else:
            x = sw["values"][key]
            xlabel, x_nom = f"{key} [{bike.schema[key].unit}]", pset[key]
        best = {m: float(x[int(np.argmin(ride[m]))]) for m in
                ("weighted_acc_wk", "tire_load_ratio_front", "tire_load_ratio_rear",
                 "rms_travel_rear")}
        edge = {m: int(np.argmin(ride[m])) in (0, N_POINTS - 1) for m in best}
        print(f"\n{label}: {x.min():.4g}-{x.max():.4g} (nominal {x_nom:.4g})")
        print(f"{'value':>10}" + "".join(f"{m + ' [Hz]':>15}" for m in mode_names)
              + f"{'zeta bounce':>12}{'a_w':>8}{'trav_r mm':>10}{'F/F0 f':>8}{'F/F0 r':>8}")
        for i in (0, N_POINTS // 4, N_POINTS // 2, 3 * N_POINTS // 4, N_POINTS - 1):
            print(f"{x[i]:>10.4g}"
                  + "".join(f"{modes[m]['frequency_hz'][i]:>15.3f}" for m in mode_names)
                  + f"{modes['bounce']['damping_ratio'][i]:>12.3f}"
                  + f"{ride['weighted_acc_wk'][i]:>8.3f}{1e3 * ride['rms_travel_rear'][i]:>10.2f}"
                  + f"{ride['tire_load_ratio_front'][i]:>8.3f}"
                  + f"{ride['tire_load_ratio_rear'][i]:>8.3f}")
        print("lowest in the range at: " + ", ".join(
            f"{m} {v:.4g}{' (range edge)' if edge[m] else ''}" for m, v in best.items()))

        fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
        for m in mode_names:
            axes[0].plot(x, modes[m]["frequency_hz"], label=m)
        axes[0].set_ylabel("undamped frequency [Hz]")
        axes[0].set_yscale("log")
        axes[1].plot(x, ride["weighted_acc_wk"], color="k", label="a_w (Wk)")
        axes[1].set_ylabel("a_w [m/s^2]")
        ax_t = axes[1].twinx()
        ax_t.plot(x, 1e3 * ride["rms_travel_front"], "--", label="travel front")
        ax_t.plot(x, 1e3 * ride["rms_travel_rear"], ":", label="travel rear")
        ax_t.set_ylabel("travel RMS [mm]")
        axes[2].plot(x, ride["tire_load_ratio_front"], label="front")
        axes[2].plot(x, ride["tire_load_ratio_rear"], label="rear")
        axes[2].set_ylabel("dynamic tyre load RMS / static [-]")
        for ax in axes:
            ax.axvline(x_nom, color="0.5", lw=0.6, ls="--")
            ax.set_xlabel(xlabel)
            ax.grid(True, lw=0.3)
        axes[0].legend(fontsize="x-small")
        axes[1].legend(loc="upper left", fontsize="x-small")
        ax_t.legend(loc="upper right", fontsize="x-small")
        axes[2].legend(fontsize="x-small")
        fig.suptitle(f"sport: {label} (ISO class {ROAD_CLASS}, {SPEED:g} m/s)",
                     fontsize="medium")
        fig.tight_layout()
        fig.savefig(out_dir / f"sweep_{key}.png", dpi=110)
        plt.close(fig)
        out[key] = {"x": x.tolist(), "x_nominal": float(x_nom),
                    "frequency_hz": {m: modes[m]["frequency_hz"].tolist() for m in mode_names},
                    "damping_ratio": {m: modes[m]["damping_ratio"].tolist() for m in mode_names},
                    **{m: np.asarray(v).tolist() for m, v in ride.items()},
                    "lowest_at": best}
    return out


def study_active(bike, out_dir):
    import matplotlib.pyplot as plt

    print(f"\n4. Passive against active (sport, ISO class {ROAD_CLASS} at {SPEED:g} m/s; "
          "motovert.active.compare)")
    head = (f"{'controller':<12}{'a_w':>8}{'change':>9}{'acc_s':>8}{'trav_f':>8}{'trav_r':>8}"
            f"{'F_tf':>8}{'F_tr':>8}{'u_f RMS':>9}{'u_r RMS':>9}{'u bump':>9}")
    print("RMS values: a_w, acc_s [m/s^2], travel [mm], tyre load [N], actuator force [N]")
    print(head)
    out = {}
    passive_printed = False
    for name in CONTROLLERS:
        res = compare(bike, "sport", name, road_class=ROAD_CLASS, speed=SPEED)
        if not res.stable:
            print(f"{name:<12} unstable closed loop, not analysed")
            out[name] = {"stable": False}
            continue
        p, a = res.rms("passive"), res.rms("active")
        aw_p, aw_a = res.passive_ride.weighted_acc_wk, res.active_ride.weighted_acc_wk
        if not passive_printed:
            print(f"{'passive':<12}{aw_p:>8.3f}{'':>9}{p['acc_s']:>8.3f}"
                  f"{1e3 * p['travel_front']:>8.2f}{1e3 * p['travel_rear']:>8.2f}"
                  f"{p['tire_force_front']:>8.0f}{p['tire_force_rear']:>8.0f}")
            out["passive"] = {"weighted_acc_wk": aw_p, "rms": p}
            passive_printed = True
        force = res.force_rms
        peak = max(res.force_peak.values())
        print(f"{name:<12}{aw_a:>8.3f}{100 * (aw_a / aw_p - 1):>8.1f}%{a['acc_s']:>8.3f}"
              f"{1e3 * a['travel_front']:>8.2f}{1e3 * a['travel_rear']:>8.2f}"
              f"{a['tire_force_front']:>8.0f}{a['tire_force_rear']:>8.0f}"
              f"{force['force_front']:>9.0f}{force['force_rear']:>9.0f}{peak:>9.0f}")
        out[name] = {"stable": True, "weighted_acc_wk": aw_a, "rms": a, "force_rms": force,
                     "force_peak": res.force_peak}

    # The LQR loop over speed (designed once: its gains do not depend on the road).
    design = lqr_design(bike, "sport")
    plant = active_plant(bike, "sport")
    outputs = ["acc_s", "travel_front", "travel_rear", "tire_force_front", "tire_force_rear"]
    loop = close_loop(plant, design.controller, inputs=bike.road_inputs, outputs=outputs)
    passive = ride_sweep(bike, "sport", speeds=SPEEDS, road_classes=ROAD_CLASS, outputs=outputs)
    active = ride_sweep(loop, speeds=SPEEDS, road_classes=ROAD_CLASS, outputs=outputs,
                        wheelbase=bike.wheelbase_value("sport"),
                        static_loads=passive.static_tire_load)
    gain = active.weighted_acc_wk[:, 0] / passive.weighted_acc_wk[:, 0]
    tyre = active.tire_load_ratio["rear"][:, 0] / passive.tire_load_ratio["rear"][:, 0]
    print(f"LQR against passive over speed (class {ROAD_CLASS}): a_w ratio "
          f"{gain.min():.3f}-{gain.max():.3f} over {SPEEDS[0]:g}-{SPEEDS[-1]:g} m/s; rear tyre "
          f"load ratio {tyre.min():.3f}-{tyre.max():.3f}")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    axes[0].plot(SPEEDS, passive.weighted_acc_wk[:, 0], label="passive")
    axes[0].plot(SPEEDS, active.weighted_acc_wk[:, 0], label="LQR")
    axes[0].set_ylabel("a_w (Wk) [m/s^2]")
    axes[1].plot(SPEEDS, passive.tire_load_ratio["rear"][:, 0], label="passive, rear")
    axes[1].plot(SPEEDS, active.tire_load_ratio["rear"][:, 0], label="LQR, rear")
    axes[1].plot(SPEEDS, passive.tire_load_ratio["front"][:, 0], "--", label="passive, front")
    axes[1].plot(SPEEDS, active.tire_load_ratio["front"][:, 0], "--", label="LQR, front")
    axes[1].set_ylabel("dynamic tyre load RMS / static [-]")
    for ax in axes:
        ax.set_xlabel("speed V [m/s]")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize="small")
    fig.suptitle(f"sport on ISO class {ROAD_CLASS}: LQR active suspension against passive",
                 fontsize="medium")
    fig.tight_layout()
    fig.savefig(out_dir / "active_vs_passive.png", dpi=110)
    plt.close(fig)
    out["lqr_over_speed"] = {"speeds_m_s": SPEEDS.tolist(),
                             "passive": passive.weighted_acc_wk[:, 0].tolist(),
                             "lqr": active.weighted_acc_wk[:, 0].tolist()}
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "output",
                        help="folder for the figures and the JSON (default analyses/output/)")
    args = parser.parse_args(argv)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    bike = get_model("motorcycle")
    print("Frequency-domain studies of the motorcycle with motovert")
    print("=" * 72)
    print(f"ISO 8608 class {ROAD_CLASS}: Gd(n0) = {gd_n0(ROAD_CLASS):.3g} m^3 (geometric mean)")
    numbers = {"modes": study_modes(bike)}
    numbers["speed"] = study_speed(bike, out)
    numbers["parameters"] = study_parameters(bike, out)
    numbers["active"] = study_active(bike, out)
    (out / "frequency_studies.json").write_text(json.dumps(numbers, indent=1, default=_plain))
    print(f"\nwrote the figures and frequency_studies.json to {out}")
    print(f"done in {time.perf_counter() - start:.1f} s")
    return 0


def _plain(x):
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    raise TypeError(f"not JSON serialisable: {type(x)}")


if __name__ == "__main__":
    sys.exit(main())
