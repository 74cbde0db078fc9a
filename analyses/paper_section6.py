"""Section 6 of the seed paper, reproduced: Figures 4-6 and Table 4, with the road stated.

The paper (Garziad, Saka et al., "A New Approach for Modeling Vertical Dynamics of
Motorcycles Based on Graph Theory", seed/000_67f1e9ab634402bd.txt) simulates its
4-DOF model (bounce z_s, pitch theta, front and rear unsprung masses) with the
parameters of its Table A1 and reports, in Section 6:

* Figure 4: front suspension force peak about 1900 N, rear about 1300 N;
* Figure 5: pitch angle peak 0.75 deg (0.8 deg in Table 4);
* Figure 6: front displacement 21 mm, rear -10 mm;
* Table 4: those displacements and the pitch beside three other studies.

It never says what road produced them.  This script runs motovert's motorcycle
(built from the paper's Figure 2 graph) with the ``paper`` parameter set (Table A1
exactly as printed), **states its road input**, prints the paper's numbers beside
ours and writes the figures.

The road input
--------------
We give three candidates, all at 10 m/s (36 km/h), their sizes round numbers:

A. **bump, both wheels** (the input we choose): a (1 - cos) bump 50 mm high and
   1 m long, met by the front wheel and (a + b)/V = 0.30 s later by the rear one.
   Why: Section 6 reports peaks of front and rear histories over time, as a discrete
   road event gives (the figures themselves are not in our copy of the paper), and a
   road reaches both wheels, one wheelbase apart.  Why this size: with Table A1 the
   modes are at 0.43-3.3 Hz, so a 0.1 s bump is a short kick and every peak is about
   proportional to the bump's area over the speed, h L / (2 V) = 2.5 mm s; a round
   50 mm x 1 m bump at 10 m/s gives a front force peak within 3 % of the paper's
   1900 N.  That one number fixes the input's size; the other four are predictions.
B. **the same bump under the front wheel only** (the rear road flat): what a
   simulation that excites only the front wheel would give.
C. **a kerb, both wheels**: a 25 mm step with a 0.1 m ramp, the other common
   discrete road event (the size again puts the front force near 1900 N).

No input is tuned beyond that.  The candidates are ranked by the RMS of
ln(ours / paper) over the five reported numbers.

What agrees and what does not (Table A1 as printed, linear model)
-----------------------------------------------------------------
With input A the front force (1955 N against 1900 N), the pitch (0.82 deg against
0.75-0.8 deg) and the front displacement (25 mm against 21 mm) agree within about
20 %, but the rear force (2900 N against 1300 N) and the rear displacement (-24 mm
against -10 mm) are more than twice the paper's.  Input B ranks best: front force
and front displacement agree within 3 %, but the rear force is half the paper's and
the pitch 0.6 deg.  Read as the *first swing* of the body (the first extremum of
each output, as the front wheel crosses the bump, t = 0.42-0.43 s), input A gives the
paper's displacements closely: 21.1 mm front and -11.4 mm rear (pitch 0.62 deg); the
later, larger swings come once the rear wheel has crossed the bump too.  No input of
these shapes gives the paper's front/rear force balance (1900/1300 N) together with
its displacements.  Why, as far as we can tell:

1. The road is not stated, so no reproduction can be exact; only the shape of the
   response and the ratios between the numbers are testable.
2. The paper's printed equations (31)-(33) cannot have been simulated as printed
   (the typos are listed below and printed by this script): the printed K is not
   symmetric and holds damping coefficients in its pitch entry, which makes it
   indefinite; with Table A1 the printed M, C, K have a real eigenvalue of about
   +5.5 1/s, so every response would grow like exp(5.5 t) instead of the bounded
   millimetre-level histories of Figures 4-6.  Whatever the authors simulated
   differs from what they printed, and we cannot know how.  Our M, C, K are derived
   from the Figure 2 graph; this script checks them against an independent
   Lagrangian derivation (exact kinematics, linearised about the static
   equilibrium).
3. One of the typos, had it been in the authors' code, would move the balance towards
   theirs: eq. (31) uses the front tyre stiffness k_ft for both tyres; with the rear
   tyre at 116 kN/m instead of 232 kN/m input A gives front/rear forces 2590/1740 N,
   the paper's ratio (1.48 against 1.46), whereas with Table A1 as printed every
   bump 0.5-2 m long at 5-30 m/s gives a ratio of 0.6-1.0, the rear force the larger.
   (Eq. (31)'s k_sf for both suspensions
   moves it the other way.)  The script prints these as diagnostics, not as the
   reproduction.
4. The paper's own numbers disagree: Table 4 lists "our work" with rear 21 mm and
   front 10 mm, the text front 21 mm and rear -10 mm; pitch 0.8 deg in Table 4, 0.75
   deg in the text.  Table 4 also compares studies of different vehicles on
   different roads, so it is not a validation; we add our rows to it all the same.
5. Table A1 is a heavy vehicle (12.85 t sprung mass, static sags 0.3-1.3 m, damping
   ratios 0.5-3.3 %), not a motorcycle: the responses ring for a minute after the
   bump.  The nonlinear simulation (exact pitch kinematics, unilateral tyres) agrees
   with the linear one to 1e-5 here, so linearisation is not the cause.

"Displacement of the front and rear part" is read as the body's vertical
displacement above the front and rear axle (``z_front``, ``z_rear``), as the
library's figure draws it; the suspension travels are printed beside them.

Typos of the printed equations (31)-(33) (0-based indices, q = [z_s, theta, z_uf,
z_ur]; the paper's k_fs, k_rs, k_ft, k_rt, C_sf, C_sr are our k_sf, k_sr, k_tf,
k_tr, c_sf, c_sr):

* K[1][1] is printed C_sf a^2 + C_sr b^2 (damping coefficients); it is
  a^2 k_sf + b^2 k_sr.
* K is not symmetric as printed: K[1][3] = -k_fs b against K[3][1] = k_rs b; both
  are b k_sr.
* K[3][3] is printed k_fs + k_rt; it is k_sr + k_tr.
* C[2][2] and C[3][3] are printed -C_sr; they are c_sf and c_sr (positive).
* C[1][3] = C[3][1] are printed -C_sr b; they are +b c_sr.
* Eq. (31) and (32) use k_sf and C_sf for both suspensions and k_ft for both tyres,
  and write the damper forces on absolute velocities of single points.
* R = [0, 0, F_k3, k_k4] is not the road forcing (a force and a stiffness, and
  suspension forces, which are internal); the road enters through the tyres:
  E_r r = [0, 0, k_tf r_f, k_tr r_r].
* Elsewhere: eq. (26) has four rows for five left-hand entries, eq. (28) lists
  F_K3, F_K4 twice, eq. (10) repeats a row and eq. (23) writes r_T11 for r_T12.

Run::

    python analyses/paper_section6.py [--out DIR]

(default ``analyses/output/``).  It writes ``figure4_suspension_forces.png``,
``figure5_pitch.png``, ``figure6_displacements.png``, ``section6_input_A.png`` (the
library's own three-panel figure of input A) and ``section6_numbers.json``; about
10 s.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import control
import numpy as np
import sympy as sp

from motovert.lti import state_space
from motovert.models import get_model
from motovert.profiles import CosineBump, Step, wheel_inputs
from motovert.simulate import simulate

__all__ = ["PAPER", "TABLE4", "CANDIDATES", "SPEED", "DURATION", "DT", "derived_matrices",
           "lagrangian_matrices", "printed_matrices", "typos", "printed_model_poles",
           "run_candidate", "peaks", "score", "main"]

#: What Section 6 reports: (key, label, value, unit, output, statistic).
PAPER = (
    ("susp_force_front", "front suspension force peak", 1900.0, "N", "susp_force_front", "peak"),
    ("susp_force_rear", "rear suspension force peak", 1300.0, "N", "susp_force_rear", "peak"),
    ("pitch", "pitch angle peak", 0.75, "deg", "theta", "peak"),
    ("z_front", "front displacement max", 21.0, "mm", "z_front", "max"),
    ("z_rear", "rear displacement min", -10.0, "mm", "z_rear", "min"),
)

#: Table 4 of the paper: study, rear displacement [mm], front displacement [mm], pitch [deg].
TABLE4 = (
    ("Shahriar et al. [27]", 15.0, 10.0, 0.45),
    ("paper, Table 4 'our work'", 21.0, 10.0, 0.8),
    ("paper, Section 6 text", 10.0, 21.0, 0.75),
    ("Pozuelo et al. [28]", 39.0, 39.0, 0.7),
    ("Dumitriu et al. [29]", 54.0, 46.0, 1.12),
)

SPEED = 10.0      #: forward speed V [m/s] of every candidate
DURATION = 6.0    #: simulated time [s]
DT = 1e-3         #: time step [s]
X0 = 1.0          #: where the road feature starts [m] (the front wheel is at 0 at t = 0)

#: The candidate inputs: (key, label, profile, front wheel only).
CANDIDATES = (
    ("A", "bump 50 mm x 1 m, both wheels", CosineBump(0.05, 1.0, x0=X0), False),
    ("B", "bump 50 mm x 1 m, front wheel only", CosineBump(0.05, 1.0, x0=X0), True),
    ("C", "kerb 25 mm (0.1 m ramp), both wheels", Step(0.025, x0=X0, rise_length=0.1), False),
)
PRIMARY = "A"

OUTPUTS = ("susp_force_front", "susp_force_rear", "theta", "z_front", "z_rear",
           "travel_front", "travel_rear", "z_s", "tire_force_front", "tire_force_rear")
SCALE = {"N": 1.0, "deg": 180.0 / math.pi, "mm": 1e3}

_SYMBOLS = {name: sp.Symbol(name) for name in (
    "m_s I_y m_uf m_ur a b k_sf k_sr c_sf c_sr k_tf k_tr c_tf c_tr g").split()}


# --------------------------------------------------------------------------- equations
def derived_matrices(model):
    """M, C, K (sympy) of the motorcycle as motovert derives them from the graph."""
    return model.linear.M, model.linear.C, model.linear.K


def lagrangian_matrices():
    """M, C, K from an independent Lagrangian: exact rigid-body kinematics, linearised.

    Kinetic energy T, potential V (gravity, preloaded springs and tyres) and Rayleigh
    dissipation D in q = [z_s, theta, z_uf, z_ur]; the preloads solve dV/dq = 0 at
    q = 0, and M, C, K are the Hessians of T, D and V there.
    """
    s = _SYMBOLS
    q = sp.symbols("z_s theta z_uf z_ur")
    qd = sp.symbols("z_s_dot theta_dot z_uf_dot z_ur_dot")
    z_s, th, z_uf, z_ur = q
    F = sp.symbols("F_sf F_sr F_tf F_tr")
    # Extension of each spring (positive when it lengthens) with exact kinematics.
    ext = [z_s + s["a"] * sp.sin(th) - z_uf, z_s - s["b"] * sp.sin(th) - z_ur, z_uf, z_ur]
    k = [s["k_sf"], s["k_sr"], s["k_tf"], s["k_tr"]]
    c = [s["c_sf"], s["c_sr"], s["c_tf"], s["c_tr"]]
    T = sp.Rational(1, 2) * (s["m_s"] * qd[0] ** 2 + s["I_y"] * qd[1] ** 2
                             + s["m_uf"] * qd[2] ** 2 + s["m_ur"] * qd[3] ** 2)
    # A compressed spring pushing with preload F_i: V_i = -F_i e + k e^2 / 2.
    V = s["g"] * (s["m_s"] * z_s + s["m_uf"] * z_uf + s["m_ur"] * z_ur)
    V += sum(-Fi * e + ki * e ** 2 / 2 for Fi, e, ki in zip(F, ext, k, strict=True))
    rates = [sum(sp.diff(e, qi) * qdi for qi, qdi in zip(q, qd, strict=True)) for e in ext]
    D = sum(ci * r ** 2 / 2 for ci, r in zip(c, rates, strict=True))
    at0 = {x: 0 for x in (*q, *qd)}
    pre = sp.solve([sp.diff(V, qi).subs(at0) for qi in q], F, dict=True)[0]
    M = sp.hessian(T, qd).subs(at0)
    C = sp.hessian(D, qd).subs(at0)
    K = sp.hessian(V, q).subs(pre).subs(at0)
    return M, C, K


def printed_matrices():
    """The paper's printed M, C, K of eq. (33), in motovert's symbols (typos kept)."""
    s = _SYMBOLS
    a, b = s["a"], s["b"]
    kf, kr, ktf, ktr = s["k_sf"], s["k_sr"], s["k_tf"], s["k_tr"]
    cf, cr = s["c_sf"], s["c_sr"]
    M = sp.diag(s["m_s"], s["I_y"], s["m_uf"], s["m_ur"])
    K = sp.Matrix([[kf + kr, kf * a - kr * b, -kf, -kr],
                   [kf * a - kr * b, cf * a ** 2 + cr * b ** 2, -kf * a, -kf * b],
                   [-kf, -kf * a, kf + ktf, 0],
                   [-kr, kr * b, 0, kf + ktr]])
    C = sp.Matrix([[cf + cr, cf * a - cr * b, -cf, -cr],
                   [cf * a - cr * b, cf * a ** 2 + cr * b ** 2, -cf * a, -cr * b],
                   [-cf, -cf * a, -cr, 0],
                   [-cr, -cr * b, 0, -cr]])
    return M, C, K


def typos(model):
    """Entries where the printed matrices differ from the derived ones (no tyre damping).

    Returns a list of ``(matrix, i, j, printed, derived)`` with sympy expressions.
    """
    no_tyre_damping = {_SYMBOLS["c_tf"]: 0, _SYMBOLS["c_tr"]: 0}
    out = []
    for name, printed, derived in zip("MCK", printed_matrices(), derived_matrices(model),
                                      strict=True):
        derived = derived.subs(no_tyre_damping)
        for i in range(4):
            for j in range(4):
                if sp.expand(printed[i, j] - derived[i, j]) != 0:
                    out.append((name, i, j, printed[i, j], derived[i, j]))
    return out


def _numbers(matrix, values):
    sub = {sp.Symbol(k): v for k, v in values.items()}
    return np.array(matrix.xreplace(sub).evalf(), dtype=float)


def printed_model_poles(model, params="paper"):
    """Eigenvalues [1/s] of the printed M, C, K with a parameter set, and K's eigenvalues."""
    values = model.values(params)
    M, C, K = (_numbers(m, values) for m in printed_matrices())
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-Minv @ K, -Minv @ C]])
    return np.linalg.eigvals(A), np.linalg.eigvals(K)


