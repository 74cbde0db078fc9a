"""Trust in motovert.simulate: no aliasing of the road, loud lift-off in linear results, the
one harmonic road sum, the compiled integrators, the memory guard.

Independent references, each written out in this file (no motovert code in them):

* the wave-by-wave harmonic sum ``sum_i A_i cos(2 pi n_i x + phi_i)``, one cosine per wave;
* ``control.forced_response`` itself for the first-order-hold recursion;
* the quarter car ``m_s z_s'' = -f_s``, ``m_u z_u'' = f_s + max(F_0 + k_t (r - z_u) +
  c_t (r' - z_u'), 0) - F_0`` with ``f_s = k_s (z_s - z_u) + c_s (z_s' - z_u')`` and the
  static tyre load ``F_0 = (m_s + m_u) g`` (deviations from the static equilibrium), by a
  plain ``scipy.integrate.solve_ivp`` at tight tolerances;
* the tyre load computed by hand from a result's own states and road inputs.
"""

import math
import tracemalloc

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from motovert.cli import main
from motovert.errors import InputError
from motovert.lti import state_space
from motovert.models import get_model
from motovert.profiles import CosineBump, Sine
from motovert.road import harmonic_components, harmonic_profile, harmonic_sum
from motovert.simulate import (
    MAX_MEMORY,
    RandomRoad,
    road_frequency,
    simulate,
    simulate_linear,
    simulate_nonlinear,
    simulation_memory,
)
from motovert.simulate.linear import foh_response

G = 9.80665
QCAR = {"m_s": 118.0, "m_u": 22.0, "k_s": 24000.0, "c_s": 1800.0, "k_t": 190000.0,
        "c_t": 300.0}


# --------------------------------------------------------------------------- harmonic sum
def _wave_by_wave(x, n, amp, phase):
    """The old harmonic sum: one cosine (and sine) per wave, accumulated."""
    h, s = np.zeros_like(x), np.zeros_like(x)
    for ni, ai, pi in zip(n, amp, phase, strict=True):
        k = 2 * np.pi * ni
        h += ai * np.cos(k * x + pi)
        s -= ai * k * np.sin(k * x + pi)
    return h, s


@pytest.mark.parametrize("even", [True, False])
def test_vectorised_harmonic_sum_equals_the_wave_by_wave_sum(even):
    n, amp = harmonic_components("C", (0.01, 10.0), 300)
    phase = np.random.default_rng(4).uniform(0, 2 * np.pi, n.size)
    x = 20.0 * (np.arange(4001) * 1e-3) - 1.4          # a wheel at 20 m/s, 4 s, 1 kHz
    if not even:
        x = x + np.random.default_rng(5).uniform(0.0, 1e-3, x.size)
    h, s = harmonic_sum(x, n, amp, phase, slope=True)
    h_ref, s_ref = _wave_by_wave(x, n, amp, phase)
    # Both forms round the angle k x once (|k x| <= 63 rad/m * 80 m: 1.1e-12 rad on the
    # fastest waves, which carry under 1 % of the height and a tenth of the slope), so
    # 1e-12 of the peak is the rounding of the angles, not an approximation.
    assert np.max(np.abs(h - h_ref)) <= 1e-12 * np.max(np.abs(h_ref))
    assert np.max(np.abs(s - s_ref)) <= 1e-12 * np.max(np.abs(s_ref))


def test_road_module_and_random_road_use_the_one_harmonic_sum():
    x = np.linspace(-5.0, 75.0, 3001)
    road = RandomRoad("D", seed=7, n_waves=150)
    n, amp = harmonic_components("D", (0.01, 10.0), 150)
    phase = np.random.default_rng(7).uniform(0, 2 * np.pi, n.size)
    h_ref, s_ref = _wave_by_wave(x, n, amp, phase)
    # the same waves and phases, so equal to the rounding of the angles (see above)
    assert np.max(np.abs(road.height(x) - h_ref)) <= 1e-12 * np.max(np.abs(h_ref))
    assert np.max(np.abs(road.slope(x) - s_ref)) <= 1e-12 * np.max(np.abs(s_ref))
    assert np.max(np.abs(harmonic_profile(x, "D", n_waves=150, seed=7) - h_ref)) \
        <= 1e-12 * np.max(np.abs(h_ref))


