"""Static balance of a graph: the preloads that make the reference configuration the equilibrium.

Vehicle engineers give the geometry at static ride height: the wheelbase split
``a``, ``b`` is measured with the bike standing on its wheels.  The springs and
tyres are then compressed by the weight.  :func:`solve_preloads` finds those
compression forces from the static cutset equations, so that q = 0 is the
static equilibrium and the linearisation about it is exact.
"""

import sympy as sp

from motovert.errors import GraphError

__all__ = ["solve_preloads"]


def solve_preloads(eom, preloads):
    """Solve the static equations at q = 0 for the given preload symbols.

    Parameters
    ----------
    eom : EquationsOfMotion
        Equations whose elements carry the unknown ``preloads`` as symbols.
    preloads : iterable of sympy.Symbol
        As many unknowns as the static problem needs; it must be statically
        determinate in them.

    Returns
    -------
    dict of sympy.Symbol -> sympy.Expr
        The preloads [N] in terms of the other parameters (e.g. ``m_s g b / (a + b)``).

    Raises
    ------
    GraphError
        If the static equations do not fix the preloads uniquely.
    """
    unknowns = list(preloads)
    s = eom.signals
    at_rest = {**dict.fromkeys([*s.q, *s.qd, *s.qdd, *s.inputs], 0)}
    equations = [r.xreplace(at_rest) for r in eom.residuals]
    names = ", ".join(u.name for u in unknowns)
    A, rhs = sp.linear_eq_to_matrix(equations, unknowns)
    solution = sp.linsolve((A, rhs), unknowns)
    if not solution:
        raise GraphError(f"no preloads {names} balance the static loads at the reference "
                         "configuration")
    (values,) = solution
    if any(v.free_symbols & set(unknowns) for v in values):
        raise GraphError(f"the preloads {names} are statically indeterminate: the static "
                         "equations do not fix them")
    # cancel, not factor: multivariate factorisation draws random points, sometimes slowly
    return {u: sp.cancel(v) for u, v in zip(unknowns, values, strict=True)}
