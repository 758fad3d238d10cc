"""Log-axis tick labels as plain Unicode text ("10⁻³", "6.88×10⁷"), not mathtext.

matplotlib labels a log axis with mathtext (``$\\mathdefault{10^{-3}}$``): every label is
parsed by the mathtext grammar, and measuring and drawing those labels cost more than the
rest of a figure (the first parse alone builds the grammar, about 0.3 s).  The same labels
written with Unicode superscripts are ordinary text, which DejaVu Sans (matplotlib's default
font) draws in every format.  :class:`UnicodeLogFormatter` chooses the same ticks to label
as matplotlib's :class:`~matplotlib.ticker.LogFormatterSciNotation` (decades; a non-decade
tick where an axis spans less than a decade or so) and only writes them differently;
:func:`unicode_log_labels` puts it on every log axis of a figure.
"""
from __future__ import annotations

import re
from functools import cache

_SUPERSCRIPT = str.maketrans("0123456789-−", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁻")
_MATH = re.compile(r"^\$\\mathdefault\{(?P<body>.*)\}\$$")
_POWER = re.compile(r"\^\{(?P<exponent>[^}]*)\}")


def superscript(text: str) -> str:
    """``text`` (digits and minus signs) in Unicode superscript characters.

    >>> superscript("-12")
    '⁻¹²'
    """
    return text.translate(_SUPERSCRIPT)


def plain_label(math_label: str) -> str:
    """A log-axis label of :class:`~matplotlib.ticker.LogFormatterSciNotation` as plain text.

    >>> plain_label(r"$\\mathdefault{10^{-3}}$")
    '10⁻³'
    >>> plain_label(r"$\\mathdefault{6.88\\times10^{7}}$")
    '6.88×10⁷'
    >>> plain_label(r"$\\mathdefault{-1}$"), plain_label("")
    ('−1', '')
    """
    m = _MATH.match(math_label)
    if m is None:
        return math_label
    body = m["body"].replace(r"\times", "×")
    body = _POWER.sub(lambda p: superscript(p["exponent"]), body)
    return body.replace("-", "−")


@cache
def _formatter_class():
    from matplotlib.ticker import LogFormatterSciNotation

    class UnicodeLogFormatter(LogFormatterSciNotation):
        """:class:`~matplotlib.ticker.LogFormatterSciNotation`, its labels as plain Unicode text."""

        def __call__(self, x, pos=None):
            return plain_label(super().__call__(x, pos))

    UnicodeLogFormatter.__qualname__ = "UnicodeLogFormatter"  # pickled by its module's name
    return UnicodeLogFormatter


def __getattr__(name: str):
    # the class derives from a matplotlib one: made on first use (always the same class), so
    # that importing this module does not import matplotlib
    if name == "UnicodeLogFormatter":
        return _formatter_class()
    raise AttributeError(name)


def unicode_log_labels(fig) -> None:
    """Label every log axis of ``fig`` (its major and minor ticks) with :class:`UnicodeLogFormatter`.

    Call it after the axes' scales are set: setting a scale resets its formatters.
    """
    formatter = _formatter_class()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            if axis.get_scale() != "log":
                continue
            base = axis.get_transform().base
            axis.set_major_formatter(formatter(base))
            axis.set_minor_formatter(formatter(base, labelOnlyBase=False))


__all__ = ["unicode_log_labels", "plain_label", "superscript"]  # and UnicodeLogFormatter, made on first use
