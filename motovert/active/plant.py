"""The plant a controller sees: measurement outputs, corners and the road-relative model.

Two views of the same linear model ``M q'' + C q' + K q = E_r r + E_v r' + E_f u``:

:func:`active_plant`
    The named :class:`control.StateSpace` of :func:`motovert.lti.state_space`
    (road displacement inputs, states ``[q, p]``) with extra measurement outputs:

    * ``vel_<x>`` [m/s] for each position output ``z_<x>`` (``vel_front``,
      ``vel_rear``, ``vel_uf``, ``vel_ur``, ``vel_s`` ...) and ``vel_theta``
      [rad/s]: absolute velocities, the skyhook / groundhook measurements;
      ``<travel>_rate`` [m/s] for the suspension travels (``travel_front_rate``);
    * ``rel_<x>`` for each coordinate: the coordinate relative to its
      road-following static position, ``e = q - S r`` with ``S = K^-1 E_r``
      (``rel_uf = z_uf - road_front``; ``rel_s``, ``rel_theta`` the body's
      heave and pitch relative to the road's chord).  With ``vel_<q>`` they are
      the full state of the LQR.

:func:`relative_model`
    The vehicle-only model in road-relative coordinates, the design model of
    the LQR and the H-infinity controllers::

        xi = [e, q'],   e = q - S r,   w = r' (road velocities [m/s])
        e'  = q' - S w
        q'' = M^-1 (-K e - C q' + E_v w + E_f u)

    Because ``K S = E_r``, the road heights drop out: the state has no road
    integrators, so it is stabilisable and detectable, and white road velocity
    (ISO 8608, waviness 2) drives it directly.  Every output that a rigid
    following of the road leaves unchanged (accelerations, suspension travel,
    tyre deflection and load) is a row ``z = C xi + D_w w + D_u u``.
"""

from dataclasses import dataclass

import control
import numpy as np

from motovert.active.corners import find_corners
from motovert.errors import InputError
from motovert.graph import state_matrix
from motovert.lti import realisation
from motovert.models import as_model

__all__ = ["Corner", "CORNERS", "corners", "active_plant", "relative_model", "RelativeModel",
           "velocity_name", "relative_name"]


@dataclass(frozen=True)
class Corner:
    """One suspension with its actuator: the signal names a controller works with.

    Attributes
    ----------
    name : str
        ``"front"``, ``"rear"`` or ``""`` (the quarter car).
    force : str
        Actuator force input [N], positive pushing body and wheel apart.
    road : str
        Road displacement input under this wheel [m].
    body, wheel : str
        Position outputs of the body above the axle and of the unsprung mass
        [m] (``wheel`` is None for a model without unsprung masses).
    travel : str
        Suspension travel output (extension positive) [m].
    damping : str
        Parameter name of this suspension's passive damping [N s/m].
    tire_stiffness, unsprung_mass : str or None
        Parameter names of the tyre stiffness [N/m] and the unsprung mass [kg].
    """

    name: str
    force: str
    road: str
    body: str
    wheel: str | None
    travel: str
    damping: str
    tire_stiffness: str | None = None
    unsprung_mass: str | None = None

    @property
    def body_vel(self):
        """Absolute body velocity above the axle [m/s] (a plant output)."""
        return velocity_name(self.body)

    @property
    def wheel_vel(self):
        """Absolute unsprung-mass velocity [m/s] (None without unsprung mass)."""
        return None if self.wheel is None else velocity_name(self.wheel)

    @property
    def tire_deflection(self):
        """Tyre deflection ``road - z_u`` [m], compression positive (a design output)."""
        return None if self.wheel is None else "tire_defl" + (f"_{self.name}" if self.name else "")


#: The actuated corners of the built-in models.
CORNERS = {
    "motorcycle": (Corner("front", "force_front", "road_front", "z_front", "z_uf", "travel_front",
                          "c_sf", "k_tf", "m_uf"),
                   Corner("rear", "force_rear", "road_rear", "z_rear", "z_ur", "travel_rear",
                          "c_sr", "k_tr", "m_ur")),
    "quarter_car": (Corner("", "force", "road", "z_s", "z_u", "travel", "c_s", "k_t", "m_u"),),
    "half_car": (Corner("front", "force_front", "road_front", "z_front", None, "travel_front",
                        "c_f"),
                 Corner("rear", "force_rear", "road_rear", "z_rear", None, "travel_rear", "c_r")),
}
#: The rider model has the motorcycle's corners (the rider sits on the frame, not on them).
CORNERS["motorcycle_rider"] = CORNERS["motorcycle"]
#: The in-plane bike: the actuators act along the fork axis and the shock line, in parallel
#: with them; the travels are the fork's and the shock's extensions.
CORNERS["motorcycle_inplane"] = CORNERS["motorcycle"]
#: Its rider model: the same corners (the rider sits on the frame, not on them).
CORNERS["motorcycle_inplane_rider"] = CORNERS["motorcycle"]