# --------------------------------------------------------------------------- linear recursion
def test_modal_first_order_hold_equals_control_forced_response():
    sys = state_space(get_model("motorcycle"), "sport", road="displacement")
    t = np.arange(3001) * 1e-3
    rng = np.random.default_rng(0)
    U = np.cumsum(rng.normal(size=(sys.ninputs, t.size)), axis=1) * 1e-4
    x0 = rng.normal(size=sys.nstates) * 1e-3
    X = foh_response(np.asarray(sys.A), np.asarray(sys.B), t, U, x0)
    ref = control.forced_response(sys, t, U, initial_state=x0, squeeze=False).states
    # Same discretisation; the modal basis adds cond(V) eps rounding (cond ~ 1e2 here).
    assert np.max(np.abs(X - ref)) <= 1e-10 * np.max(np.abs(ref))


# --------------------------------------------------------------------------- aliasing
def test_998_hz_sine_is_refused_with_the_dt_needed_or_refined():
    V = 10.0
    road = Sine(0.001, wavelength=V / 998.0)           # 998 Hz at the wheel
    with pytest.raises(InputError, match=r"time step dt = 0.001 s would alias the road: "
                                         r"the sine of wavelength 0.01002 m at V = 10 m/s has "
                                         r"content up to 998 Hz.*use dt <= 0.0001002 s"):
        simulate_linear("quarter_car", QCAR, road=road, speed=V, duration=0.2, refine=False)
    res = simulate_linear("quarter_car", QCAR, road=road, speed=V, duration=0.2)
    assert res.dt == pytest.approx(1e-4) and res.info["dt_requested"] == 1e-3
    assert res.to_dict()["dt_requested"] == 1e-3
    assert "time step refined from dt = 0.001 s to 0.0001 s (dt/10)" in res.notes[0]
    assert "note: time step refined" in res.table()
    # The tyre force oscillates at 998 Hz (not at the 2 Hz alias): its spectrum peaks
    # within one bin (1 / T = 5 Hz) of 998 Hz.
    f = res["tire_force"] - res["tire_force"].mean()
    freq = np.fft.rfftfreq(f.size, res.dt)
    assert abs(freq[np.argmax(np.abs(np.fft.rfft(f)))] - 998.0) <= 5.0
    # Its amplitude is |k_t + j w c_t| A (the unsprung mass barely moves at 998 Hz:
    # |z_u / r| ~ |k_t + j w c_t| / (m_u w^2) = 2e-3), read off the samples to the 5 %
    # the 10-samples-per-period rule allows.
    late = res.t > 0.1
    w = 2 * np.pi * 998.0
    amplitude = 0.001 * math.hypot(QCAR["k_t"], w * QCAR["c_t"])
    assert np.max(np.abs(res["tire_force"][late])) == pytest.approx(amplitude, rel=0.05)


def test_short_fast_bump_between_samples_is_not_lost():
    # A 1 cm bump from x = 5 mm at 20 m/s lies between the samples x = 0 and 2 cm of
    # dt = 1 ms: sampled as is, the road and every output would be zero.
    road = CosineBump(0.005, 0.01, x0=0.005)
    assert road_frequency(road, 20.0)[0] == pytest.approx(2000.0)
    with pytest.raises(InputError, match=r"use dt <= 5e-05 s"):
        simulate_linear("quarter_car", QCAR, road=road, speed=20.0, duration=0.05,
                        refine=False)
    res = simulate_linear("quarter_car", QCAR, road=road, speed=20.0, duration=0.05)
    assert res.dt == pytest.approx(5e-5)
    # 10 samples over the bump: its peak is read to (2 pi / 10)^2 / 8 = 5 %.
    assert np.max(res.inputs["road"]) == pytest.approx(0.005, rel=0.05)
    assert res.peak("tire_force") > 0.0


