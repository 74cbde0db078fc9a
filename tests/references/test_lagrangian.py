"""Sanity checks of the independent Lagrangian references themselves."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from .lagrangian import (
    MOTORCYCLE_PARAMS,
    half_car_bounce_pitch,
    mass_chain,
    motorcycle,
    motorcycle_nonlinear_rhs,
    quarter_car,
    quarter_car_closed_forms,
    single_mass,
)

S = sp.Symbol
KEYS = ("M", "C", "K", "E_road", "E_road_vel", "E_force")

# A plausible road motorcycle (REFERENCES.md magnitudes).
MOTO = dict(
    m_s=220.0, I_y=35.0, m_uf=14.0, m_ur=20.0, a=0.65, b=0.80,
    k_sf=2.2e4, k_sr=3.0e4, c_sf=1.2e3, c_sr=1.6e3,
    k_tf=1.8e5, k_tr=2.1e5, c_tf=60.0, c_tr=80.0, g=9.81,
)  # fmt: skip


def _models():
    return {
        "single_mass": single_mass(),
        "quarter_car": quarter_car(),
        "mass_chain_1": mass_chain(1),
        "mass_chain_4": mass_chain(4),
        "half_car": half_car_bounce_pitch(),
        "motorcycle": motorcycle(),
    }


MODELS = _models()


def _random_values(mats, rng) -> dict:
    syms = set().union(*(m.free_symbols for m in mats))
    return {s: float(rng.uniform(0.5, 2.0)) for s in syms}


def _num(mat, values) -> np.ndarray:
    return np.array(mat.xreplace(values).evalf(), dtype=float)


# --------------------------------------------------------------------------------------------
# Structure
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(MODELS))
def test_shapes_and_plain_symbols(name):
    d = MODELS[name]
    n, nr, nu = len(d["q"]), len(d["road"]), len(d["force"])
    assert d["M"].shape == d["C"].shape == d["K"].shape == (n, n)
    assert d["E_road"].shape == d["E_road_vel"].shape == (n, nr)
    assert d["E_force"].shape == (n, nu)
    for key in KEYS:
        for s in d[key].free_symbols:
            assert type(s) is sp.Symbol and s == S(s.name)  # no assumptions, no dummies
        assert not d[key].atoms(sp.Function)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_symmetric_and_definite(name):
    d = MODELS[name]
    for key in ("M", "C", "K"):
        assert (d[key] - d[key].T).applyfunc(sp.expand) == sp.zeros(*d[key].shape), key
    rng = np.random.default_rng(1)
    for _ in range(5):
        values = _random_values([d[k] for k in KEYS], rng)
        m, c, k = (_num(d[key], values) for key in ("M", "C", "K"))
        assert np.linalg.eigvalsh(m).min() > 0
        assert np.linalg.eigvalsh(k).min() > 0  # every model is grounded through a spring
        assert np.linalg.eigvalsh(c).min() > -1e-12  # passive


@pytest.mark.parametrize("name", sorted(MODELS))
def test_rigid_translation_of_everything_is_force_free(name):
    """Lifting every coordinate and the road by the same amount loads no element."""
    d = MODELS[name]
    ones_q = sp.Matrix([0 if q == "theta" else 1 for q in d["q"]])
    ones_r = sp.ones(len(d["road"]), 1)
    assert (d["K"] * ones_q - d["E_road"] * ones_r).applyfunc(sp.expand) == sp.zeros(len(d["q"]), 1)
    assert (d["C"] * ones_q - d["E_road_vel"] * ones_r).applyfunc(sp.expand) == sp.zeros(
        len(d["q"]), 1
    )


def test_single_mass_exact():
    d = single_mass()
    m, k, c = S("m"), S("k"), S("c")
    assert d["q"] == ["z"] and d["road"] == ["r"] and d["force"] == ["u"]
    expected = {"M": m, "C": c, "K": k, "E_road": k, "E_road_vel": c, "E_force": 1}
    for key, val in expected.items():
        assert d[key] == sp.Matrix([[val]]), key


def test_quarter_car_inputs():
    d = quarter_car()
    assert d["q"] == ["z_s", "z_u"]
    assert d["E_road"] == sp.Matrix([0, S("k_t")])
    assert d["E_road_vel"] == sp.Matrix([0, S("c_t")])
    assert d["E_force"] == sp.Matrix([1, -1])


def test_mass_chain_two_is_a_quarter_car():
    """Chain(2) = quarter car with m_1 = m_u, k_1 = k_t, ... and the coordinates reversed."""
    ch, qc = mass_chain(2), quarter_car()
    ren = {
        S("m_1"): S("m_u"), S("m_2"): S("m_s"), S("k_1"): S("k_t"), S("k_2"): S("k_s"),
        S("c_1"): S("c_t"), S("c_2"): S("c_s"),
    }  # fmt: skip
    perm = sp.Matrix([[0, 1], [1, 0]])
    for key in ("M", "C", "K"):
        assert perm * ch[key].xreplace(ren) * perm == qc[key], key
    assert perm * ch["E_road"].xreplace(ren) == qc["E_road"]
    # the actuator pushing body and wheel apart is u_2 = u, u_1 = -u
    assert perm * ch["E_force"] * sp.Matrix([-1, 1]) == qc["E_force"]
    assert ch["q"] == ["z_1", "z_2"] and ch["force"] == ["u_1", "u_2"]


def test_motorcycle_api_and_geometry():
    d = motorcycle()
    assert d["q"] == ["z_s", "theta", "z_uf", "z_ur"]
    assert d["road"] == ["r_f", "r_r"] and d["force"] == ["u_f", "u_r"]
    nl = d["nonlinear"]
    zs, theta = nl["q"][:2]
    a, b, g, ms = S("a"), S("b"), S("g"), S("m_s")
    assert sp.cancel(sp.expand(nl["heights"]["front"] - (zs + a * sp.sin(theta)))) == 0
    assert sp.cancel(sp.expand(nl["heights"]["rear"] - (zs - b * sp.sin(theta)))) == 0
    pre = nl["preloads"]
    assert sp.cancel(sp.expand(pre["sf"] - ms * g * b / (a + b))) == 0
    assert sp.cancel(sp.expand(pre["sr"] - ms * g * a / (a + b))) == 0
    assert sp.cancel(sp.expand(pre["tf"] - pre["sf"] - S("m_uf") * g)) == 0
    assert sp.cancel(sp.expand(pre["tr"] - pre["sr"] - S("m_ur") * g)) == 0
    # a rigid pitch of body, wheels and road together loads nothing either
    th = S("th")
    q = sp.Matrix([0, th, a * th, -b * th])
    r = sp.Matrix([a * th, -b * th])
    assert (d["K"] * q - d["E_road"] * r).applyfunc(sp.expand) == sp.zeros(4, 1)
    assert (d["C"] * q - d["E_road_vel"] * r).applyfunc(sp.expand) == sp.zeros(4, 1)


def test_motorcycle_symmetric_decouples_bounce_from_pitch():
    d = motorcycle()
    a = S("a")
    same = {
        S("b"): a, S("k_sr"): S("k_sf"), S("c_sr"): S("c_sf"), S("k_tr"): S("k_tf"),
        S("c_tr"): S("c_tf"), S("m_ur"): S("m_uf"),
    }  # fmt: skip
    # coordinates [z_s, theta, (z_uf + z_ur)/2, (z_uf - z_ur)/2]; road [(r_f+r_r)/2, (r_f-r_r)/2]
    tq = sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 1, -1]])
    tr = sp.Matrix([[1, 1], [1, -1]])
    bounce, pitch = [0, 2], [1, 3]
    for key in ("M", "C", "K"):
        m = (tq.T * d[key].xreplace(same) * tq).applyfunc(sp.expand)
        assert m[0, 1] == 0, key  # bounce-pitch coupling vanishes
        assert m.extract(bounce, pitch) == sp.zeros(2, 2), key
    for key in ("E_road", "E_road_vel"):
        e = (tq.T * d[key].xreplace(same) * tr).applyfunc(sp.expand)
        assert e.extract(bounce, [1]) == sp.zeros(2, 1), key  # anti-phase road: pitch only
        assert e.extract(pitch, [0]) == sp.zeros(2, 1), key  # in-phase road: bounce only


# --------------------------------------------------------------------------------------------
# Quarter-car closed forms
# --------------------------------------------------------------------------------------------


def test_quarter_car_frequency_equation():
    cf, d = quarter_car_closed_forms(), quarter_car()
    w2 = S("w2")
    det = (d["K"] - w2 * d["M"]).det() / (S("m_s") * S("m_u"))
    assert sp.expand(det - cf["frequency_equation"].subs(cf["omega"] ** 2, w2)) == 0
    rng = np.random.default_rng(2)
    for _ in range(5):
        vals = {S("m_s"): rng.uniform(100, 400), S("m_u"): rng.uniform(10, 60),
                S("k_s"): rng.uniform(1e4, 4e4), S("k_t"): rng.uniform(1e5, 3e5)}  # fmt: skip
        lam = scipy.linalg.eigh(_num(d["K"], vals), _num(d["M"], vals), eigvals_only=True)
        for lam_i in lam:
            res = float(cf["frequency_equation"].xreplace(vals).subs(cf["omega"], np.sqrt(lam_i)))
            scale = float((vals[S("k_s")] * vals[S("k_t")]) / (vals[S("m_s")] * vals[S("m_u")]))
            assert abs(res) < 1e-10 * scale


def _quarter_car_lyapunov(values: dict):
    """Stationary covariances from the reference quarter car (c_t = 0), white road velocity."""
    d = quarter_car()
    values = {**values, S("c_t"): 0.0}
    m, c, k = (_num(d[key], values) for key in ("M", "C", "K"))
    e_r, e_rv = _num(d["E_road"], values), _num(d["E_road_vel"], values)
    assert np.allclose(e_rv, 0.0)
    # r is integrated white noise (not stationary): use x = [z_s - z_u, z_u - r, z_s', z_u'].
    # q = T p + 1 r with p = [z_s - z_u, z_u - r];  K q - E r = K T p because K 1 = E 1.
    tmat = np.array([[1.0, 1.0], [0.0, 1.0]])
    ones = np.ones((2, 1))
    assert np.allclose(k @ ones, e_r)
    minv = np.linalg.inv(m)
    a = np.block([
        [np.zeros((2, 2)), np.linalg.inv(tmat)],
        [-minv @ k @ tmat, -minv @ c],
    ])  # fmt: skip
    b = np.vstack([-np.linalg.inv(tmat) @ ones, np.zeros((2, 1))])  # input w = r'
    w = values[S("W")]
    p = scipy.linalg.solve_continuous_lyapunov(a, -w * b @ b.T)
    acc = a[2:3, :]  # z_s'' (no feedthrough from r' without tyre damping)
    travel = np.array([[1.0, 0.0, 0.0, 0.0]])
    tyre = np.array([[0.0, values[S("k_t")], 0.0, 0.0]])
    return {
        "var_body_acc": (acc @ p @ acc.T).item(),
        "var_travel": (travel @ p @ travel.T).item(),
        "var_tyre_force": (tyre @ p @ tyre.T).item(),
    }


@pytest.mark.parametrize("seed", range(4))
def test_quarter_car_variances_match_lyapunov(seed):
    rng = np.random.default_rng(seed)
    vals = {
        S("m_s"): rng.uniform(100, 400), S("m_u"): rng.uniform(10, 60),
        S("k_s"): rng.uniform(1e4, 4e4), S("c_s"): rng.uniform(5e2, 4e3),
        S("k_t"): rng.uniform(1e5, 3e5), S("W"): rng.uniform(1e-4, 1e-2),
    }  # fmt: skip
    cf = quarter_car_closed_forms()
    num = _quarter_car_lyapunov(vals)
    for key, val in num.items():
        closed = float(cf[key].xreplace(vals))
        assert closed == pytest.approx(val, rel=1e-9), key


# --------------------------------------------------------------------------------------------
# Nonlinear motorcycle
# --------------------------------------------------------------------------------------------


def _fd_jacobian(fun, x0, h):
    cols = []
    for i in range(len(x0)):
        dx = np.zeros_like(x0)
        dx[i] = h
        cols.append((fun(x0 + dx) - fun(x0 - dx)) / (2 * h))
    return np.column_stack(cols)


@pytest.mark.parametrize("unilateral", [False, True])
def test_nonlinear_rhs_linearises_to_reference(unilateral):
    """Central differences of the nonlinear rhs at q = 0 reproduce M^-1 K, M^-1 C, M^-1 E.

    Why 1e-6 is a safe tolerance: the only nonlinearity is sin/cos(theta), whose third
    derivative is O(1), so the central-difference truncation error is ~h^2 |f'''| ~ 1e-12
    relative to the O(1e3-1e4) entries; the round-off error is ~eps |f| / h where |f| is the
    size of the cancelling static terms (g and preload/m ~ 1e2 m/s^2), i.e. ~1e-16 * 1e2 / 1e-6
    ~ 1e-8 absolute.  Both are far below 1e-6 of the largest entry.  With a unilateral tyre
    the static tyre loads are positive, so max(., 0) is inactive (smooth) near q = 0.
    """
    d = motorcycle()
    vals = {S(k): MOTO[k] for k in MOTORCYCLE_PARAMS}
    m, c, k = (_num(d[key], vals) for key in ("M", "C", "K"))
    e_r, e_rv, e_u = (_num(d[key], vals) for key in ("E_road", "E_road_vel", "E_force"))
    minv = np.linalg.inv(m)
    a_ref = np.block([[np.zeros((4, 4)), np.eye(4)], [-minv @ k, -minv @ c]])

    rhs = motorcycle_nonlinear_rhs(MOTO, unilateral=unilateral)
    assert np.abs(rhs(0.0, np.zeros(8), 0.0, 0.0, 0.0, 0.0)).max() < 1e-9  # equilibrium

    h = 1e-6
    a_fd = _fd_jacobian(lambda y: rhs(0.0, y, 0.0, 0.0, 0.0, 0.0), np.zeros(8), h)
    np.testing.assert_allclose(a_fd, a_ref, rtol=0, atol=1e-6 * np.abs(a_ref).max())

    def by_input(v):  # v = [r_f, r_r, r_f', r_r', u_f, u_r]
        return rhs(0.0, np.zeros(8), v[0], v[2], v[1], v[3], u_f=v[4], u_r=v[5])[4:]

    b_fd = _fd_jacobian(by_input, np.zeros(6), h)
    b_ref = np.hstack([minv @ e_r, minv @ e_rv, minv @ e_u])
    np.testing.assert_allclose(b_fd, b_ref, rtol=0, atol=1e-6 * np.abs(b_ref).max())


def test_nonlinear_rhs_unilateral_tyre_lifts_off():
    bil = motorcycle_nonlinear_rhs(MOTO)
    uni = motorcycle_nonlinear_rhs(MOTO, unilateral=True)
    y = np.zeros(8)
    small = (1e-4, 0.0, -2e-4, 0.0)
    assert np.allclose(bil(0.0, y, *small), uni(0.0, y, *small), rtol=1e-12, atol=1e-12)
    # the road drops away by far more than the static tyre deflection: the front tyre is off
    f1 = uni(0.0, y, -0.5, 0.0, 0.0, 0.0)
    f2 = uni(0.0, y, -1.0, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(f1, f2, rtol=0, atol=1e-12)
    # the front wheel then only feels its weight and the suspension preload (which pushes down)
    p_sf = MOTO["m_s"] * MOTO["g"] * MOTO["b"] / (MOTO["a"] + MOTO["b"])
    assert f1[6] == pytest.approx(-MOTO["g"] - p_sf / MOTO["m_uf"], rel=1e-12)
    assert bil(0.0, y, -0.5, 0.0, 0.0, 0.0)[6] < f1[6]  # a bilateral tyre would pull it down


def test_nonlinear_rhs_large_pitch_matches_symbolic_forcing():
    """The numpy rhs agrees with the symbolic nonlinear equations away from q = 0."""
    d = motorcycle()
    nl = d["nonlinear"]
    rhs = motorcycle_nonlinear_rhs(MOTO)
    y = np.array([0.01, 0.3, -0.005, 0.008, 0.1, -0.4, 0.2, -0.3])
    road = (0.004, 0.05, -0.003, -0.02)  # r_f, r_f', r_r, r_r'
    values = {S(k): MOTO[k] for k in MOTORCYCLE_PARAMS} | {nl["g"]: MOTO["g"]}
    t = sp.Symbol("t")
    q, rf, rr = nl["q"], *nl["road"]
    subs = {qi.diff(t): y[4 + i] for i, qi in enumerate(q)}
    subs |= {rf.diff(t): road[1], rr.diff(t): road[3]}
    subs |= {qi: y[i] for i, qi in enumerate(q)} | {rf: road[0], rr: road[2]}
    subs |= {f: 0.0 for f in nl["force"]}
    mm = _num(nl["mass_matrix"].xreplace(values).xreplace(subs), {})
    ff = _num(nl["forcing"].xreplace(values).xreplace(subs), {}).ravel()
    np.testing.assert_allclose(rhs(0.0, y, *road)[4:], np.linalg.solve(mm, ff), rtol=1e-10)
