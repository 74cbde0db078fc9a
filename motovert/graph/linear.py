"""Linearisation of the equations of motion and their fast numeric evaluation.

:class:`LinearModel` holds, symbolically, the linearised equations

    M q'' + C q' + K q = E_road r + E_road_vel r' + E_force u

about an operating point.  Symbolic properties (``M``, ``C``, ...) are taken at
the reference configuration q = 0, which is the static equilibrium when the
springs' preloads carry the weight (the model zoo builds its graphs that way;
``static_residual`` is then zero).  :meth:`LinearModel.evaluate` turns a set of
parameter values (or arrays of many sets at once) into numbers through
functions lambdified once per model, and linearises about the *numerically*
solved static equilibrium, so graphs without balancing preloads are exact too.
"""

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import sympy as sp

from motovert.errors import ConvergenceError, GraphError, ParameterError
from motovert.graph.elements import Body, Mass, RigidArm

__all__ = ["LinearModel", "NumericModel", "lambdify_array", "numeric_function", "state_matrix"]

# Up to this many symbolic constants, one parameter set is evaluated by substitution
# rather than by compiling a function (compiling pays off from the second or a batch call).
_SUBSTITUTE_LIMIT = 64


def lambdify_array(args, exprs):
    """Lambdify a sympy Matrix (or list) into a broadcasting numpy function.

    Returns ``f(*values) -> ndarray`` of shape ``broadcast(values).shape + matrix.shape``;
    constant entries are broadcast too (plain ``lambdify`` would leave them scalar).
    """
    matrix = sp.Matrix(exprs)
    shape = matrix.shape
    flat = list(matrix)
    raw = sp.lambdify(args, flat, modules="numpy", cse=True)

    def evaluate(*values):
        entries = np.broadcast_arrays(*raw(*values), *values) if values else raw()
        entries = entries[: len(flat)]
        out = np.stack([np.asarray(e, dtype=float) for e in entries], axis=-1)
        return out.reshape(out.shape[:-1] + shape)

    return evaluate


def state_matrix(M, C, K, Minv=None):
    """First-order state matrix ``[[0, I], [-M^-1 K, -M^-1 C]]`` of ``M q'' + C q' + K q``.

    Its eigenvalues are the damped eigenvalues [rad/s] of the second-order system.
    ``Minv`` may pass an inverse of ``M`` the caller already has.
    """
    n = M.shape[0]
    Minv = np.linalg.inv(M) if Minv is None else Minv
    return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])