def _qcar_reference(t, profile, speed, p=QCAR, unilateral=False):
    """The quarter car written out by hand (see the module notes), tight solve_ivp, over
    a 1 - cos bump ``profile`` (its formula written out here too)."""
    ms, mu, ks, cs, kt, ct = (p[k] for k in ("m_s", "m_u", "k_s", "c_s", "k_t", "c_t"))
    F0 = (ms + mu) * G
    h, length, x0 = profile.h, profile.length, profile.x0
    kb = 2 * math.pi / length

    def road(time):
        s = speed * time - x0
        if 0.0 <= s < length:
            return 0.5 * h * (1 - math.cos(kb * s)), speed * 0.5 * h * kb * math.sin(kb * s)
        return 0.0, 0.0

    def rhs(time, y):
        zs, zu, vs, vu = y
        r, rd = road(time)
        fs = ks * (zs - zu) + cs * (vs - vu)
        ft = F0 + kt * (r - zu) + ct * (rd - vu)
        if unilateral:
            ft = max(ft, 0.0)
        return [vs, vu, -fs / ms, (fs + ft - F0) / mu]

    # the bump's ends and the lift-off corners are found by the error control; the steps
    # stay below a tenth of the bump (t_bump = L / V)
    sol = solve_ivp(rhs, (t[0], t[-1]), [0.0, 0.0, 0.0, 0.0], t_eval=t, method="DOP853",
                    rtol=1e-11, atol=1e-14, max_step=0.1 * length / speed)
    zs, zu, vs, vu = sol.y
    r = profile.height(speed * t)
    rd = speed * profile.slope(speed * t)
    ft = kt * (r - zu) + ct * (rd - vu)
    if unilateral:
        ft = np.maximum(F0 + ft, 0.0) - F0
    return {"z_s": zs, "z_u": zu, "tire_force": ft}


def test_fast_bump_peak_tyre_force_is_right_after_refinement():
    # A 0.1 m, 0.5 m bump at 100 m/s lasts 5 ms: 5 samples of dt = 1 ms, which read the
    # peak tyre force 35 % low.  Its content V / L = 200 Hz needs dt <= 0.5 ms.
    road, V = CosineBump(0.1, 0.5, x0=0.3), 100.0
    with pytest.raises(InputError, match=r"the bump of length 0.5 m at V = 100 m/s has "
                                         r"content up to 200 Hz.*use dt <= 0.0005 s"):
        simulate_linear("quarter_car", QCAR, road=road, speed=V, duration=0.03,
                        refine=False)
    res = simulate_linear("quarter_car", QCAR, road=road, speed=V, duration=0.03)
    ref = _qcar_reference(res.t, road, V)
    peak_ref = np.max(np.abs(ref["tire_force"]))
    # within the 5 % of the 10-samples-per-period rule (the hold and the sampled peak)
    assert res.peak("tire_force") == pytest.approx(peak_ref, rel=0.05)


def test_nonlinear_max_step_must_resolve_the_road():
    road = CosineBump(0.01, 0.5)                    # 20 Hz at 10 m/s: max_step <= 5 ms
    with pytest.raises(InputError, match=r"largest integration step max_step = 0.02 s would "
                                         r"step over the road.*use max_step <= 0.005 s"):
        simulate_nonlinear("quarter_car", QCAR, road=road, speed=10.0, duration=0.2,
                           max_step=0.02, refine=False)
    res = simulate_nonlinear("quarter_car", QCAR, road=road, speed=10.0, duration=0.2,
                             max_step=0.02)
    assert any("largest integration step lowered from max_step = 0.02 s to 0.005 s" in note
               for note in res.notes)


# --------------------------------------------------------------------------- validity
def test_linear_lift_off_marks_the_result_invalid_as_a_hand_check_says():
    V, road = 10.0, CosineBump(0.05, 0.5, x0=0.5)
    res = simulate_linear("quarter_car", QCAR, road=road, speed=V, duration=0.4)
    # By hand: static load (m_s + m_u) g plus the dynamic tyre force k_t (r - z_u) +
    # c_t (r' - z_u') from the result's own road inputs and states.
    load = ((QCAR["m_s"] + QCAR["m_u"]) * G
            + QCAR["k_t"] * (res.inputs["road"] - res.states["z_u"])
            + QCAR["c_t"] * (res.inputs["road_vel"] - res.states["z_u_dot"]))
    i = int(np.argmax(load < 0))
    assert i > 0 and load[i] < 0
    t_hand = res.t[i - 1] + res.dt * load[i - 1] / (load[i - 1] - load[i])
    assert not res.valid
    assert res.first_lift_off_time == pytest.approx(t_hand, abs=1e-9)
    d = res.to_dict()
    assert d["valid"] is False and d["first_lift_off_time"] == pytest.approx(t_hand, abs=1e-9)
    assert res.table().splitlines()[0].startswith(
        f"INVALID past t = {t_hand:.4f} s: a tyre would pull (total tyre load < 0, lift-off)")
    # The nonlinear simulation models the lift-off: valid, with its own first time.
    nl = simulate_nonlinear("quarter_car", QCAR, road=road, speed=V, duration=0.4)
    assert nl.valid and nl.to_dict()["valid"] is True
    assert nl.first_lift_off_time == pytest.approx(t_hand, abs=2e-3)
    small = simulate("quarter_car", QCAR, road=CosineBump(0.005, 0.5), speed=V, duration=0.4)
    assert small.valid and small.first_lift_off_time is None
    assert small.to_dict()["first_lift_off_time"] is None


