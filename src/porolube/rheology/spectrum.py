"""Model-free retardation spectrum and frequency tables (docs/theory.md, "Fractional Kelvin–Voigt models").

A discrete retardation spectrum is a set of classical Kelvin–Voigt elements in
series with fixed, log-spaced retardation times τ_j and non-negative compliances
J_j:

    C(t)  = Σ_j J_j (1 − e^(−t/τ_j))
    sC(s) = Σ_j J_j / (1 + s τ_j)
    1/K*(ω) = Σ_j J_j / (1 + iωτ_j)

Fitting the J_j to a sampled creep compliance by non-negative least squares
gives K*(ω) straight from C(t), with no fractional model in between: the
"model-free" spectrum used to check the fractional fits.  A bearing's creep
starts from C(t0) = 0 (docs/theory.md, "Creep test"); measured curves may also have an
instantaneous compliance J₀ ≥ 0 (a spring in series) and a flow term φt,
φ = 1/η ≥ 0 (a dashpot in series), the terms of the fitted models
(:class:`porolube.rheology.Chain`), so the spectrum can carry them too:

    C(t) = J₀ + Σ_j J_j (1 − e^(−t/τ_j)) + φt,   1/K*(ω) = J₀ + Σ_j J_j/(1 + iωτ_j) + φ/(iω).

A curve longer than ``MAX_SPECTRUM_SAMPLES`` is first merged into that many
log-time cells (:func:`porolube.rheology.sampling.thin`), so the work stays
bounded (docs/theory.md, "Bounded work").

:func:`spectra` tabulates storage, loss, damping and loss tangent over
frequency for any record with an ``impedance`` view (element, chain or
spectrum).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import nnls

from porolube.errors import ConvergenceError, UserInputError
from porolube.rheology.models import Views
from porolube.rheology.sampling import thin

#: Longer curves are merged into this many log-time cells before the NNLS solve.
MAX_SPECTRUM_SAMPLES = 1000


def _frozen_array(values: ArrayLike) -> np.ndarray:
    arr = np.array(values, dtype=float, copy=True)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class RetardationSpectrum(Views):
    """A discrete retardation spectrum: Kelvin–Voigt elements (τ_j, J_j) in series.

    Attributes
    ----------
    tau : ndarray — retardation times τ_j (s), > 0
    J : ndarray — compliances J_j (m/N), ≥ 0, not all zero
    residual_norm : float — weighted 2-norm of the fit residual Σ_i (w_i r_i)² ^½
        (m/N, times the weight's unit); NaN when the spectrum was not fitted
    J0 : float — instantaneous compliance (m/N), ≥ 0
    fluidity : float — flow rate φ = 1/η (m/(N·s)), ≥ 0
    n_samples : int — samples the spectrum was fitted to (0: not fitted)
    n_cells : int — log-time cells they were merged into (= n_samples when not thinned)

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models" (series elements add compliances; K* = 1/(sC(s)) at s = iω).
    """

    tau: np.ndarray
    J: np.ndarray
    residual_norm: float = float("nan")
    J0: float = 0.0
    fluidity: float = 0.0
    n_samples: int = 0
    n_cells: int = 0
    _sum_J: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        tau = _frozen_array(self.tau).ravel()
        J = _frozen_array(self.J).ravel()
        if tau.shape != J.shape or tau.size == 0:
            raise UserInputError(
                f"tau and J must be non-empty and of equal length, got {tau.size} and {J.size}"
            )
        if not (np.all(np.isfinite(tau)) and np.all(tau > 0)):
            raise UserInputError("tau must be positive and finite (s)")
        if not (np.all(np.isfinite(J)) and np.all(J >= 0)):
            raise UserInputError("J must be non-negative and finite (m/N)")
        for name in ("J0", "fluidity"):
            value = float(getattr(self, name))
            if not (np.isfinite(value) and value >= 0):
                raise UserInputError(f"{name} must be non-negative and finite, got {value!r}")
            object.__setattr__(self, name, value)
        total = float(J.sum()) + self.J0
        if total <= 0 and self.fluidity == 0:
            raise UserInputError("J must not be all zero: the spectrum has no compliance")
        tau.setflags(write=False)
        J.setflags(write=False)
        object.__setattr__(self, "tau", tau)
        object.__setattr__(self, "J", J)
        object.__setattr__(self, "_sum_J", total)

    def __len__(self) -> int:
        return int(self.tau.size)

    @property
    def n_active(self) -> int:
        """Number of elements with J_j > 0."""
        return int(np.count_nonzero(self.J))

    @property
    def static_stiffness(self) -> float:
        """K*(0) = 1 / (J₀ + Σ J_j) (N/m); 0 with flow."""
        return 0.0 if self.fluidity > 0 else 1.0 / self._sum_J

    @property
    def long_time_compliance(self) -> float:
        """C(∞) = J₀ + Σ J_j (m/N); ``inf`` with flow."""
        return np.inf if self.fluidity > 0 else self._sum_J

    def compliance(self, t: ArrayLike) -> np.ndarray:
        """Creep compliance C(t) = J₀ + Σ J_j (1 − e^(−t/τ_j)) + φt (m/N) at times ``t`` ≥ 0 (s)."""
        t = np.asarray(t, dtype=float)
        if np.any(t < 0):
            raise UserInputError("times must be non-negative (s)")
        return self.J0 + np.tensordot(-np.expm1(-t[..., None] / self.tau), self.J, axes=1) + self.fluidity * t

    def s_compliance(self, s: ArrayLike) -> np.ndarray:
        """s·C(s) = J₀ + Σ J_j / (1 + sτ_j) + φ/s (m/N) for complex ``s`` (1/s)."""
        s = np.asarray(s, dtype=complex)
        total = self.J0 + np.tensordot(1.0 / (1.0 + s[..., None] * self.tau), self.J, axes=1)
        return total + self.fluidity / s if self.fluidity > 0 else total

    def impedance(self, omega: ArrayLike) -> np.ndarray:
        """K*(ω) = 1 / Σ J_j/(1 + iωτ_j) (N/m); ``omega`` in rad/s."""
        omega = np.asarray(omega, dtype=float)
        return 1.0 / self.s_compliance(1j * omega)


def default_tau(t: ArrayLike, per_decade: int = 8) -> np.ndarray:
    """Log-spaced retardation times from t_min/10 to t_max·10 (s).

    Parameters
    ----------
    t : array_like — sample times (s); the smallest positive one sets t_min
    per_decade : int — times per decade, ≥ 1

    Returns
    -------
    ndarray — τ_j (s), ascending, ``per_decade`` per decade, both ends included.
    """
    if int(per_decade) != per_decade or per_decade < 1:
        raise UserInputError(f"per_decade must be an integer >= 1, got {per_decade!r}")
    t = np.asarray(t, dtype=float)
    positive = t[t > 0]
    if positive.size == 0:
        raise UserInputError("t must contain at least one positive time (s)")
    lo = np.log10(positive.min()) - 1.0
    hi = np.log10(positive.max()) + 1.0
    n = int(np.ceil((hi - lo) * per_decade - 1e-9)) + 1
    return np.logspace(lo, hi, max(n, 2))


def retardation_spectrum(
    t: ArrayLike,
    C: ArrayLike,
    *,
    tau: ArrayLike | None = None,
    per_decade: int = 8,
    weights: ArrayLike | None = None,
    instantaneous: bool = False,
    flow: bool = False,
    max_samples: int = MAX_SPECTRUM_SAMPLES,
) -> RetardationSpectrum:
    """Fit a discrete retardation spectrum to a sampled creep compliance by NNLS.

    Solves min_J Σ_i [w_i (J₀ + Σ_j J_j (1 − e^(−t_i/τ_j)) + φ t_i − C_i)]² subject
    to J ≥ 0, J₀ ≥ 0, φ ≥ 0 (J₀ and φ only when asked for).  The result is
    deterministic (fixed τ grid, active-set NNLS).  More than ``max_samples``
    samples are merged into that many log-time cells first (samples at t = 0 are
    then dropped); ``n_samples`` and ``n_cells`` of the result say so.

    Parameters
    ----------
    t : array_like — sample times (s), ≥ 0, 1-D
    C : array_like — creep compliance C(t) (m/N), same shape as ``t``
    tau : array_like, optional — retardation times τ_j (s), > 0; default
        :func:`default_tau` (t_min/10 … t_max·10)
    per_decade : int — times per decade of the default grid (ignored if ``tau`` given)
    weights : array_like, optional — multiplies each residual row (≥ 0), e.g. so
        that every decade of time counts equally; default all ones
    instantaneous : bool — include J₀ (a spring in series)
    flow : bool — include φ = 1/η (a dashpot in series)
    max_samples : int — longest curve fitted sample by sample

    Returns
    -------
    RetardationSpectrum — with ``residual_norm`` the weighted residual 2-norm (m/N
    times the weights' unit).

    Raises
    ------
    UserInputError — shapes disagree, non-finite or negative values, C ≤ 0 everywhere
    ConvergenceError — NNLS reached its iteration limit

    References
    ----------
    docs/theory.md, "Creep test", "Fractional Kelvin–Voigt models"; C. L. Lawson and R. J. Hanson, Solving Least Squares Problems (1995).
    """
    t = np.asarray(t, dtype=float)
    C = np.asarray(C, dtype=float)
    if t.ndim != 1 or t.shape != C.shape or t.size == 0:
        raise UserInputError(
            f"t and C must be non-empty 1-D arrays of equal length, got {t.shape} and {C.shape}"
        )
    if not (np.all(np.isfinite(t)) and np.all(t >= 0)):
        raise UserInputError("t must be finite and non-negative (s)")
    if not np.all(np.isfinite(C)):
        raise UserInputError("C must be finite (m/N)")
    if weights is None:
        w = np.ones_like(t)
    else:
        w = np.asarray(weights, dtype=float)
        if w.shape != t.shape or not (np.all(np.isfinite(w)) and np.all(w >= 0)):
            raise UserInputError("weights must be finite, non-negative and shaped like t")
    tau_grid = default_tau(t, per_decade) if tau is None else np.asarray(tau, dtype=float).ravel()
    if tau_grid.size == 0 or not (np.all(np.isfinite(tau_grid)) and np.all(tau_grid > 0)):
        raise UserInputError("tau must be a non-empty array of positive finite times (s)")
    if np.max(C) <= 0:
        raise UserInputError("C must be positive somewhere: nothing to fit")
    scale = float(np.max(np.abs(w * C)))
    if scale == 0:
        raise UserInputError("weights are zero wherever C is non-zero: nothing to fit")

    n_samples = int(t.size)
    if t.size > max_samples:
        keep = (t > 0) & (w > 0)
        cells = thin(t[keep], C[keep], w[keep], int(max_samples))
        t, C, w = cells.t, cells.C, cells.q
    # Scaling b to O(1) keeps NNLS's internal tolerances meaningful for C ~ 1e-9 m/N;
    # the flow column is t/t_max so that its coefficient is O(1) too.
    t_max = float(np.max(t))
    columns = [-np.expm1(-t[:, None] / tau_grid[None, :])]
    if instantaneous:
        columns.append(np.ones((t.size, 1)))
    if flow:
        columns.append((t / t_max)[:, None])
    A = w[:, None] * np.hstack(columns)
    b = w * C / scale
    try:
        x, rnorm = nnls(A, b, maxiter=max(50 * A.shape[1], 1000))
    except RuntimeError as exc:
        raise ConvergenceError(
            f"NNLS retardation-spectrum fit did not converge: {exc}",
            diagnostics={"n_tau": int(tau_grid.size), "n_samples": int(t.size)},
        ) from exc
    x = x * scale
    J, extra = x[: tau_grid.size], list(x[tau_grid.size:])
    J0 = extra.pop(0) if instantaneous else 0.0
    fluidity = extra.pop(0) / t_max if flow else 0.0
    if not (np.any(J > 0) or J0 > 0 or fluidity > 0):
        raise ConvergenceError(
            "NNLS retardation-spectrum fit returned all-zero compliances",
            diagnostics={"n_tau": int(tau_grid.size), "residual_norm": float(rnorm * scale)},
        )
    return RetardationSpectrum(tau=tau_grid, J=J, residual_norm=float(rnorm * scale), J0=J0, fluidity=fluidity,
                               n_samples=n_samples, n_cells=int(t.size))


def model_free_impedance(t: ArrayLike, C: ArrayLike, omega: ArrayLike, **kw) -> np.ndarray:
    """K*(ω) (N/m) at ``omega`` (rad/s) from sampled C(t) via :func:`retardation_spectrum`.

    ``t`` (s), ``C`` (m/N) and keyword arguments as for :func:`retardation_spectrum`.
    """
    return retardation_spectrum(t, C, **kw).impedance(omega)


def default_omega() -> np.ndarray:
    """The default frequency grid: 201 points log-spaced over 1e-4 … 1e6 rad/s."""
    return np.logspace(-4.0, 6.0, 201)


@dataclass(frozen=True, eq=False)
class Spectra:
    """Frequency tables of a rheological model.

    Attributes
    ----------
    omega : ndarray — angular frequency ω (rad/s)
    storage : ndarray — storage stiffness K'(ω) (N/m)
    loss : ndarray — loss stiffness K''(ω) (N/m)
    damping : ndarray — damping B(ω) = K''/ω (N·s/m)
    loss_tangent : ndarray — K''/K' (dimensionless)

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models".
    """

    omega: np.ndarray
    storage: np.ndarray
    loss: np.ndarray
    damping: np.ndarray
    loss_tangent: np.ndarray


def spectra(model, omega: ArrayLike | None = None) -> Spectra:
    """Tabulate K', K'', B and K''/K' of ``model`` over ``omega``.

    Parameters
    ----------
    model : any record with ``impedance(omega)`` (element, chain, spectrum)
    omega : array_like, optional — angular frequencies (rad/s), positive and
        finite, 1-D; default :func:`default_omega`

    Returns
    -------
    Spectra

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models".
    """
    omega = default_omega() if omega is None else np.asarray(omega, dtype=float)
    if omega.ndim != 1 or omega.size == 0:
        raise UserInputError(f"omega must be a non-empty 1-D array, got shape {omega.shape}")
    if not (np.all(np.isfinite(omega)) and np.all(omega > 0)):
        raise UserInputError("omega must be positive and finite (rad/s)")
    k = np.asarray(model.impedance(omega), dtype=complex)
    return Spectra(
        omega=_frozen_array(omega),
        storage=_frozen_array(k.real),
        loss=_frozen_array(k.imag),
        damping=_frozen_array(k.imag / omega),
        loss_tangent=_frozen_array(k.imag / k.real),
    )
