"""HTML building blocks of the self-contained report: numbers, tables, figures, maths.

Everything here is offline: figures are embedded SVGs, maths is presentation MathML
(typeset by the browser itself, no script, no font or file fetched).
"""

import html
import math
import re

__all__ = ["escape", "prose", "eng", "probability", "Column", "table", "figure", "page", "pre",
           "sketch", "math_block", "note"]


def escape(text):
    """HTML-escape ``text``."""
    return html.escape(str(text), quote=True)


# reStructuredText inline markup of docstrings: a role (:mod:`x`, :func:`~a.b`), literal
# ``x``, emphasis *x*.  Roles and literals become <code>, emphasis <em>.
_RST_ROLE = re.compile(r":[a-z]+(?::[a-z]+)?:`~?([^`]+)`")
_RST_LITERAL = re.compile(r"``([^`]+)``")
_RST_EMPHASIS = re.compile(r"(?<![\w*])\*([^*\s][^*]*?)\*(?![\w*])")


def prose(text):
    """HTML of a docstring paragraph: escaped, with its reST inline markup rendered.

    ``:mod:`motovert.graph``` and ````x```` become ``<code>`` and ``*x*`` becomes ``<em>``,
    so no raw markup reaches the page.
    """
    out = _RST_ROLE.sub(r"<code>\1</code>", escape(text))
    out = _RST_LITERAL.sub(r"<code>\1</code>", out)
    return _RST_EMPHASIS.sub(r"<em>\1</em>", out)


_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075"
                             "\u2076\u2077\u2078\u2079")


def eng(value, digits=4):
    """A number as a person reads it: ``digits`` significant digits, no ``e+04``.

    Values from 1e-3 to below 1e6 print in plain positional notation (``1400``,
    ``0.9027``, trailing zeros dropped); others in engineering notation, the exponent
    a multiple of three (``12.5×10⁻⁶``).  Integers print as they are.

    Parameters
    ----------
    value : float or int
    digits : int
        Significant digits (default 4).

    Returns
    -------
    str
    """
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, int):
        return str(value)
    x = float(value)
    if not math.isfinite(x):
        return str(x)
    if x == 0.0:
        return "0"
    exponent = math.floor(math.log10(abs(x)))
    if -3 <= exponent < 6:
        decimals = max(digits - 1 - exponent, 0)
        text = f"{x:.{decimals}f}"
        if "." in text:
            text = text.rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text
    eng_exp = 3 * math.floor(exponent / 3)
    mantissa = x / 10.0 ** eng_exp
    decimals = max(digits - 1 - (exponent - eng_exp), 0)
    text = f"{mantissa:.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return f"{text}\u00d710{str(eng_exp).translate(_SUPERSCRIPT)}"


#: Probabilities below this print as "< 10⁻⁶" (a Gaussian tail that small is not a number
#: an engineer acts on, and the linear model is not accurate that far out).
PROBABILITY_FLOOR = 1e-6


def probability(p):
    """A probability for a table: ``eng`` with 3 digits, or ``< 10⁻⁶`` below the floor."""
    if p < PROBABILITY_FLOOR:
        return "< 10" + str(int(math.log10(PROBABILITY_FLOOR))).translate(_SUPERSCRIPT)
    return eng(p, 3)


class Column:
    """A table column: its heading, its unit (``"-"`` dimensionless, ``""`` text) and format.

    Parameters
    ----------
    name : str
    unit : str
        Shown in the units row of the table header as ``[unit]``; ``""`` for text columns.
    fmt : callable, optional
        Number -> text (default :func:`eng`).
    """

    def __init__(self, name, unit="", fmt=eng):
        self.name, self.unit, self.fmt = name, unit, fmt


def _cell(value, column):
    if value is None:
        return "<td>–</td>"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f"<td>{escape(value)}</td>"
    return (f"<td class='num' data-value='{float(value)!r}'>"
            f"{escape(column.fmt(value))}</td>")


def table(columns, rows, caption="", table_id=None):
    """An HTML table with a header row of names and a row of units.

    The units row is left out when no column has a unit (text tables, or tables whose
    rows carry their unit in a column of their own).

    Parameters
    ----------
    columns : list of Column, (name, unit) tuples or names (text columns)
    rows : list of sequences
        Cells: numbers (formatted by their column, their exact value kept in
        ``data-value``), text (escaped) or None (a dash).
    caption : str
    table_id : str, optional
        The ``id`` attribute (tests and the summary find tables by it).

    Returns
    -------
    str
    """
    cols = [c if isinstance(c, Column) else Column(c) if isinstance(c, str) else Column(*c)
            for c in columns]
    names = "".join(f"<th scope='col'>{escape(c.name)}</th>" for c in cols)
    units = "".join(f"<th>{'[' + escape(c.unit) + ']' if c.unit else ''}</th>" for c in cols)
    units = f"<tr class='units'>{units}</tr>" if any(c.unit for c in cols) else ""
    body = "".join("<tr>" + "".join(_cell(v, c) for v, c in zip(row, cols, strict=True))
                   + "</tr>" for row in rows)
    cap = f"<caption>{escape(caption)}</caption>" if caption else ""
    ident = f" id='{escape(table_id)}'" if table_id else ""
    return (f"<table{ident}>{cap}<thead><tr>{names}</tr>{units}"
            f"</thead><tbody>{body}</tbody></table>")


