"""Figure styles, titles and values in engineering form.

Two styles, chosen with ``--style`` (``porolube run``, ``fit``, ``sweep``, ``reproduce``):

==========  ====================================================================
style       what differs
==========  ====================================================================
``paper``   the default: no title or banner on the figure (the caption is the
            figure's metadata, and the report's caption); a run's status such as
            "quick settings" is a small grey note in the lower right corner
``screen``  a title above the axes: the case, what differs from the reference,
            the quick-run note; the fit's residual numbers above its axes
==========  ====================================================================

Everything else is the same in both: axes and legends name what is drawn, values with
units are in engineering form (30 MPa, not 3e+07), legends list only visible curves.

References
----------
docs/tutorial.md; docs/outputs.md (the figures' files).
"""
from __future__ import annotations

import math

__all__ = ["STYLES", "DEFAULT_STYLE", "check_style", "engineering", "quantity_text", "title", "corner_note",
           "visible_legend"]

#: The figure styles, and the default.
STYLES = ("paper", "screen")
DEFAULT_STYLE = "paper"

#: SI prefixes for engineering form, by power of 1000.
_PREFIXES = {-15: "f", -12: "p", -9: "n", -6: "µ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G", 12: "T"}
#: Units that take a prefix as they are written (a squared unit or a ratio of lengths does not).
_PREFIXABLE = {"m", "s", "Pa", "N/m", "N", "Pa·s", "m/s", "Hz", "N/m²", "N·s/m²"}
#: Case files' unit labels (porolube.io.units) → the unit as a figure writes it.
_SHOWN = {"m^2": "m²", "Pa*s": "Pa·s", "N/m^2": "N/m²", "N*s/m^2": "N·s/m²"}


def check_style(style: str | None) -> str:
    """The style ``style`` names (default :data:`DEFAULT_STYLE`); ValueError for another word."""
    style = DEFAULT_STYLE if style is None else style
    if style not in STYLES:
        raise ValueError(f"style must be one of {', '.join(STYLES)}, got {style!r}")
    return style


def engineering(value: float, unit: str = "", digits: int = 3) -> str:
    """``value`` in ``unit`` with an SI prefix and ``digits`` significant digits.

    Units that do not take a prefix (m², a pure number) get 3 significant digits, and an
    exponent outside 1e-3 … 1e4.

    >>> engineering(3e7, "Pa"), engineering(1.8271e-5, "m"), engineering(600.0, "N/m")
    ('30 MPa', '18.3 µm', '600 N/m')
    >>> engineering(1e-15, "m^2"), engineering(0.02, ""), engineering(0.0, "Pa")
    ('1e-15 m²', '0.02', '0 Pa')
    """
    unit = _SHOWN.get(unit, unit)
    if not math.isfinite(value) or value == 0:
        return f"{value:g} {unit}".strip()
    if unit in _PREFIXABLE:
        power = min(max(3 * math.floor(math.log10(abs(value)) / 3), -15), 12)
        scaled = value / 10.0**power
        text = f"{scaled:.{digits}g}"
        if abs(float(text)) >= 1000 and power < 12:  # 999.7 rounds up to the next prefix
            power += 3
            text = f"{value / 10.0**power:.{digits}g}"
        return f"{text} {_PREFIXES[power]}{unit}"
    text = f"{value:.{digits}g}" if 1e-3 <= abs(value) < 1e4 else f"{value:.{digits}g}".replace("e-0", "e-").replace(
        "e+0", "e+").replace("e+", "e")
    return f"{text} {unit}".strip()


def quantity_text(value, unit_label: str = "") -> str:
    """A case key's value as a caption writes it: numbers in engineering form, others as they are."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return "[…]" if isinstance(value, (list, tuple)) else str(value)
    if isinstance(value, int) and not unit_label:
        return str(value)
    return engineering(float(value), unit_label)


def title(fig, text: str, style: str, note: str = "", fontsize: str | float = "small"):
    """Title ``fig`` for ``style``: ``screen`` puts ``text`` (and ``note`` below it) above the
    axes; ``paper`` draws no title and writes ``note`` in the lower right corner.  Either way
    the figure's label holds ``text`` and ``note``, which the files' metadata take.

    Returns the suptitle (screen) or None.
    """
    fig.set_label(" ".join(f"{text}. {note}".split()) if note else " ".join(text.split()))
    if check_style(style) == "screen":
        from porolube.report.titles import suptitle

        return suptitle(fig, text + (f"\n{note}" if note else ""), fontsize=fontsize)
    if note:
        corner_note(fig, note)
    return None


def corner_note(fig, text: str) -> None:
    """A small grey note in the figure's lower right corner (outside the axes' data)."""
    fig.text(0.995, 0.005, text, ha="right", va="bottom", fontsize="x-small", color="0.45")


def visible_legend(ax, **kwargs):
    """A legend of the lines, patches and collections of ``ax`` that are drawn and labelled."""
    handles = [h for h in ax.get_lines() + ax.patches + ax.collections
               if h.get_visible() and h.get_label() and not h.get_label().startswith("_")]
    if not handles:
        return None
    return ax.legend(handles=handles, labels=[h.get_label() for h in handles], **kwargs)