def corners(model):
    """The actuated corners of a model (see :class:`Corner`): the built-in models' by name,
    any other model's read off its graph (:func:`~motovert.active.corners.find_corners`)."""
    model = as_model(model)
    if model.name in CORNERS:  # a built-in (user models may not take their names)
        return CORNERS[model.name]
    return find_corners(model, Corner)


def _suffix(name):
    return name[2:] if name.startswith("z_") else name


def velocity_name(position):
    """Name of the rate of a position output: ``z_uf -> vel_uf``, ``travel -> travel_rate``."""
    if position.startswith("z_") or position == "theta":
        return f"vel_{_suffix(position)}"
    return f"{position}_rate"


def relative_name(coordinate):
    """Name of the road-relative coordinate output: ``z_uf -> rel_uf``."""
    return f"rel_{_suffix(coordinate)}"


def _position_rows(model, numeric):
    """Position outputs (depending on q only) as rows over q: ``{name: row}``."""
    maps = model.output_maps(numeric)
    tol = 1e-12
    rows = {}
    for i, name in enumerate(model.output_names):
        others = [maps[k][i] for k in ("qd", "qdd", "road", "road_vel", "force")]
        if all(np.all(np.abs(o) <= tol) for o in others) and np.any(maps["q"][i]):
            rows[name] = maps["q"][i]
    return rows


def _static_follow(numeric):
    """S = K^-1 E_r: the static displacement of q for unit road heights [m/m]."""
    return np.linalg.solve(numeric.K, numeric.E_road)


def active_plant(model, params=None, *, name=None):
    """The plant for controller design: all model outputs plus measurement outputs.

    Parameters
    ----------
    model : VehicleModel or str
    params : str, path, mapping or ParameterSet, optional

    Returns
    -------
    control.StateSpace
        Inputs: road displacements [m] and actuator forces [N]; outputs: the
        model's outputs, then ``vel_<x>`` (derivatives of the position outputs
        [m/s], [rad/s]) and ``rel_<q>`` (coordinates relative to the road's static
        following, see the module docstring).

    Examples
    --------
    >>> from motovert.active import active_plant
    >>> plant = active_plant("quarter_car")
    >>> [n for n in plant.output_labels if n.startswith(("vel_", "rel_"))]
    ['vel_s', 'vel_u', 'rel_s', 'rel_u']
    """
    model = as_model(model)
    numeric = model.numeric(params)
    real = realisation(model, numeric)
    n = numeric.M.shape[0]
    nr, nf = numeric.E_road.shape[1], numeric.E_force.shape[1]
    G = np.linalg.solve(numeric.M, numeric.E_road_vel)  # p = q' - G r
    rows_c, rows_d, names = [], [], []
    positions = _position_rows(model, numeric)
    for i, q in enumerate(model.coordinates):
        positions.setdefault(q, np.eye(n)[i])
    for out, row in positions.items():
        rows_c.append(np.concatenate([np.zeros(n), row]))
        rows_d.append(np.concatenate([row @ G, np.zeros(nf)]))
        names.append(velocity_name(out))
    S = _static_follow(numeric)
    for i, q in enumerate(model.coordinates):
        rows_c.append(np.concatenate([np.eye(n)[i], np.zeros(n)]))
        rows_d.append(np.concatenate([-S[i], np.zeros(nf)]))
        names.append(relative_name(q))
    C = np.vstack([real["C"], *rows_c])
    D = np.vstack([real["D"], *rows_d])
    assert D.shape[1] == nr + nf
    return control.ss(real["A"], real["B"], C, D, states=real["states"], inputs=real["inputs"],
                      outputs=real["outputs"] + names, name=name or f"{model.name}_plant")