def figure(fig, caption, alt=None, dpi=96):
    """A matplotlib Figure embedded as a base64 SVG ``<figure>`` (then closed).

    The figure is saved as laid out by its plotting function (no
    ``bbox_inches="tight"``, which redraws every log axis once more).  Inside
    :func:`motovert.report.rendering.parallel_figures` the ``src`` is a placeholder
    until the page is resolved (the figure is drawn by another process meanwhile).

    Parameters
    ----------
    fig : matplotlib.figure.Figure or callable
        The figure, or a function without arguments that builds it: inside
        ``build_report`` a child process then builds and draws it while the report
        computes on (say ``figure(lambda: bode_plot(result), ...)``).  Should that
        child fail, the function is called again here when the page is resolved: it
        must draw from values the section does not change afterwards.
    caption : str
        The visible caption.
    alt : str, optional
        The image's alt text (default the caption).
    dpi : float
        Dots per inch of any raster part; the SVG itself is the figure's size in points.
    """
    import matplotlib.pyplot as plt  # imported here, before any child is forked

    from motovert.report.rendering import FIGURE_MIME, figure_base64

    data = figure_base64(fig, dpi)  # inside build_report: drawn by a child process meanwhile
    if not callable(fig):
        plt.close(fig)
    return (f'<figure><img alt="{escape(alt or caption)}" '
            f'src="data:{FIGURE_MIME};base64,{data}"><figcaption>{escape(caption)}</figcaption>'
            "</figure>")


def sketch(text, caption):
    """An ASCII drawing as a figure: a ``<pre>`` with a role and label, and its caption."""
    return (f"<figure><pre class='sketch' role='img' aria-label='{escape(caption)}'>"
            f"{escape(text)}</pre><figcaption>{escape(caption)}</figcaption></figure>")


def math_block(mathml, label=""):
    """Presentation MathML as a displayed equation (``<math display="block">``)."""
    aria = f" aria-label='{escape(label)}'" if label else ""
    return f"<div class='eq'><math display='block'{aria}>{mathml}</math></div>"


def pre(text):
    """Preformatted, escaped text."""
    return f"<pre>{escape(text)}</pre>"


def note(text):
    """A paragraph of small explanatory text (escaped)."""
    return f"<p class='note'>{escape(text)}</p>"


_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #333; } h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
h3 { margin-bottom: 0.3em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.92em; display: block;
        overflow-x: auto; max-width: 100%; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }
th { background: #eee; } tr.units th { background: #f6f6f6; font-weight: normal;
        color: #555; font-size: 0.9em; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
caption { caption-side: top; font-weight: bold; padding: 0.3em; text-align: left; }
pre { background: #f6f6f6; padding: 0.8em; white-space: pre-wrap; font-size: 0.85em; }
pre.sketch { white-space: pre; overflow-x: auto; display: inline-block; line-height: 1.2; }
figure { margin: 1em 0; } img { max-width: 100%; } figcaption { font-size: 0.9em; color: #555; }
nav li { display: inline; margin-right: 1em; } .note { color: #555; font-size: 0.92em; }
.eq { overflow-x: auto; margin: 0.6em 0; } math { font-size: 1.05em; }
mtable.matrix { border-left: 1.5px solid #222; border-right: 1.5px solid #222;
                padding: 0 0.25em; } mtable.matrix mtd { padding: 0.15em 0.45em; }
.summary { background: #f4f7fb; border: 1px solid #c9d6e6; padding: 0.6em 1.2em; }
.summary dt { font-weight: bold; margin-top: 0.4em; } .summary dd { margin-left: 1.2em; }
.warn { color: #a00; font-weight: bold; }
"""


def page(title, sections, meta="", summary=""):
    """The whole page: ``sections`` is a list of (anchor, heading, html) tuples.

    ``summary`` (HTML) is placed above the sections, after the table of contents.
    """
    nav = "".join(f'<li><a href="#{a}">{escape(h)}</a></li>' for a, h, _ in sections)
    if summary:
        nav = '<li><a href="#summary">Summary</a></li>' + nav
    body = "".join(f'<section id="{a}"><h2>{escape(h)}</h2>{content}</section>'
                   for a, h, content in sections)
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<title>{escape(title)}</title><style>{_STYLE}</style></head><body>"
            f"<h1>{escape(title)}</h1><p class='note'>{escape(meta)}</p><nav><ul>{nav}</ul></nav>"
            f"{summary}{body}</body></html>\n")
