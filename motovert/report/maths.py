"""Typeset maths for the report: sympy expressions as presentation MathML.

The browser typesets MathML itself (MathML Core: Chromium, Firefox, Safari), so the
report needs no script, font or network.  Time derivatives print as dots
(``z_s`` with one or two dots), functions of time without their ``(t)``, and the
equations of motion as ``lhs = rhs`` rows.
"""

import html

import sympy as sp
from sympy.printing.mathml import MathMLPresentationPrinter

__all__ = ["to_mathml", "equation_rows", "matrix_equation"]

_DOTS = {1: "\u02d9", 2: "\u00a8", 3: "\u20db"}


class _Dotted(sp.Symbol):
    """A time derivative of a coordinate, printed with ``order`` dots over its name."""

    def __new__(cls, name, order):
        obj = super().__new__(cls, f"{name}__dot{order}")
        obj.base, obj.order = name, order
        return obj


class _Printer(MathMLPresentationPrinter):
    """sympy's presentation printer, with dots for the time derivatives."""

    def __init__(self):
        super().__init__({"mul_symbol": None})

    def _print_Symbol(self, sym, style="plain"):  # noqa: N802 (sympy's naming)
        if not isinstance(sym, _Dotted):
            return super()._print_Symbol(_escaped(sym.name), style)
        over = self.dom.createElement("mover")
        over.setAttribute("accent", "true")
        over.appendChild(super()._print_Symbol(_escaped(sym.base), style))
        dot = self.dom.createElement("mo")
        dot.appendChild(self.dom.createTextNode(_DOTS[sym.order]))
        over.appendChild(dot)
        return over


def _escaped(name):
    """A symbol named ``name`` with ``<``, ``>``, ``&`` and quotes as XML entities.

    sympy's MathML printer writes a symbol's name into the page as it is (its patched
    text nodes are not escaped), and a coordinate or input name comes from the user's
    graph file, or from its node and edge names: ``z_<img src=x onerror=...>`` was
    markup, and script, in the report.  The entities hold no ``_`` or ``^``, so the
    name's subscripts and superscripts split as before.
    """
    return sp.Symbol(html.escape(name))


def _plain(expr, time):
    """Derivatives of functions of ``time`` as dotted symbols, the functions as symbols."""
    def timed(f):
        return (isinstance(f, sp.core.function.AppliedUndef) and f.args == (time,))

    swap = {}
    for d in expr.atoms(sp.Derivative):
        order = sum(n for _, n in d.variable_count)
        if timed(d.expr) and all(v == time for v, _ in d.variable_count) and order in _DOTS:
            swap[d] = _Dotted(d.expr.func.__name__, order)
    expr = expr.xreplace(swap)
    return expr.xreplace({f: sp.Symbol(f.func.__name__)
                          for f in expr.atoms(sp.core.function.AppliedUndef) if timed(f)})


def _brackets(mathml):
    """Matrix brackets as table borders: a browser without a math font cannot stretch a
    ``[`` operator to the matrix height, a CSS border always spans it."""
    return (mathml.replace("<mo>[</mo><mtable>", "<mtable class='matrix'>")
            .replace("</mtable><mo>]</mo>", "</mtable>"))


def _time(expr):
    found = [s for s in expr.free_symbols if s.name == "t"]
    return found[0] if found else sp.Symbol("t")


def to_mathml(expr, time=None):
    """Presentation MathML (the content of a ``<math>`` element) of a sympy expression.

    Parameters
    ----------
    expr : sympy.Basic
    time : sympy.Symbol, optional
        The time variable whose derivatives print as dots (default the free symbol
        named ``t``).
    """
    expr = sp.sympify(expr)
    return _brackets(_Printer().doprint(_plain(expr, time if time is not None else _time(expr))))


def equation_rows(equations, time=None):
    """Aligned rows ``lhs = rhs`` (an ``mtable``) of sympy ``Eq`` objects."""
    rows = []
    for eq in equations:
        t = time if time is not None else _time(eq.lhs - eq.rhs)
        rows.append("<mtr><mtd style='text-align:right'>" + to_mathml(eq.lhs, t) + "</mtd>"
                    "<mtd><mo>=</mo></mtd><mtd style='text-align:left'>" + to_mathml(eq.rhs, t)
                    + "</mtd></mtr>")
    return "<mtable>" + "".join(rows) + "</mtable>"


def matrix_equation(name, matrix):
    """``name = [matrix]`` as MathML; ``name`` is MathML itself (``"<mi>K</mi>"``)."""
    return f"{name}<mo>=</mo>" + to_mathml(sp.Matrix(matrix))
