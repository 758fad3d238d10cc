"""Figure titles wrapped to the figure's width, so that a long caption is never cut at the edges.

A figure's suptitle is one centred text: matplotlib neither wraps it nor makes room for it
sideways, so a caption longer than the figure is wide (a quick run's note, a case's
differences from the reference) loses its two ends in the saved file.  :func:`suptitle`
breaks each line of the caption at word boundaries into lines that fit the figure's width
at the title's font size; the constrained layout then makes room for them above the axes.
"""
from __future__ import annotations

import textwrap

#: Mean width of a character of the default sans-serif font, in ems (DejaVu Sans: about
#: 0.55 for mixed text and digits; slightly generous, so that a wrapped line always fits).
CHAR_EM = 0.6


def wrap_to_width(text: str, width_in: float, fontsize_pt: float) -> str:
    """``text`` with each of its lines wrapped to fit ``width_in`` inches at ``fontsize_pt``.

    >>> wrap_to_width("a b c", 10.0, 10.0)
    'a b c'
    >>> len(wrap_to_width("word " * 60, 4.0, 10.0).splitlines()) > 1
    True
    """
    chars = max(20, int(width_in * 72.0 / (CHAR_EM * fontsize_pt)))
    return "\n".join(textwrap.fill(line, chars, break_on_hyphens=False) if line else line
                     for line in text.splitlines())


def suptitle(fig, text: str, fontsize: str | float = "small"):
    """``fig.suptitle(text)`` with ``text`` wrapped to the figure's width (see module docstring)."""
    from matplotlib.font_manager import FontProperties

    size = FontProperties(size=fontsize).get_size_in_points()
    return fig.suptitle(wrap_to_width(text, fig.get_figwidth(), size), fontsize=fontsize)


__all__ = ["suptitle", "wrap_to_width", "CHAR_EM"]