# --------------------------------------------------------------------------- responses
def run_candidate(model, params, profile, front_only, *, speed=SPEED, duration=DURATION,
                  dt=DT):
    """Time histories ``{"t": t, output: array}`` of one candidate input (deviations).

    Both wheels: :func:`motovert.simulate.simulate` (the library's ride, rear wheel
    delayed by the wheelbase).  Front wheel only: python-control's ``forced_response``
    on the named state space with the rear road held flat.
    """
    if not front_only:
        res = simulate(model, params, road=profile, speed=speed, duration=duration, dt=dt)
        return {"t": res.t, **{o: np.asarray(res[o]) for o in OUTPUTS}}
    t = np.arange(int(round(duration / dt)) + 1) * dt
    wheels = wheel_inputs(profile, t, speed=speed, wheelbase=model.wheelbase_value(params))
    sys_ = state_space(model, params, inputs=["road_front", "road_rear"], outputs=list(OUTPUTS))
    y = control.forced_response(sys_, t, [wheels.road_front, np.zeros_like(t)]).outputs
    return {"t": t, **dict(zip(OUTPUTS, np.asarray(y), strict=True))}


def peaks(hist):
    """The paper's five numbers from time histories, in the paper's units."""
    out = {}
    for key, _, _, unit, output, stat in PAPER:
        y = hist[output] * SCALE[unit]
        out[key] = float({"peak": np.max(np.abs(y)), "max": np.max(y), "min": np.min(y)}[stat])
    for o in ("travel_front", "travel_rear"):
        out[o + "_max"] = float(1e3 * np.max(hist[o]))
        out[o + "_min"] = float(1e3 * np.min(hist[o]))
    out["z_front_peak"] = float(1e3 * np.max(np.abs(hist["z_front"])))
    out["z_rear_peak"] = float(1e3 * np.max(np.abs(hist["z_rear"])))
    return out


