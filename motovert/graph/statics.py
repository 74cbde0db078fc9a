"""Static balance of a graph: the preloads that make the reference configuration the equilibrium.

Vehicle engineers give the geometry at static ride height: the wheelbase split
``a``, ``b`` is measured with the bike standing on its wheels.  The springs and
tyres are then compressed by the weight.  :func:`solve_preloads` finds those
compression forces from the static cutset equations, so that q = 0 is the
static equilibrium and the linearisation about it is exact.
"""

from collections import Counter
from collections.abc import Iterable
from functools import cmp_to_key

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
    of the lever arms), sparse: each unknown is a combination ``sum_j w_j rhs_j`` of the
    right-hand sides (the weights), whose multipliers ``w`` come from back-substitution
    where the equations can be ordered triangular (a tree of springs: each spring's
    equation adds one unknown), else from the reduced row echelon form of ``[A | I]``.
    No generic simplification of big expressions is needed.
    """
    n_eq, n_unknown = A.shape
    if n_unknown == 0:
        return {}
    dA = DomainMatrix.from_Matrix(A)
    found = None
    if n_eq == n_unknown:  # in the integers (signs) while every pivot is a unit, else the field
        found = _triangular_multipliers(dA.to_sdm(), n_unknown, dA.domain)
        if found is None and not dA.domain.is_Field:
            found = _triangular_multipliers(dA.to_field().to_sdm(), n_unknown,
                                            dA.to_field().domain)
    if found is None:
        dA = dA.to_field()
        found = (*_rref_multipliers(dA, names), dA.domain)
    solution, extra, domain = found
    rhs = list(rhs)
    one = domain.one
    rank = _canonical_rank(rhs)
    nonzero = [r != 0 for r in rhs]

    def combine(weights):
        entries = [(j, v) for j, v in weights.items() if nonzero[j]]
        if rank is not None and all(v == one for _, v in entries):
            # a plain sum of distinct terms: their canonical order is known, so the sum is
            # built as sympy's Add would build it, without sorting it again
            terms = [rhs[j] for j in sorted((j for j, _ in entries), key=rank.__getitem__)]
            # (evaluate=False keeps the arguments as given: the very Add of that order)
            return terms[0] if len(terms) == 1 else sp.Add(*terms, evaluate=False) if terms \
                else sp.Integer(0)
        return sp.Add(*[rhs[j] if v == one else domain.to_sympy(v) * rhs[j]
                        for j, v in entries])

    for weights in extra:
        if sp.cancel(sp.expand(combine(weights))) != 0:
            raise GraphError(f"no preloads {names} balance the static loads at the reference "
                             "configuration")
    return {u: combine(weights) for u, weights in zip(unknowns, solution, strict=True)}


def _rref_multipliers(dA, names):
    """Per unknown its multipliers {equation: w}, and those of the equations left over
    (they must combine to zero), from the reduced row echelon form of ``[A | I]``."""
    n_eq, n_unknown = dA.shape
    augmented = dA.hstack(DomainMatrix.eye(n_eq, dA.domain))
    reduced, pivots = augmented.rref()
    pivots = [p for p in pivots if p < n_unknown]
    if len(pivots) < n_unknown:
        raise GraphError(f"the preloads {names} are statically indeterminate: the static "
                         "equations do not fix them")
    rows = reduced.to_sdm()

    def weights(row):
        return {j - n_unknown: v for j, v in rows.get(row, {}).items() if j >= n_unknown}

    by_unknown = dict(zip(pivots, range(len(pivots)), strict=True))
    return ([weights(by_unknown[p]) for p in range(n_unknown)],
            [weights(row) for row in range(len(pivots), n_eq)])


def _triangular_multipliers(rows, n, domain):
    """The multipliers of a square system whose equations can be ordered so that each adds
    one unknown (back-substitution), or None when they cannot.

    ``rows`` is the sparse ``A`` ({equation: {unknown: coefficient}}).  An equation with a
    single unknown not yet solved gives it: ``x_u = (rhs_e - sum_w A_ew x_w) / A_eu``, so
    its multipliers are ``(e_e - sum_w A_ew w(x_w)) / A_eu``.
    """
    if len(rows) < n:
        return None
    containing = {}
    for e, row in rows.items():
        for u in row:
            containing.setdefault(u, []).append(e)
    left = {e: len(row) for e, row in rows.items()}
    ready = [e for e, count in left.items() if count == 1]
    solved, zero = {}, domain.zero
    while ready:
        e = ready.pop()
        open_ = [u for u in rows[e] if u not in solved]
        if len(open_) != 1:
            continue
        u = open_[0]
        weights = {e: domain.one}
        for w, a in rows[e].items():
            if w != u:
                minus = a == -domain.one  # the common case: a sign, no product needed
                for j, v in solved[w].items():
                    weights[j] = weights.get(j, zero) + (v if minus else -a * v)
        pivot = rows[e][u]
        if not domain.is_Field and pivot not in (domain.one, -domain.one):
            return None  # a division the integers cannot do exactly: the caller retries
        solved[u] = {j: v if pivot == domain.one else domain.quo(v, pivot)
                     for j, v in weights.items() if v != zero}
        for other in containing[u]:
            left[other] -= 1
            if left[other] == 1:
                ready.append(other)
    if len(solved) < n:
        return None
    return [solved[u] for u in range(n)], [], domain


def _canonical_rank(terms):
    """Each term's place in sympy's canonical order of an Add's arguments, or None.

    Preloads are mostly sums of weights with unit coefficients (a spring carries every
    weight above it): a chain of N masses gives N sums of up to N terms.  Built by ``Add``
    each sum sorts its terms again (Basic.compare, slow); ranking the distinct terms once
    lets each sum be assembled directly in that order, which is exactly the Add that
    ``Add(*terms)`` returns when no two terms combine: hence the conditions (commutative,
    no numbers, sums or orders among them, distinct once their numeric coefficients are
    taken off).  None when they do not hold: the sums are then built by ``Add``.
    """
    plain = [t for t in terms if t != 0]
    if not plain or any(not t.is_commutative or t.is_Add or t.is_Number or t.is_Order
                        for t in plain):
        return None
    if len({t.as_coeff_Mul()[1] for t in plain}) < len(plain):
        return None
    order = list(dict.fromkeys(plain))
    order.sort(key=cmp_to_key(sp.Basic.compare))  # Add's own order of its arguments
    place = {t: i for i, t in enumerate(order)}
    return [place.get(t, -1) for t in terms]


def _check_unknowns(preloads):
    """The preload symbols as a list, or a GraphError naming what is not a distinct symbol."""
    if isinstance(preloads, (str, sp.Basic)) or not isinstance(preloads, Iterable):
        raise GraphError("preloads must be an iterable of sympy symbols (forces [N]), got "
                         f"{type(preloads).__name__} {preloads!r:.60}")
    unknowns = list(preloads)
    bad = [u for u in unknowns if not isinstance(u, sp.Symbol)]
    if bad:
        raise GraphError(f"preloads must be sympy symbols (forces [N]), got {bad[0]!r:.60}")
    twice = sorted({u.name for u, n in Counter(unknowns).items() if n > 1})
    if twice:
        raise GraphError(f"preload symbol(s) {', '.join(twice)} given twice")
    return unknowns