@dataclass(frozen=True)
class NumericModel:
    """Numeric linear model for one parameter set or a batch of them.

    Arrays carry leading batch dimensions when the parameters were arrays.

    Attributes
    ----------
    M, C, K : ndarray, shape (..., n, n)
        Mass [kg, kg m^2], damping [N s/m] and stiffness [N/m] matrices.
    E_road, E_road_vel, E_force : ndarray, shape (..., n, m)
        Input maps of road displacement [m], road velocity [m/s] and force [N].
    q_eq : ndarray, shape (..., n)
        Static equilibrium (sag) from the reference configuration [m, rad].
    static_forces : dict of str -> ndarray
        Through variable of every edge at the static equilibrium [N]: spring and
        tyre loads, the ground reactions of the motion drivers.
    coordinates, road_inputs, force_inputs : list of str
    values : dict of str -> ndarray
        The parameter values used.
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    E_road: np.ndarray
    E_road_vel: np.ndarray
    E_force: np.ndarray
    q_eq: np.ndarray
    static_forces: dict
    coordinates: list
    road_inputs: list
    force_inputs: list
    values: dict = field(repr=False)


class LinearModel:
    """Linearised equations of motion of a graph; build with ``EquationsOfMotion.linearize()``.

    Attributes
    ----------
    eom : EquationsOfMotion
    """

    def __init__(self, eom):
        self.eom = eom
        s = eom.signals
        self._q, self._states = s.q, [*s.q, *s.qd, *s.qdd]
        self._zero_motion = {**dict.fromkeys(s.qd, 0), **dict.fromkeys(s.qdd, 0),
                             **dict.fromkeys(s.inputs, 0)}
        self._check_masses()

    # -- symbolic ---------------------------------------------------------------------------
    def _at(self, exprs, point):
        return sp.Matrix(exprs).xreplace({**self._zero_motion, **point})

    @property
    def _reference(self):
        return dict.fromkeys(self._q, 0)

    def jacobian(self, wrt, point=None):
        """``dR/d(wrt)`` at an operating point (default the reference configuration)."""
        point = self._reference if point is None else point
        if not wrt:
            return sp.zeros(len(self._q), 0)
        return self._at(self.eom.residuals.jacobian(wrt), point)

    @cached_property
    def _assembled(self):
        """The matrices at the reference configuration, assembled from the elements."""
        return self.eom.structure.symbolic(self.eom.substitution)

    @cached_property
    def M(self):
        """Mass matrix [kg, kg m, kg m^2] at the reference configuration (sympy)."""
        return self._assembled["M"]

    @cached_property
    def C(self):
        """Damping matrix [N s/m, N s, N m s] at the reference configuration (sympy)."""
        return self._assembled["C"]

    @cached_property
    def K(self):
        """Stiffness matrix [N/m, N, N m] at the reference configuration (sympy).

        With rigid arms it includes the geometric stiffness of the static forces acting
        through the rotating arms (zero for arms on the body's centre line).
        """
        return self._assembled["K"]

    @cached_property
    def E_road(self):
        """Road-displacement input map (sympy)."""
        return self._assembled["E_road"]

    @cached_property
    def E_road_vel(self):
        """Road-velocity input map (sympy); non-zero only with tyre damping."""
        return self._assembled["E_road_vel"]

    @cached_property
    def E_force(self):
        """Force input map (sympy)."""
        return self._assembled["E_force"]

    @cached_property
    def static_residual(self):
        """``-R`` at rest in the reference configuration: zero iff it is the equilibrium."""
        # expand + cancel decides these rational identities deterministically (simplify may
        # call multivariate factorisation with random points, occasionally very slow)
        static = self.eom.structure.symbolic(self.eom.substitution, static=True)["static"]
        return static.applyfunc(lambda e: sp.cancel(sp.expand(e)))

    def output(self, expr, point=None):
        """Linearise any expression of the signals into its rows.

        Returns a dict with keys ``q, qd, qdd, road, road_vel, force`` of sympy
        row matrices: ``y ~ y0 + sum(row * signal)``.
        """
        s = self.eom.signals
        point = self._reference if point is None else point
        expr = sp.Matrix([expr])
        return {key: self._at(expr.jacobian(getattr(s, key)), point) if getattr(s, key)
                else sp.zeros(1, 0) for key in ("q", "qd", "qdd", "road", "road_vel", "force")}

    #: :meth:`output_function` takes ``sources`` (rows assembled from the structure).
    output_sources = True

    @cached_property
    def _structure_rows(self):
        return self.eom.structure.symbolic_rows(self.eom.substitution)

    def output_rows(self, kind, name):
        """The rows of :meth:`output` for an edge's across (``kind="across"``) or through
        variable (``"through"``) or a node's height (``"height"``), assembled from the
        graph's structure at the reference configuration, without the exact expression:
        a dict of sympy row matrices keyed ``q, qd, qdd, road, road_vel, force``."""
        try:
            return dict(self._structure_rows[(kind, name)])
        except KeyError:
            raise GraphError(f"no {kind} variable {name!r} in the graph") from None

    def output_function(self, exprs, sources=None):
        """Lambdify the linearised rows of many output expressions once.

        Parameters
        ----------
        exprs : list of sympy.Expr
            Outputs in the plain signal symbols (``eom.signals``); None where a source is
            given.
        sources : list of (str, str) or None, optional
            Per output, ``(kind, name)`` if it is the across or through variable of an edge
            or the height of a node (``kind`` ``"across"``, ``"through"``, ``"height"``):
            its rows are then assembled from the structure without its expression.

        Returns
        -------
        callable
            ``f(numeric_model) -> dict`` with keys ``q, qd, qdd, road, road_vel,
            force`` of arrays of shape (..., n_outputs, n_signals), evaluated at the
            numeric model's parameters and static equilibrium.
        """
        s = self.eom.signals
        keys = ("q", "qd", "qdd", "road", "road_vel", "force")
        given = sources is not None  # then the caller has named every structural output
        sources = list(sources) if given else [None] * len(exprs)
        exprs = [None if e is None else sp.sympify(e) for e in exprs]
        # Outputs that are an edge's across or through variable, a node's height or a
        # signal are linearised from the structure (numerically, no symbolic Jacobian);
        # any other expression symbolically, below.
        known = {x: (key, i) for key in keys for i, x in enumerate(getattr(s, key))}
        direct = {r: tuple(src) for r, src in enumerate(sources) if src is not None}
        direct |= {r: known[e] for r, e in enumerate(exprs) if r not in direct and e in known}
        if not given and len(direct) < len(exprs):  # match the rest against the kinematics
            for kind in ("height", "through", "across"):
                for name, e in getattr(self.eom, kind).items():
                    known.setdefault(sp.sympify(e), (kind, name))
            direct |= {r: known[e] for r, e in enumerate(exprs) if r not in direct and e in known}
        general = [r for r in range(len(exprs)) if r not in direct]
        symbolic = self._symbolic_output_function([exprs[r] for r in general]) \
            if general else None
        structure = self.eom.structure

        def evaluate(numeric):
            shape = numeric.q_eq.shape[:-1]
            out = {key: np.zeros(shape + (len(exprs), len(getattr(s, key)))) for key in keys}
            if direct:
                pvals = [numeric.values[p.name] for p in self.eom.parameters]
                constants = self._numeric["constants"](*pvals)
                rows = structure.linear_rows(constants, numeric.q_eq, self._numeric["zero"])
                for r, (kind, name) in direct.items():
                    if kind in keys:
                        out[kind][..., r, name] = 1.0
                    else:
                        for key in keys:
                            out[key][..., r, :] = rows[(kind, name)][key]
            if general:
                rest = symbolic(numeric)
                for key in keys:
                    out[key][..., general, :] = rest[key]
            return out

        return evaluate

    def _symbolic_output_function(self, exprs):
        """``output_function`` for arbitrary expressions: symbolic Jacobians, compiled once."""
        s = self.eom.signals
        keys = ("q", "qd", "qdd", "road", "road_vel", "force")
        vector = sp.Matrix(exprs) if exprs else sp.zeros(0, 1)
        # At a balanced reference the equilibrium is q = 0 for every parameter set: the
        # rows need no q argument.  All non-zero entries go into one small function.
        balanced = self._numeric["balanced"]
        rule = {**self._zero_motion, **(self._reference if balanced else {})}
        args = [*self.eom.parameters, *([] if balanced else s.q)]
        where, entries = [], []
        for key in keys:
            if not getattr(s, key):
                continue
            # the other signal groups vanish at rest: drop them before differentiating
            wrt = getattr(s, key)
            others = {x: v for x, v in rule.items() if x not in set(wrt)}
            if key != "q":
                others |= dict.fromkeys(s.q, 0) if balanced else {}
            rows = vector.xreplace(others).jacobian(wrt).xreplace(rule)
            for (i, j), e in np.ndenumerate(np.array(rows, dtype=object)):
                if e != 0:
                    where.append((key, i, j))
                    entries.append(sp.sympify(e))
        fn = numeric_function(args, entries)

        def evaluate(numeric):
            pvals = [numeric.values[p.name] for p in self.eom.parameters]
            qv = [] if balanced else list(np.moveaxis(numeric.q_eq, -1, 0))
            shape = numeric.q_eq.shape[:-1]
            out = {key: np.zeros(shape + (len(exprs), len(getattr(s, key)))) for key in keys}
            if entries:
                values = fn(*pvals, *qv)
                values = np.broadcast_to(values, shape + values.shape[-1:])
                for k, (key, i, j) in enumerate(where):
                    out[key][..., i, j] = values[..., k]
            return out

        return evaluate

    def latex(self):
        """The linear equations ``M q'' + C q' + K q = ...`` as LaTeX."""
        from sympy.physics.vector import vlatex

        s = self.eom.signals

        def vector(symbols):  # functions of time, so derivatives print with dots
            return vlatex(sp.Matrix([self.eom._timed(x) for x in symbols]))

        lhs = (sp.latex(self.M) + vector(s.qdd) + " + " + sp.latex(self.C) + vector(s.qd)
               + " + " + sp.latex(self.K) + vector(s.q))
        rhs = [sp.latex(E) + vector(v) for E, v in (
            (self.E_road, s.road), (self.E_road_vel, s.road_vel), (self.E_force, s.force)) if v]
        return lhs + " = " + (" + ".join(rhs) if rhs else "0")

    def __str__(self):
        return "\n".join(f"{name} = {getattr(self, name)}" for name in
                         ("M", "C", "K", "E_road", "E_road_vel", "E_force"))

    # -- checks -----------------------------------------------------------------------------
    def _check_masses(self):
        """Every coordinate must carry inertia, or M is singular (a massless node)."""
        rng = np.random.default_rng(0)
        values = {p: rng.uniform(1.0, 2.0) for p in self.eom.parameters}
        M = np.zeros(self.M.shape)
        for (i, j), value in self.M.todok().items():  # the non-zero entries only
            M[i, j] = float(sp.sympify(value).xreplace(values))
        if M.size and np.linalg.matrix_rank(M) < M.shape[0]:
            bare = [n for n, row in zip(self.eom.coordinates, M, strict=True) if not row.any()]
            raise GraphError("the mass matrix is singular: coordinate(s) "
                             f"{', '.join(bare) or 'a combination'} carry no inertia (a node "
                             "without mass between springs or dampers); add a mass")

    # -- numeric ----------------------------------------------------------------------------
    @cached_property
    def _numeric(self):
        """The elements' constants and the parameter checks lambdified once (small lists)."""
        structure, params = self.eom.structure, self.eom.parameters
        constants = structure.constants(self.eom.substitution)
        checks = self._parameter_checks()
        return {
            "constants": numeric_function(params, constants),
            "zero": [e == 0 for e in constants],
            "checks": (checks, numeric_function(params, [c[0] for c in checks])
                       if checks else None),
            "balanced": True if self.eom.balanced else structure.balanced(self.eom.substitution)
            if hasattr(structure, "balanced") else
            all(_is_zero(r) for r in structure.symbolic(self.eom.substitution,
                                                          static=True)["static"]),
        }

    def _parameter_checks(self):
        """(expression, description, unit, strict) for every physical parameter of the graph."""
        checks = []
        for e in self.eom.graph.edges:
            if isinstance(e, Mass):
                checks.append((e.m, f"mass m of {e.name!r}", "kg", True))
            if isinstance(e, Body):
                checks.append((e.I, f"pitch inertia I of {e.name!r}", "kg m^2", True))
            for attr, word, unit in (("k", "stiffness k", "N/m"), ("c", "damping c", "N s/m")):
                if hasattr(e, attr) and not isinstance(e, RigidArm):
                    checks.append((getattr(e, attr), f"{word} of {e.name!r}", unit, False))
        return [c for c in checks if not sp.sympify(c[0]).is_number]

    def _values(self, values):
        names = {p.name for p in self.eom.parameters}
        if not isinstance(values, Mapping):
            raise ParameterError("parameter values must be a mapping {name: value}, got "
                                 f"{type(values).__name__}")
        given = set(values)
        missing, unknown = sorted(names - given), sorted(map(str, given - names))
        if missing:
            raise ParameterError(f"missing parameter(s): {', '.join(missing)}")
        if unknown:
            raise ParameterError(f"unknown parameter(s): {', '.join(unknown)}; "
                                 f"valid: {', '.join(sorted(names))}")
        arrays = {}
        for name in sorted(names):
            try:
                if values[name] is None or isinstance(values[name], (str, bytes, bool)):
                    raise TypeError
                arr = np.asarray(values[name], dtype=float)
            except (TypeError, ValueError):
                raise ParameterError(f"parameter {name} must be a number, got "
                                     f"{values[name]!r}") from None
            if not np.all(np.isfinite(arr)):
                raise ParameterError(f"parameter {name} must be finite, got {values[name]}")
            arrays[name] = arr
        try:
            np.broadcast_shapes(*(a.shape for a in arrays.values()))
        except ValueError:
            shapes = ", ".join(f"{k} {a.shape}" for k, a in arrays.items() if a.ndim)
            raise ParameterError(f"parameter arrays of shape {shapes} do not broadcast to "
                                 "one shape") from None
        checks, fn = self._numeric["checks"]
        if fn is not None:
            evaluated = fn(*[arrays[p.name] for p in self.eom.parameters])
            for i, (_, what, unit, strict) in enumerate(checks):
                v = np.asarray(evaluated[..., i])
                bad = v <= 0 if strict else v < 0
                if np.any(bad):
                    op = ">" if strict else ">="
                    raise ParameterError(f"{what} must be {op} 0 [{unit}], got "
                                         f"{v[bad].ravel()[0]}")
        return arrays

    def static_equilibrium(self, values, *, tol=1e-12, max_iter=50):
        """Solve the static equilibrium (sag) [m, rad] by Newton's method from q = 0.

        Vectorised over parameter arrays.  Returns an array of shape (..., n).
        """
        p = self._values(values)
        return self._equilibrium([p[s.name] for s in self.eom.parameters], tol, max_iter)

    def _equilibrium(self, pvals, tol, max_iter):
        return self._solve_static(self._numeric["constants"](*pvals), tol, max_iter)[0]

    def _solve_static(self, constants, tol, max_iter):
        """Newton's method on the assembled static residual; returns (q_eq, matrices).

        The matrices are those of the last iterate, within ``tol`` (relative) of q_eq.
        """
        n = len(self._q)
        structure = self.eom.structure
        q = np.zeros(constants.shape[:-1] + (n,))
        zero = self._numeric["zero"]
        parts = structure.numeric(constants, q, zero)
        if self._numeric["balanced"] or n == 0:
            return q, parts
        for _ in range(max_iter):
            try:
                step = np.linalg.solve(parts["K"], parts["R"][..., None])[..., 0]
            except np.linalg.LinAlgError:
                raise ConvergenceError(
                    "no static equilibrium: the stiffness matrix is singular, so some load is "
                    "carried by no spring (a zero stiffness, or a mass on dampers only)") from None
            if np.all(np.abs(step) <= tol * (1 + np.abs(q))):
                # converged: the matrices at q are those at q - step to ~tol relative, so
                # they are not evaluated again (the graph's own geometry is usually the
                # equilibrium already, and this halves the work of a batch)
                return q - step, parts
            q = q - step
            parts = structure.numeric(constants, q, zero)
        raise ConvergenceError("the static equilibrium did not converge in "
                               f"{max_iter} Newton steps; is the graph statically stable?")

    def evaluate(self, values, *, tol=1e-12):
        """Numeric matrices for one or many parameter sets, about the static equilibrium.

        The matrices are assembled from the elements' evaluated constants (no Jacobian
        of the nonlinear equations is lambdified): the same numbers as the Jacobians of
        :attr:`EquationsOfMotion.residuals` at the equilibrium, geometric stiffness of
        the arms included.

        Parameters
        ----------
        values : mapping of str -> float or array_like
            A value for every parameter symbol (``[p.name for p in eom.parameters]``)
            in SI units; arrays of one shape evaluate many sets in one call.

        Returns
        -------
        NumericModel

        Raises
        ------
        ParameterError
            Missing, unknown, non-finite or out-of-range values.
        ConvergenceError
            If the static equilibrium cannot be found.
        """
        arrays = self._values(values)
        constants = self._numeric["constants"](*[arrays[s.name] for s in self.eom.parameters])
        q_eq, parts = self._solve_static(constants, tol, 50)
        s = self.eom.signals
        structure = self.eom.structure
        shape = q_eq.shape[:-1]
        loads = {name: np.array(np.broadcast_to(value, shape)) for name, value in zip(
            [*structure.chord_names, *structure.branch_names],
            [*parts["chord_forces"], *parts["branch_forces"]], strict=True)}
        return NumericModel(
            M=parts["M"], C=parts["C"], K=parts["K"], E_road=parts["E_road"],
            E_road_vel=parts["E_road_vel"], E_force=np.array(parts["E_force"]), q_eq=q_eq,
            static_forces=loads, coordinates=list(self.eom.coordinates),
            road_inputs=[r.name for r in s.road], force_inputs=[f.name for f in s.force],
            values=arrays)


def _is_zero(expr):
    """Decide a rational identity deterministically: the numerator over one common
    denominator expands to zero (cheaper than cancel: no polynomial gcd)."""
    numerator, _ = sp.fraction(sp.together(sp.expand(expr)))
    return sp.expand(numerator) == 0


def numeric_function(args, exprs):
    """``f(*args) -> ndarray (..., len(exprs))`` for a list of small sympy expressions.

    Numbers are stored as such; the symbolic entries are printed by sympy's NumPy printer
    into one Python function (what ``lambdify`` does, without its namespace set-up, which
    imports much of numpy, and without cse: the expressions are small and compiling is what
    a first call waits for).
    """
    numbers = np.array([float(e) if e.is_number else 0.0 for e in exprs])
    symbolic = [(i, e) for i, e in enumerate(exprs) if not e.is_number]
    where = [i for i, _ in symbolic]
    compiled = []

    def evaluate(*values):
        shape = np.broadcast_shapes(*(np.shape(v) for v in values)) if values else ()
        out = np.broadcast_to(numbers, shape + numbers.shape).copy()
        if not symbolic:
            return out
        if not shape and len(symbolic) <= _SUBSTITUTE_LIMIT and not compiled:
            # one parameter set: walking the small trees in floats is quicker than compiling
            # (and than sympy's substitution, which would build Float expressions)
            rule = {a: float(v) for a, v in zip(args, values, strict=True)}
            for i, e in symbolic:
                out[i] = _float_value(e, rule)
            return out
        if not compiled:
            compiled.append(_compile(args, [e for _, e in symbolic]))
        for i, v in zip(where, compiled[0](*values), strict=True):
            out[..., i] = v
        return out

    return evaluate


_MATH = {sp.sin: math.sin, sp.cos: math.cos, sp.tan: math.tan, sp.exp: math.exp,
         sp.log: math.log, sp.sqrt: math.sqrt, sp.atan: math.atan, sp.asin: math.asin,
         sp.acos: math.acos, sp.Abs: abs}


def _float_value(expr, values):
    """``float(expr)`` at ``values`` {symbol: float} by walking the tree in floats; anything
    the walk does not cover (or a complex or failing step) is left to sympy's substitution."""
    try:
        value = _walk(expr, values)
        if isinstance(value, float):
            return value
    except (KeyError, ValueError, ArithmeticError):
        pass
    return float(expr.xreplace({a: sp.Float(v) for a, v in values.items()}))


def _walk(expr, values):
    if expr.is_Symbol:
        return values[expr]
    if expr.is_Number:
        return float(expr)
    args = [_walk(a, values) for a in expr.args]
    if expr.is_Add:
        return float(sum(args))
    if expr.is_Mul:
        return float(math.prod(args))
    if expr.is_Pow:
        return args[0] ** args[1]  # complex for a negative base: refused by the caller
    if expr.func in _MATH and len(args) == 1:
        return float(_MATH[expr.func](args[0]))
    raise KeyError(expr.func)


def _compile(args, exprs):
    """One numpy function of ``args`` returning the tuple of ``exprs``."""
    from sympy.printing.numpy import NumPyPrinter

    names = [f"_a{i}" for i in range(len(args))]
    rule = {a: sp.Symbol(n) for a, n in zip(args, names, strict=True)}
    printer = NumPyPrinter({"fully_qualified_modules": True, "inline": True,
                            "allow_unknown_functions": False})
    body = ", ".join(printer.doprint(sp.sympify(e).xreplace(rule)) for e in exprs)
    source = f"def _f({', '.join(names)}):\n    return ({body},)\n"
    namespace = {"numpy": np}
    exec(compile(source, "<motovert constants>", "exec"), namespace)  # noqa: S102 - printed
    return namespace["_f"]