def first_extremum(t, y, share=0.05):
    """``(time, value)`` of the first local extremum of ``y`` larger than ``share`` of max |y|."""
    y = np.asarray(y)
    dy = np.diff(y)
    turns = np.flatnonzero(dy[:-1] * dy[1:] < 0) + 1
    big = turns[np.abs(y[turns]) > share * np.max(np.abs(y))]
    return float(t[big[0]]), float(y[big[0]])


def score(ours):
    """RMS of ln(ours / paper) over the five reported numbers (0 is a perfect match)."""
    logs = [math.log(ours[key] / value) for key, _, value, *_ in PAPER]
    return math.sqrt(sum(x * x for x in logs) / len(logs))


# --------------------------------------------------------------------------- figures
def _figures(results, out):
    import matplotlib.pyplot as plt

    paper = {key: value for key, _, value, *_ in PAPER}
    styles = {"A": "-", "B": "--", "C": ":"}
    specs = (
        ("figure4_suspension_forces.png", "Figure 4: suspension forces", "force [N]",
         (("susp_force_front", "front", 1.0), ("susp_force_rear", "rear", 1.0))),
        ("figure5_pitch.png", "Figure 5: pitch angle of the body", "pitch [deg]",
         (("theta", "pitch", SCALE["deg"]),)),
        ("figure6_displacements.png", "Figure 6: body displacement above the axles",
         "displacement [mm]", (("z_front", "front", 1e3), ("z_rear", "rear", 1e3))),
    )
    refs = {"susp_force_front": [paper["susp_force_front"]],
            "susp_force_rear": [paper["susp_force_rear"]], "theta": [paper["pitch"]],
            "z_front": [paper["z_front"]], "z_rear": [paper["z_rear"]]}
    written = []
    for filename, title, ylabel, panels in specs:
        fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.8 * len(panels) + 0.6),
                                 sharex=True, squeeze=False)
        for ax, (output, name, scale) in zip(axes[:, 0], panels, strict=True):
            for key, label, *_ in CANDIDATES:
                hist = results[key]["history"]
                ax.plot(hist["t"], hist[output] * scale, styles[key], lw=1.0,
                        label=f"{key}: {label}")
            for value in refs[output]:
                ax.axhline(value, color="k", lw=0.8, ls="-.", label="the paper's value")
            ax.set_ylabel(ylabel)
            ax.set_title(f"{name} (paper: {refs[output][0]:g} {ylabel.split('[')[1][:-1]})",
                         fontsize="medium")
            ax.grid(True, lw=0.3)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        axes[-1, 0].set_xlabel("time [s]")
        fig.suptitle(f"{title} (Table A1 'paper' set, V = {SPEED:g} m/s)", fontsize="medium")
        fig.legend(handles, labels, loc="lower center", ncol=2, fontsize="small")
        fig.tight_layout(rect=(0, 0.1 if len(panels) > 1 else 0.16, 1, 1))
        fig.savefig(out / filename, dpi=110)
        plt.close(fig)
        written.append(filename)
    return written


