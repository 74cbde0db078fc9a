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
# # Frequency studies of a sports motorcycle
#
# Modes, ride on ISO 8608 random roads over speed, a vectorised damping sweep, and active
# suspension against passive, on motovert's realistic `sport` parameter set.  The full
# set of studies (every stiffness, damping and mass-ratio sweep, four controllers) is
# `analyses/frequency_studies.py`.

# %%
import matplotlib.pyplot as plt
import numpy as np

from motovert.active import compare
from motovert.comfort import weighting_magnitude
from motovert.frequency import frequency_response
from motovert.modal import modal_analysis
from motovert.models import get_model
from motovert.ride import ride_response, ride_sweep
from motovert.road import temporal_psd

bike = get_model("motorcycle")
print(modal_analysis(bike, "sport").table())

# %% [markdown]
# ## Ride over speed and road class
#
# One vectorised call: ISO 2631-1 Wk-weighted body acceleration $a_w$ on ISO 8608 classes
# A-E (geometric-mean roughness) at 5-40 m/s, the single road reaching the rear wheel one
# wheelbase later.  The variance is proportional to $G_d(n_0)$, so $a_w$ doubles from one
# class to the next.

# %%
speeds = np.arange(5.0, 40.1, 5.0)
sweep = ride_sweep(bike, "sport", speeds=speeds, road_classes="ABCDE")
print(sweep.table(outputs=["acc_s", "travel_rear"]).splitlines()[0])
print(f"{'V [m/s]':>8}" + "".join(f"{'a_w ' + c:>9}" for c in "ABCDE"))
for v, row in zip(speeds, sweep.weighted_acc_wk, strict=True):
    print(f"{v:>8.1f}" + "".join(f"{x:>9.3f}" for x in row))
fig = sweep.plot("weighted_acc_wk")

# %%
ride = ride_response(bike, "sport", road_class="C", speed=20.0)
print(f"a_w class C at 20 m/s: {ride.weighted_acc_wk:.4f} m/s^2 ({ride.comfort})")

# %% [markdown]
# ## Rear damping: comfort against road holding
#
# Twenty-five rear dampers in one batched frequency response
# (`param_arrays={"c_sr": ...}`), integrated against the road PSD at 20 m/s on class C.
# The damping that minimises $a_w$ is well below the one that minimises the rear tyre's
# load fluctuation: the classic ride/handling conflict.

# %%
sport = bike.params("sport")
c_sr = sport["c_sr"] * np.geomspace(0.25, 4.0, 25)
f = np.geomspace(0.05, 500.0, 3000)                                   # [Hz]
fr = frequency_response(bike, sport, freq_hz=f, inputs=["road"], speed=20.0,
                        outputs=["acc_s", "tire_force_rear"], param_arrays={"c_sr": c_sr})
G = temporal_psd(f, 20.0, "C")                                        # [m^2/Hz]
acc, tyre = np.abs(fr.complex[:, 0, 0, :]) ** 2 * G, np.abs(fr.complex[:, 1, 0, :]) ** 2 * G
a_w = np.sqrt(np.trapezoid(acc * weighting_magnitude("Wk", f) ** 2, f, axis=-1))
static_rear = bike.numeric(sport).static_forces["K2"]                 # [N]
ratio = np.sqrt(np.trapezoid(tyre, f, axis=-1)) / static_rear
print(f"a_w lowest at c_sr = {c_sr[np.argmin(a_w)]:.0f} N s/m, rear tyre load lowest at "
      f"c_sr = {c_sr[np.argmin(ratio)]:.0f} N s/m (nominal {sport['c_sr']:.0f})")
print(f"batched a_w at the nominal damper: {a_w[12]:.4f} m/s^2 "
      f"(ride_response {ride.weighted_acc_wk:.4f})")

# %%
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(c_sr, a_w, label="a_w (Wk) [m/s^2]")
ax.plot(c_sr, ratio * 4, label="rear tyre load RMS / static x 4 [-]")
ax.axvline(sport["c_sr"], color="0.5", ls="--", lw=0.7)
ax.set_xlabel("rear damping c_sr [N s/m]")
ax.legend()
ax.grid(True, lw=0.3)

# %% [markdown]
# ## Active suspension against passive
#
# An LQR on the two actuator forces (`motovert.active`), on the same ISO road.

# %%
result = compare(bike, "sport", "lqr", road_class="C", speed=20.0)
print(result.table())
