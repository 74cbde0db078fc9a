"""Held-out transfer functions: numeric SISO transfer functions of the touring rider bike
(ten states, coefficients over ~12 decades, damped tyres) and the symbolic quarter car with
a damped tyre, evaluated on the imaginary axis against our own complex solves."""

import numpy as np
import pytest
from references.heldout import complex_solve, params_file, quarter_car_response
from references.heldout2 import TOUR, rider_matrices

from motovert.errors import InputError
from motovert.lti import symbolic_transfer_function, transfer_function

F = np.array([0.3, 1.5, 4.0, 12.0, 40.0])
W = 2 * np.pi * F


def _bike_response(j):
    M, C, K, Er, Ev = rider_matrices(TOUR)
    return complex_solve(M, C, K, Er[None, :, j] + 1j * W[:, None] * Ev[None, :, j], W)


def test_rider_bike_numeric_transfer_functions(tmp_path_factory):
    path = str(params_file(tmp_path_factory, "motorcycle_rider", "tour", TOUR))
    v = TOUR
    X = _bike_response(0)
    ours = {"z_s": X[:, 0], "acc_r": -(W**2) * X[:, 4],
            "travel_front": X[:, 0] + v["a"] * X[:, 1] - X[:, 2]}
    for name, h in ours.items():
        G = transfer_function("motorcycle_rider", path, output=name, input="road_front")
        g = np.array([complex(G(1j * w)) for w in W])
        # polynomial evaluation of a 10th-order ss2tf against a 5x5 solve: measured 1e-12;
        # 1e-8 relative (the coefficient cleaning at 1e-9 must not bite)
        assert np.allclose(g, h, rtol=1e-8, atol=0), name
    # a damped tyre's force follows the road velocity: improper from road height, refused,
    # and proper from road velocity (H / s)
    with pytest.raises(InputError, match="road velocity"):
        transfer_function("motorcycle_rider", path, output="tire_force_rear", input="road_rear")
    X = _bike_response(1)
    h = (v["k_tr"] + 1j * W * v["c_tr"]) * (1 - X[:, 3]) / (1j * W)
    G = transfer_function("motorcycle_rider", path, output="tire_force_rear",
                          input="road_rear_vel", road="velocity")
    assert np.allclose([complex(G(1j * w)) for w in W], h, rtol=1e-8, atol=0)


def test_quarter_car_symbolic_transfer_function_with_tyre_damping():
    import sympy as sp

    v = dict(m_s=175.0, m_u=41.0, k_s=26000.0, c_s=1500.0, k_t=185000.0, c_t=650.0)
    s = sp.Symbol("s")
    ours = quarter_car_response(v, F)
    for name in ("z_s", "travel", "tire_force"):
        H = symbolic_transfer_function("quarter_car", output=name, input="road")
        assert H.free_symbols <= {s, *map(sp.Symbol, v)}
        fn = sp.lambdify(s, H.subs({sp.Symbol(k): x for k, x in v.items()}))
        # a rational function evaluated in floating point: round-off, 1e-10
        assert np.allclose([complex(fn(1j * w)) for w in W], ours[name], rtol=1e-10), name