# --------------------------------------------------------------------------- report
def _print_table(results):
    keys = [key for key, *_ in CANDIDATES]
    print(f"{'quantity':<34}{'unit':<6}{'paper':>9}" + "".join(f"{k:>10}" for k in keys))
    for key, label, value, unit, *_ in PAPER:
        row = "".join(f"{results[k]['peaks'][key]:>10.4g}" for k in keys)
        print(f"{label:<34}{unit:<6}{value:>9.4g}{row}")
    for o, label in (("travel_front", "front suspension travel"),
                     ("travel_rear", "rear suspension travel")):
        for stat in ("max", "min"):
            row = "".join(f"{results[k]['peaks'][f'{o}_{stat}']:>10.4g}" for k in keys)
            print(f"{label + ' ' + stat:<34}{'mm':<6}{'-':>9}{row}")
    print(f"{'score: RMS of ln(ours/paper)':<40}{'':>9}"
          + "".join(f"{results[k]['score']:>10.3f}" for k in keys))
    ratios = "".join(f"{pk['susp_force_front'] / pk['susp_force_rear']:>10.3f}"
                     for pk in (results[k]["peaks"] for k in keys))
    print(f"{'front/rear force ratio':<40}{1900 / 1300:>9.3f}{ratios}")
    print("(suspension travels: extension positive, not reported by the paper; score over the "
          "five reported numbers)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "output",
                        help="folder for the figures and the JSON (default analyses/output/)")
    args = parser.parse_args(argv)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()

    bike = get_model("motorcycle")
    pset = bike.params("paper")
    print("Section 6 of the seed paper, reproduced with motovert")
    print("=" * 72)
    print(f"model: {bike.name} (the Figure 2 graph), parameters: 'paper' (Table A1 as printed)")
    print(f"wheelbase a + b = {bike.wheelbase_value(pset):.3f} m, speed V = {SPEED:g} m/s, "
          f"wheelbase delay {bike.wheelbase_value(pset) / SPEED:.4f} s")

    # -- the equations ------------------------------------------------------------------
    print("\n1. The equations: derived from the graph, checked, and the paper's printed ones")
    M, C, K = derived_matrices(bike)
    ML, CL, KL = lagrangian_matrices()
    same = all((x - y).expand() == sp.zeros(4, 4) for x, y in ((M, ML), (C, CL), (K, KL)))
    print(f"graph-derived M, C, K equal the independent Lagrangian's: {same}")
    found = typos(bike)
    print(f"entries where the printed eq. (33) differs from the derived one ({len(found)}):")
    for name, i, j, printed, derived in found:
        print(f"  {name}[{i}][{j}]: printed {sp.sstr(printed):<22} derived {sp.sstr(derived)}")
    Mp, Cp, Kp = printed_matrices()
    print(f"printed K symmetric: {Kp == Kp.T}; printed C symmetric: {Cp == Cp.T}")
    poles, k_eigs = printed_model_poles(bike, pset)
    worst = max(poles, key=lambda p: p.real)
    print(f"printed M, C, K with Table A1: eigenvalues of K {np.sort(k_eigs.real).round(0)} N/m "
          f"(indefinite), largest pole real part {worst.real:+.3f} 1/s: the printed model "
          f"is UNSTABLE (responses grow like exp({worst.real:.2f} t)), so it cannot have "
          f"produced the bounded histories of Figures 4-6")
    from motovert.modal import modal_analysis

    modes = modal_analysis(bike, pset)
    print("our model with Table A1 (stable; very lightly damped: a heavy vehicle):")
    print(modes.table())

    # -- the candidates -----------------------------------------------------------------
    print(f"\n2. Candidate road inputs at V = {SPEED:g} m/s (the paper states none)")
    results = {}
    for key, label, profile, front_only in CANDIDATES:
        hist = run_candidate(bike, pset, profile, front_only)
        pk = peaks(hist)
        results[key] = {"label": label, "road": profile.to_dict(), "front_only": front_only,
                        "history": hist, "peaks": pk, "score": score(pk)}
        print(f"  {key}: {label}: {profile!r}{' (rear road flat)' if front_only else ''}")
    print()
    _print_table(results)
    best = min(results, key=lambda k: results[k]["score"])
    primary = results[PRIMARY]["peaks"]
    print(f"\nchosen input {PRIMARY} ({results[PRIMARY]['label']}): the road reaches both "
          f"wheels, one wheelbase apart.")
    print(f"best match by the score: {best} ({results[best]['label']})")
    print(f"input {PRIMARY}: front suspension force peak {primary['susp_force_front']:.2f} N, "
          f"rear {primary['susp_force_rear']:.2f} N, pitch {primary['pitch']:.4f} deg, "
          f"front displacement {primary['z_front']:.3f} mm, rear {primary['z_rear']:.3f} mm")

    hist_a = results[PRIMARY]["history"]
    first = {o: first_extremum(hist_a["t"], hist_a[o] * SCALE[unit])
             for o, unit in (("z_front", "mm"), ("z_rear", "mm"), ("theta", "deg"),
                             ("susp_force_front", "N"), ("susp_force_rear", "N"))}
    results[PRIMARY]["first_extremum"] = first
    print(f"input {PRIMARY}, first swing (the first extremum of each output, as the front wheel "
          f"crosses the bump): front displacement {first['z_front'][1]:.2f} mm at "
          f"{first['z_front'][0]:.3f} s, rear {first['z_rear'][1]:.2f} mm at "
          f"{first['z_rear'][0]:.3f} s, pitch {first['theta'][1]:.3f} deg, front force "
          f"{first['susp_force_front'][1]:.0f} N, rear force {first['susp_force_rear'][1]:.0f} N")
    print("  (the paper's 21 / -10 mm match this first swing; its forces do not)")

    # -- checks -------------------------------------------------------------------------
    print("\n3. Checks of input A")
    a_key, _, a_profile, _ = CANDIDATES[0]
    t = results[a_key]["history"]["t"]
    wheels = wheel_inputs(a_profile, t, speed=SPEED, wheelbase=bike.wheelbase_value(pset))
    sys_ = state_space(bike, pset, inputs=["road_front", "road_rear"],
                       outputs=["susp_force_front", "theta"])
    direct = control.forced_response(sys_, t, [wheels.road_front, wheels.road_rear]).outputs
    diff = float(np.max(np.abs(direct[0] - results[a_key]["history"]["susp_force_front"])))
    print(f"simulate() against plain python-control forced_response: max |dF_front| "
          f"{diff:.2e} N")
    exact = simulate(bike, pset, road=a_profile, speed=SPEED, duration=DURATION, dt=DT,
                     nonlinear=True)
    rel = abs(exact.peak("susp_force_front") / primary["susp_force_front"] - 1)
    rel_th = abs(math.degrees(exact.peak("theta")) / primary["pitch"] - 1)
    print(f"nonlinear (exact pitch kinematics, unilateral tyres) against linear: front force "
          f"peak differs by {rel:.1e}, pitch peak by {rel_th:.1e}; lift-off: "
          f"{exact.lift_off or 'none'}")

    # -- diagnostics --------------------------------------------------------------------
    print("\n4. Diagnostics (hypotheses, NOT the reproduction): input A with a typo of eq. (31)")
    variants = (("eq. (31): k_ft for both tyres (k_tr = k_tf)", {"k_tr": pset["k_tf"]}),
                ("eq. (31): k_sf for both suspensions (k_sr = k_sf)", {"k_sr": pset["k_sf"]}))
    diagnostics = {}
    for label, change in variants:
        pk = peaks(run_candidate(bike, pset.replace(**change), a_profile, False))
        diagnostics[label] = {"change": change, "peaks": pk, "score": score(pk)}
        print(f"  {label}: forces {pk['susp_force_front']:.0f}/{pk['susp_force_rear']:.0f} N "
              f"(ratio {pk['susp_force_front'] / pk['susp_force_rear']:.2f}, paper 1.46), pitch "
              f"{pk['pitch']:.2f} deg, displacements {pk['z_front']:.1f}/{pk['z_rear']:.1f} mm, "
              f"score {score(pk):.3f}")

    grid = [(v, length) for v in (5.0, 7.5, 10.0, 15.0, 20.0, 30.0) for length in (0.5, 1.0, 2.0)]
    ratios = []
    for v, length in grid:
        res = simulate(bike, pset, road=CosineBump(0.05, length, x0=X0), speed=v,
                       duration=DURATION, dt=2e-3)
        ratios.append(res.peak("susp_force_front") / res.peak("susp_force_rear"))
    diagnostics["both_wheel_bump_force_ratio"] = {"speeds_lengths": grid, "ratios": ratios}
    print(f"  Table A1 as printed, 1-cos bumps 0.5-2 m long under both wheels at 5-30 m/s: "
          f"front/rear force ratio {min(ratios):.2f}-{max(ratios):.2f} (paper 1.46): the "
          f"speed and bump length we chose do not explain the rear force")

    # -- Table 4 ------------------------------------------------------------------------
    print("\n5. Table 4 of the paper with our rows (peak magnitudes)")
    print(f"{'study':<52}{'rear [mm]':>10}{'front [mm]':>11}{'pitch [deg]':>12}")
    for study, rear, front, pitch in TABLE4:
        print(f"{study:<52}{rear:>10.3g}{front:>11.3g}{pitch:>12.3g}")
    for key, label, *_ in CANDIDATES:
        pk = results[key]["peaks"]
        print(f"{'motovert ' + key + ': ' + label:<52}{pk['z_rear_peak']:>10.3g}"
              f"{pk['z_front_peak']:>11.3g}{pk['pitch']:>12.3g}")
    print("note: Table 4 swaps front and rear against the Section 6 text, and its pitch "
          "(0.8 deg) differs from the text's (0.75 deg).")

    # -- what differs -------------------------------------------------------------------
    print("\n6. What differs and why")
    print(f"* the road is not stated: we chose {PRIMARY}; sizes are round numbers that put the "
          "front force near 1900 N (a short bump acts as a kick: the peaks scale with "
          "h L / (2 V)).")
    print(f"* with {PRIMARY}: front force, pitch and front displacement within "
          f"{100 * max(abs(primary[k] / v - 1) for k, _, v, *_ in PAPER[:1] + PAPER[2:4]):.0f} %"
          f"; rear force x{primary['susp_force_rear'] / 1300:.2f} and rear displacement "
          f"x{primary['z_rear'] / -10:.2f} the paper's.")
    print(f"* read as the first swing, {PRIMARY} gives the paper's displacements: "
          f"{first['z_front'][1]:.1f} / {first['z_rear'][1]:.1f} mm against 21 / -10 mm.")
    print("* the printed eq. (31)-(33) are unstable with Table A1: the authors' code differed "
          "from the printed equations in ways we cannot know.")
    print("* eq. (31)'s single tyre stiffness would give the paper's front/rear force ratio "
          "(diagnostic 4), a hint, not a proof.")
    print("* Table A1 is a 12.85 t vehicle, damping ratio 0.5 %: long ringing, not a "
          "motorcycle's response (see the 'sport' set for one).")

    figures = _figures(results, out)
    fig = simulate(bike, pset, road=a_profile, speed=SPEED, duration=DURATION, dt=DT).plot()
    fig.savefig(out / "section6_input_A.png", dpi=110)
    figures.append("section6_input_A.png")
    numbers = {
        "params": "paper", "speed_m_s": SPEED, "duration_s": DURATION, "dt_s": DT,
        "paper": {key: value for key, _, value, *_ in PAPER},
        "candidates": {k: {"label": v["label"], "road": v["road"], "front_only": v["front_only"],
                           "peaks": v["peaks"], "score": v["score"],
                           **({"first_extremum": v["first_extremum"]}
                              if "first_extremum" in v else {})}
                       for k, v in results.items()},
        "primary": PRIMARY, "best": best,
        "lagrangian_check": bool(same),
        "typos": [{"matrix": n, "i": i, "j": j, "printed": sp.sstr(p), "derived": sp.sstr(d)}
                  for n, i, j, p, d in found],
        "printed_model_max_real_pole": float(worst.real),
        "nonlinear_front_force_peak_N": float(exact.peak("susp_force_front")),
        "diagnostics": diagnostics,
        "modes": modes.to_dict(),
        "figures": figures,
    }
    (out / "section6_numbers.json").write_text(json.dumps(numbers, indent=2))
    print(f"\nwrote {', '.join(figures)} and section6_numbers.json to {out}")
    print(f"done in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