def test_cli_says_in_one_line_that_the_linear_result_is_invalid(capsys):
    argv = ["simulate", "--model", "quarter_car", "--road", "bump", "--height", "0.05",
            "--speed", "10", "--duration", "0.4"]
    assert main(argv) == 0
    lines = [ln for ln in capsys.readouterr().out.splitlines() if "INVALID" in ln]
    assert len(lines) == 1 and lines[0].endswith("rerun with --nonlinear")
    assert main([*argv, "--nonlinear"]) == 0
    assert "INVALID" not in capsys.readouterr().out


# --------------------------------------------------------------------------- nonlinear fast path
@pytest.mark.parametrize("method", ["RK45", "DOP853"])
def test_compiled_nonlinear_path_equals_plain_solve_ivp_with_lift_off(method):
    V, road = 10.0, CosineBump(0.05, 0.5, x0=0.5)
    res = simulate_nonlinear("quarter_car", QCAR, road=road, speed=V, duration=0.4,
                             method=method, rtol=1e-9, atol=1e-12)
    assert res.info["method"].startswith("scipy.integrate.ode")
    assert res.lift_off                                   # the wheel does leave the road
    ref = _qcar_reference(res.t, road, V, unilateral=True)
    # Tolerance: rtol 1e-9 per step, through the lift-off kinks (where the error
    # estimate sees the max(., 0) corner) and the cubic Hermite output between steps
    # (h^4 / 384 of the state's fourth derivative): 1e-6 of the peak covers both.
    for name in ("z_s", "z_u", "tire_force"):
        assert np.max(np.abs(res[name] - ref[name])) <= 1e-6 * np.max(np.abs(ref[name]))
    loop = simulate_nonlinear("quarter_car", QCAR, road=road, speed=V, duration=0.4,
                              method=method, rtol=1e-9, atol=1e-12, solver_loop=True)
    assert loop.info["method"].startswith("scipy.integrate.solve_ivp")
    for name in ("z_s", "z_u"):
        assert np.max(np.abs(loop[name] - ref[name])) <= 1e-6 * np.max(np.abs(ref[name]))


# --------------------------------------------------------------------------- memory guard
def test_memory_guard_refuses_with_the_cap_and_estimates_from_above():
    model = get_model("quarter_car")
    with pytest.raises(InputError, match=r"the simulation would need about 4 MiB \(10001 "
                                         r"samples of T = 10 s at dt = 0.001 s\), more than "
                                         r"the cap max_memory = 1 MiB"):
        simulate_linear(model, QCAR, road=CosineBump(0.01, 0.5), speed=10.0, duration=10.0,
                        max_memory=2**20)
    assert MAX_MEMORY == 2 * 1024**3
    # The estimate bounds the memory a run really allocates (numpy reports to tracemalloc).
    road = CosineBump(0.01, 0.5)
    simulate_linear(model, QCAR, road=road, speed=10.0, duration=0.1)      # warm caches
    tracemalloc.start()
    try:
        res = simulate_linear(model, QCAR, road=road, speed=10.0, duration=20.0)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    estimate = simulation_memory(model, res.t.size)
    assert peak <= estimate <= 10 * peak
    assert math.isclose(estimate / res.t.size, simulation_memory(model, 1))


@pytest.mark.parametrize("where", ["f", "solout"])
def test_an_exception_inside_the_compiled_integrator_is_raised_not_dropped(where):
    """scipy prints and drops what the Python callbacks of its Fortran solver raise (Ctrl-C
    among it): run_compiled stops at the next step and raises it."""
    import numpy as np

    from motovert.simulate._integrate import run_compiled

    calls = []

    def f(t, y):
        if where == "f" and t > 0.5:
            raise KeyboardInterrupt
        return -y

    def solout(t, y):
        calls.append(t)
        if where == "solout" and t > 0.5:
            raise KeyboardInterrupt
        return 0

    with pytest.raises(KeyboardInterrupt):
        run_compiled(f, solout, 0.0, 10.0, np.ones(1), method="RK45", rtol=1e-8, atol=1e-10,
                     max_step=0.01)
    assert calls[-1] < 1.0  # it stopped at once, not at t = 10
