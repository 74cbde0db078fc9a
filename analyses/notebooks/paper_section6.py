# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # The seed paper's Section 6, step by step
#
# The paper ("A New Approach for Modeling Vertical Dynamics of Motorcycles Based on Graph
# Theory") simulates its 4-DOF model with the parameters of its Table A1 and reports a
# front suspension force peak of about 1900 N, a rear one of 1300 N, a pitch of
# 0.75-0.8 deg and displacements of 21 mm (front) and -10 mm (rear).  **It does not say
# which road produced them.**  This notebook rebuilds the model from the paper's graph,
# shows why its printed matrices cannot have been simulated as printed, states a road
# input and compares.  The full study, with three candidate inputs, Table 4 and the
# figures, is `analyses/paper_section6.py`.

# %%
import control
import numpy as np
import sympy as sp

from motovert.lti import state_space
from motovert.models import get_model
from motovert.profiles import CosineBump, wheel_inputs
from motovert.simulate import simulate

bike = get_model("motorcycle")          # the Figure 2 graph, formulated once
paper = bike.params("paper")            # Table A1 exactly as printed
for key, value, unit, meaning in paper.table():
    print(f"{key:5} {value:10g} [{unit}] {meaning}")

# %% [markdown]
# ## The equations
#
# motovert derives M, C and K from the graph (tree, cutsets, circuits, terminal
# equations).  The paper's eq. (33) prints them with typos; here is the derived K, then
# the printed one in the same symbols (the paper's k_fs, k_rs, k_ft, k_rt, C_sf, C_sr are
# k_sf, k_sr, k_tf, k_tr, c_sf, c_sr).

# %%
K = bike.linear.K
K  # noqa: B018 (displayed by the notebook)

# %%
a, b, k_sf, k_sr, k_tf, k_tr, c_sf, c_sr = sp.symbols("a b k_sf k_sr k_tf k_tr c_sf c_sr")
K_printed = sp.Matrix([
    [k_sf + k_sr, k_sf * a - k_sr * b, -k_sf, -k_sr],
    [k_sf * a - k_sr * b, c_sf * a**2 + c_sr * b**2, -k_sf * a, -k_sf * b],
    [-k_sf, -k_sf * a, k_sf + k_tf, 0],
    [-k_sr, k_sr * b, 0, k_sf + k_tr]])
C_printed = sp.Matrix([
    [c_sf + c_sr, c_sf * a - c_sr * b, -c_sf, -c_sr],
    [c_sf * a - c_sr * b, c_sf * a**2 + c_sr * b**2, -c_sf * a, -c_sr * b],
    [-c_sf, -c_sf * a, -c_sr, 0],
    [-c_sr, -c_sr * b, 0, -c_sr]])
C = bike.linear.C.subs({sp.Symbol("c_tf"): 0, sp.Symbol("c_tr"): 0})   # no tyre damping
for name, printed, derived in (("K", K_printed, K), ("C", C_printed, C)):
    for i in range(4):
        for j in range(4):
            if sp.expand(printed[i, j] - derived[i, j]) != 0:
                print(f"{name}[{i}][{j}]: printed {printed[i, j]}, derived {derived[i, j]}")

# %% [markdown]
# The printed K is not symmetric and holds damping coefficients in its pitch entry.
# With Table A1 numbers, the printed matrices give an **unstable** model:

# %%
values = {sp.Symbol(k): v for k, v in bike.values(paper).items()}
M_num = np.array(bike.linear.M.xreplace(values), dtype=float)
K_num = np.array(K_printed.xreplace(values), dtype=float)
C_num = np.array(C_printed.xreplace(values), dtype=float)
A = np.block([[np.zeros((4, 4)), np.eye(4)],
              [-np.linalg.solve(M_num, K_num), -np.linalg.solve(M_num, C_num)]])
worst = np.linalg.eigvals(A).real.max()
print(f"largest real part of the printed model's eigenvalues: {worst:+.3f} 1/s")
print(f"(a response grows x{np.exp(worst):.0f} per second: not the bounded Figures 4-6)")

# %% [markdown]
# ## The road input we state
#
# Table A1 is a heavy vehicle (12.85 t sprung mass) whose modes are at 0.43-3.3 Hz, so a
# short bump is a kick: every peak is proportional to the bump's area over the speed.
# We take a (1 - cos) bump 50 mm high and 1 m long at 10 m/s, met by both wheels one
# wheelbase apart; that round size puts the front force within 3 % of the paper's 1900 N,
# and the other numbers are predictions.

# %%
bump = CosineBump(0.05, length=1.0, x0=1.0)
res = simulate(bike, paper, road=bump, speed=10.0, duration=6.0, dt=1e-3)
ours = {
    "front suspension force peak [N]": (1900.0, res.peak("susp_force_front")),
    "rear suspension force peak [N]": (1300.0, res.peak("susp_force_rear")),
    "pitch peak [deg]": (0.75, np.degrees(res.peak("theta"))),
    "front displacement max [mm]": (21.0, 1e3 * res.max("z_front")),
    "rear displacement min [mm]": (-10.0, 1e3 * res.min("z_rear")),
}
print(f"{'quantity':<34}{'paper':>8}{'motovert':>10}{'ratio':>8}")
for name, (theirs, mine) in ours.items():
    print(f"{name:<34}{theirs:>8.4g}{mine:>10.4g}{mine / theirs:>8.2f}")
print(f"front suspension force peak (input A): {res.peak('susp_force_front'):.2f} N")

# %%
fig = res.plot()  # the paper's Figures 4-6 in one: forces, pitch [deg], displacements [mm]

# %% [markdown]
# Front force, pitch and front displacement agree within about 20 %; the rear force and
# rear displacement are more than twice the paper's.  The same bump under the front
# wheel only (the rear road flat) matches the front numbers better and the rear force
# worse:

# %%
t = res.t
wheels = wheel_inputs(bump, t, speed=10.0, wheelbase=bike.wheelbase_value(paper))
sys_ = state_space(bike, paper, inputs=["road_front", "road_rear"],
                   outputs=["susp_force_front", "susp_force_rear", "theta", "z_front", "z_rear"])
y = control.forced_response(sys_, t, [wheels.road_front, np.zeros_like(t)]).outputs
print(f"front only: forces {np.abs(y[0]).max():.0f} / {np.abs(y[1]).max():.0f} N, pitch "
      f"{np.degrees(np.abs(y[2]).max()):.2f} deg, displacements {1e3 * y[3].max():.1f} / "
      f"{1e3 * y[4].min():.1f} mm")

# %% [markdown]
# No input of these shapes reproduces the paper's front/rear balance together with its
# displacements.  The paper's printed equations are unstable as printed, so its code
# differed from them in ways we cannot know; its own Table 4 swaps the front and rear
# displacements of its text.  `analyses/paper_section6.py` lists every typo, ranks three
# candidate inputs and tests two typo hypotheses.