@dataclass(frozen=True)
class RelativeModel:
    """The vehicle-only design model in road-relative coordinates (module docstring).

    Attributes
    ----------
    A : ndarray (2n, 2n)
    B_w : ndarray (2n, n_road)
        Input matrix of the road velocities [m/s].
    B_u : ndarray (2n, n_force)
        Input matrix of the actuator forces [N].
    states : list of str
        ``rel_<q>`` then ``vel_<q>``: also the names of the plant outputs that
        measure them (see :func:`active_plant`).
    disturbances, forces : list of str
        ``<road>_vel`` and the force input names.
    """

    model: object
    A: np.ndarray
    B_w: np.ndarray
    B_u: np.ndarray
    states: list
    disturbances: list
    forces: list
    _rows: dict

    @property
    def output_names(self):
        """Outputs available as rows (road-invariant ones and tyre deflections)."""
        return list(self._rows)

    def rows(self, names):
        """``(C, D_w, D_u)`` of the outputs ``names`` over ``[xi, w, u]``."""
        unknown = [n for n in names if n not in self._rows]
        if unknown:
            raise InputError(f"output(s) {', '.join(map(repr, unknown))} are not available in "
                             f"road-relative coordinates; available: {', '.join(self._rows)}")
        C, Dw, Du = (np.vstack([self._rows[n][k] for n in names]) for k in range(3))
        return C, Dw, Du

    def system(self, outputs, *, name="relative"):
        """A named StateSpace with inputs ``[<road>_vel, forces]`` and the given outputs."""
        C, Dw, Du = self.rows(outputs)
        return control.ss(self.A, np.hstack([self.B_w, self.B_u]), C, np.hstack([Dw, Du]),
                          states=self.states, inputs=self.disturbances + self.forces,
                          outputs=list(outputs), name=name)


def relative_model(model, params=None):
    """The road-relative design model of a vehicle (see the module docstring).

    Returns
    -------
    RelativeModel

    Examples
    --------
    >>> from motovert.active import relative_model
    >>> rm = relative_model("quarter_car")
    >>> rm.states, rm.disturbances, rm.forces
    (['rel_s', 'rel_u', 'vel_s', 'vel_u'], ['road_vel'], ['force'])
    """
    model = as_model(model)
    numeric = model.numeric(params)
    M, Cd, K = numeric.M, numeric.C, numeric.K
    Er, Ev, Ef = numeric.E_road, numeric.E_road_vel, numeric.E_force
    n, nr, nf = M.shape[0], Er.shape[1], Ef.shape[1]
    Minv = np.linalg.inv(M)
    S = _static_follow(numeric)
    A = state_matrix(M, Cd, K, Minv)
    Bw = np.vstack([-S, Minv @ Ev])
    Bu = np.vstack([np.zeros((n, nf)), Minv @ Ef])
    maps = model.output_maps(numeric)
    scale = 1 + max(np.abs(v).max(initial=0) for v in maps.values())
    rows = {}
    for i, out in enumerate(model.output_names):
        Yq, Yqd, Yqdd = maps["q"][i], maps["qd"][i], maps["qdd"][i]
        road_part = Yq @ S + maps["road"][i]
        # an absolute position needs the road heights: skip it.  A travel of a planar bike
        # keeps a small static part on a tilted road (the frame pitches about its held
        # forward position and the inclined fork extends: 4 % of the road difference for
        # the in-plane sport set's fork, 0.4 % for its shock): its design row is then the
        # travel from its static value on the current road
        own = np.abs(Yq).max(initial=0) + np.abs(maps["road"][i]).max(initial=0)
        if np.any(np.abs(road_part) > 1e-9 * scale + 0.05 * own):
            continue
        C = np.concatenate([Yq - Yqdd @ Minv @ K, Yqd - Yqdd @ Minv @ Cd])
        Dw = maps["road_vel"][i] + Yqdd @ Minv @ Ev
        Du = maps["force"][i] + Yqdd @ Minv @ Ef
        rows[out] = (C, Dw, Du)
    for corner in corners(model):  # a graph file's too: LQR weighs its tyre deflection
        if corner.wheel is None:
            continue
        j = model.coordinates.index(corner.wheel)
        k = model.road_inputs.index(corner.road)
        # The row is -e_j: the tyre deflection from its static value on the current road.
        # For the vertical models the wheel follows its road exactly in statics (S row =
        # unit), so this is road - z_u; a planar bike's tilted road changes the static
        # deflection a little (0.25 % of the road difference on the in-plane sport set,
        # through the geometric stiffness), which is not a dynamic deflection.
        # The row holds for any static follow S; the check only guards the CORNERS table
        # (a wheel not on this road follows it by ~0).  A soft tyre is no error: S[j, k] =
        # 1 + (static load change) / (k_t r) is 1.05 on the planar sport set with k_tf = 8
        # kN/m, 1.09 with 5 kN/m, which a tolerance of 0.05 refused.
        if S[j, k] < 0.5 or np.any(np.abs(np.delete(S[j], k)) >= 0.5):
            raise InputError(f"the {corner.wheel} wheel does not follow road {corner.road} "
                             "statically: tyre deflection is undefined")
        rows[corner.tire_deflection] = (-np.eye(2 * n)[j], np.zeros(nr), np.zeros(nf))
    states = ([relative_name(q) for q in model.coordinates]
              + [velocity_name(q) for q in model.coordinates])
    return RelativeModel(model, A, Bw, Bu, states, [f"{r}_vel" for r in model.road_inputs],
                         list(model.force_inputs), rows)
