"""Static balance of a graph: the preloads that make the reference configuration the equilibrium.

Vehicle engineers give the geometry at static ride height: the wheelbase split
``a``, ``b`` is measured with the bike standing on its wheels.  The springs and
tyres are then compressed by the weight.  :func:`solve_preloads` finds those
compression forces from the static cutset equations, so that q = 0 is the
static equilibrium and the linearisation about it is exact.
"""

from collections.abc import Iterable

import sympy as sp
from sympy.polys.matrices import DomainMatrix
from sympy.polys.solvers import PolyNonlinearError
from sympy.solvers.solveset import NonlinearError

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
        If the preloads are not distinct sympy symbols, the static equations are
        not linear in them, or do not fix them uniquely.
    """
    unknowns = _check_unknowns(preloads)
    names = ", ".join(u.name for u in unknowns)
    if not unknowns:
        return {}
    # The static cutset equations at q = 0, assembled from the elements: -R = own - J^T G,
    # linear in the preloads (they enter only as the F0 of the chords and branches).
    # A planar structure also gives them in placeholders of its geometry (rational there,
    # so the elimination is fast), with the map ``back`` to the parameters.
    static = eom.structure.symbolic(eom.substitution, static=True)
    equations = list(static.get("atoms", static["static"]))
    try:
        A, rhs = sp.linear_eq_to_matrix(equations, unknowns)
    except (NonlinearError, PolyNonlinearError):
        raise GraphError(f"the static equations are not linear in the preloads {names}; "
                         "give the symbols that appear as plain preloads (forces [N]) of "
                         "springs or tyres") from None
    solution = _solve_linear(A, rhs, unknowns, names)
    back = static.get("back")
    if back:
        return {k: v.xreplace(back) for k, v in solution.items()}
    return Preloads(solution, eom)


class Preloads(dict):
    """The solved preloads ``{symbol: expr}``, remembering the equations they balance.

    The static equations are linear in the preloads, ``A P = rhs``, and the solution
    satisfies every one of them exactly (the pivot rows by construction, the others
    checked to cancel), so substituting it into the same equations makes the static
    residual identically zero: :meth:`EquationsOfMotion.substitute` marks the result
    balanced, and no symbolic zero test is needed later.
    """

    def __init__(self, solution, eom):
        super().__init__(solution)
        self.structure, self.substitution = eom.structure, dict(eom.substitution)

    def balances(self, eom):
        """Whether these preloads were solved for ``eom``'s static equations (unchanged)."""
        return self.structure is eom.structure and self.substitution == eom.substitution


def _solve_linear(A, rhs, unknowns, names):
    """Solve ``A x = rhs`` exactly, ``A`` holding only geometry (lever arms, signs).

    The elimination runs over the domain of ``A`` alone (integers, or rational functions
    of the lever arms), sparse; ``rhs`` (the weights) is then combined with the reduced
    rows' multipliers.  No generic simplification of big expressions is needed.
    """
    n_eq, n_unknown = A.shape
    if n_unknown == 0:
        return {}
    dA = DomainMatrix.from_Matrix(A).to_field()
    domain = dA.domain
    augmented = dA.hstack(DomainMatrix.eye(n_eq, domain))
    reduced, pivots = augmented.rref()
    pivots = [p for p in pivots if p < n_unknown]
    if len(pivots) < n_unknown:
        raise GraphError(f"the preloads {names} are statically indeterminate: the static "
                         "equations do not fix them")
    rows = reduced.to_sdm()
    rhs = list(rhs)

    one = domain.one

    def combine(row):
        return sp.Add(*[rhs[j - n_unknown] if v == one else domain.to_sympy(v) * rhs[j - n_unknown]
                        for j, v in rows.get(row, {}).items()
                        if j >= n_unknown and rhs[j - n_unknown] != 0])

    for row in range(len(pivots), n_eq):
        if sp.cancel(sp.expand(combine(row))) != 0:
            raise GraphError(f"no preloads {names} balance the static loads at the reference "
                             "configuration")
    return {unknowns[p]: combine(row) for row, p in enumerate(pivots)}


def _check_unknowns(preloads):
    """The preload symbols as a list, or a GraphError naming what is not a distinct symbol."""
    if isinstance(preloads, (str, sp.Basic)) or not isinstance(preloads, Iterable):
        raise GraphError("preloads must be an iterable of sympy symbols (forces [N]), got "
                         f"{type(preloads).__name__} {preloads!r:.60}")
    unknowns = list(preloads)
    bad = [u for u in unknowns if not isinstance(u, sp.Symbol)]
    if bad:
        raise GraphError(f"preloads must be sympy symbols (forces [N]), got {bad[0]!r:.60}")
    twice = sorted({u.name for u in unknowns if unknowns.count(u) > 1})
    if twice:
        raise GraphError(f"preload symbol(s) {', '.join(twice)} given twice")
    return unknowns
