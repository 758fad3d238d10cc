"""Plots of the direct impedance: storage, loss, damping and loss factor; fitted against direct.

Each function takes records (a :class:`porolube.analysis.harmonic.HarmonicAnalysis`, a fitted
chain) and optional matplotlib axes, and returns the axes; matplotlib is imported lazily and
no backend is chosen here.  Axes are labelled from :mod:`porolube.io.names` (per unit depth).

References
----------
docs/theory.md, "Fractional Kelvin–Voigt models", "Frequency domain" (direct K*(ω)).
"""
from __future__ import annotations

import numpy as np

from porolube.io.names import label, name


def _axes(axes, n: int):
    if axes is not None:
        return axes
    import matplotlib.pyplot as plt

    return plt.subplots(1, n, figsize=(4 * n, 3.6), layout="constrained")[1]


def _pad_flat(ax, values) -> None:
    """A curve that is flat to plotting accuracy gets a decade of room, not an axis of round-off."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if v.size and v.max() < 1.01 * v.min():
        mid = float(np.sqrt(v.max() * v.min()))
        ax.set_ylim(mid / 3.0, mid * 3.0)


def signed_loglog(ax, x, y, color: str, text: str) -> None:
    """y against x on log axes, its sign kept: |y| solid where y > 0, dashed where y < 0.

    A log axis cannot show a negative value; a non-monotone creep's loss (and damping) is
    negative at low ω (docs/validation.md, "Non-monotone creep"), and hiding that would
    misrepresent the bearing.  The legend says which part is negative.
    """
    y = np.asarray(y, dtype=float)
    positive = np.where(y > 0, y, np.nan)
    negative = np.where(y < 0, -y, np.nan)
    ax.loglog(x, positive, color=color, ls="-", label=text)
    if np.any(y < 0):
        ax.loglog(x, negative, color=color, ls="--", label=f"−{text} where {text} < 0")


def shade_outside_data(axes, time_s) -> None:
    """Grey where ω < 1/t_max or ω > 1/t_min of a creep record: there a fitted chain is extrapolated."""
    t = np.asarray(time_s, dtype=float)
    t = t[t > 0]
    if not t.size:
        return
    for ax in axes:
        lo, hi = ax.get_xlim()
        ax.axvspan(lo, 1.0 / t[-1], color="0.92", zorder=0, lw=0)
        if 1.0 / t[0] < hi:
            ax.axvspan(1.0 / t[0], hi, color="0.92", zorder=0, lw=0)
        ax.set_xlim(lo, hi)


def plot_direct_spectra(harmonic, axes=None, band_hz: tuple[float, float] | None = None, per_depth: bool = True):
    """Direct storage K′, loss K″, damping B and loss factor K″/K′ against ω (log axes).

    Parameters
    ----------
    harmonic : HarmonicAnalysis
    axes : sequence of three Axes, optional — (storage and loss, damping, loss factor)
    band_hz : (f_low, f_high), optional — a frequency band (Hz) to mark, e.g. (0.5, 2)
    per_depth : bool — a plane pad's units (N/m², per unit depth); False: a finite pad's totals (N/m)

    Returns
    -------
    the three Axes
    """
    axes = _axes(axes, 3)
    d = harmonic.direct.spectra()
    w = d.omega
    signed_loglog(axes[0], w, d.storage, "C0", "storage K′")
    signed_loglog(axes[0], w, d.loss, "C3", "loss K″")
    k_unit, c_unit = ("N_per_m2", "Ns_per_m2") if per_depth else ("N_per_m", "Ns_per_m")
    axes[0].set_ylabel(f"K′, K″ {name('storage_' + k_unit).unit_text}")
    axes[0].legend(fontsize="small")
    signed_loglog(axes[1], w, d.damping, "C2", "damping B")
    _pad_flat(axes[1], np.abs(d.damping))
    axes[1].set_ylabel(label("damping_" + c_unit))
    if np.any(d.damping < 0):
        axes[1].legend(fontsize="small")
    signed_loglog(axes[2], w, d.loss_tangent, "C4", "K″/K′")
    axes[2].set_ylabel(label("loss_factor"))
    if np.any(d.loss_tangent < 0):
        axes[2].legend(fontsize="small")
    for ax in axes:
        ax.set_xlabel(label("omega_rad_s"))
        if band_hz is not None:
            ax.axvspan(2 * np.pi * band_hz[0], 2 * np.pi * band_hz[1], color="C1", alpha=0.12, lw=0)
    return axes


def plot_harmonic_comparison(harmonic, axes=None, per_depth: bool = True):
    """Storage and loss (log–log) of the fitted chain against the direct K*(ω), and the errors.

    The third panel shows each error relative to its own direct value: |K′_fit − K′|/|K′|
    and |K″_fit − K″|/|K″|, beside the complex |K*_fit − K*|/|K*|.  Frequencies
    outside the band the creep record constrains (1/t_max … 1/t_min) are shaded.

    Parameters
    ----------
    harmonic : HarmonicAnalysis — with a fit
    axes : sequence of three Axes, optional
    per_depth : bool — a plane pad's units (N/m²); False: a finite pad's totals (N/m)

    Returns
    -------
    the three Axes
    """
    axes = _axes(axes, 3)
    w, k = harmonic.direct.omega, harmonic.direct.impedance
    fit = harmonic.fit
    kf = fit.chain.impedance(w) if fit is not None else None
    unit = "N_per_m2" if per_depth else "N_per_m"
    for ax, part, key in ((axes[0], np.real, "storage_" + unit), (axes[1], np.imag, "loss_" + unit)):
        ax.loglog(w, np.abs(part(k)), "k-", lw=2, label="direct")
        if kf is not None:
            ax.loglog(w, np.abs(part(kf)), "C1--", label=f"fit ({fit.n_elements} el.)")
        ax.set_xlabel(label("omega_rad_s"))
        ax.set_ylabel(label(key))
        ax.legend(fontsize="small")
    if kf is not None:
        with np.errstate(divide="ignore", invalid="ignore"):
            axes[2].loglog(w, np.abs(kf - k) / np.abs(k), "C3-", label="|ΔK*| / |K*|")
            axes[2].loglog(w, np.abs(kf.real - k.real) / np.abs(k.real), "C0:", label="|ΔK′| / |K′|")
            axes[2].loglog(w, np.abs(kf.imag - k.imag) / np.abs(k.imag), "C2:", label="|ΔK″| / |K″|")
        axes[2].legend(fontsize="small")
    axes[2].set_xlabel(label("omega_rad_s"))
    axes[2].set_ylabel("relative error of the fit")
    if fit is not None:
        shade_outside_data(axes, fit.time_s)
    return axes
