"""HTML building blocks for the self-contained report: escaping, tables, embedded figures."""

import base64
import html
import io

__all__ = ["escape", "table", "figure", "page", "pre"]


def escape(text):
    """HTML-escape ``text``."""
    return html.escape(str(text), quote=True)


def table(header, rows, caption=""):
    """An HTML table; cells are escaped, floats printed with 4 significant digits."""
    def cell(value):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f"<td>{escape(value)}</td>"
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        return f"<td class='num'>{text}</td>"

    head = "".join(f"<th>{escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(cell(v) for v in row) + "</tr>"
                   for row in rows)
    cap = f"<caption>{escape(caption)}</caption>" if caption else ""
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def figure(fig, caption="", dpi=100):
    """A matplotlib Figure embedded as a base64 PNG ``<figure>`` (then closed)."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    data = base64.b64encode(buf.getvalue()).decode("ascii")
    cap = f"<figcaption>{escape(caption)}</figcaption>" if caption else ""
    return f'<figure><img alt="{escape(caption)}" src="data:image/png;base64,{data}">{cap}</figure>'


def pre(text):
    """Preformatted, escaped text."""
    return f"<pre>{escape(text)}</pre>"


_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #333; } h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.92em; display: block;
        overflow-x: auto; max-width: 100%; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }
th { background: #eee; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
caption { caption-side: top; font-weight: bold; padding: 0.3em; text-align: left; }
pre { background: #f6f6f6; padding: 0.8em; white-space: pre-wrap; font-size: 0.85em; }
figure { margin: 1em 0; } img { max-width: 100%; } figcaption { font-size: 0.9em; color: #555; }
nav li { display: inline; margin-right: 1em; } .note { color: #555; font-size: 0.92em; }
"""


def page(title, sections, meta=""):
    """The whole page: ``sections`` is a list of (anchor, heading, html) tuples."""
    nav = "".join(f'<li><a href="#{a}">{escape(h)}</a></li>' for a, h, _ in sections)
    body = "".join(f'<section id="{a}"><h2>{escape(h)}</h2>{content}</section>'
                   for a, h, content in sections)
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<title>{escape(title)}</title><style>{_STYLE}</style></head><body>"
            f"<h1>{escape(title)}</h1><p class='note'>{escape(meta)}</p><nav><ul>{nav}</ul></nav>"
            f"{body}</body></html>\n")
