"""Pad fields at the mesh vertices, for output and plots (docs/theory.md, "Pad equations and boundary conditions").

Displacement and pore pressure are the finite-element values at the vertices; effective
stress and Darcy flux are L2 projections of their quadrature-point values onto Q1.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from porolube.pad.poroviscoelastic import PoroviscoelasticPad
from porolube.pad.records import PadState


@dataclass(frozen=True)
class PadFields:
    """Vertex fields of one pad state.

    Attributes
    ----------
    points : ndarray — (n_v, 2) vertex coordinates (m)
    cells : ndarray — (n_c, 4) quadrilateral vertex indices, counter-clockwise
    displacement : ndarray — (n_v, 2) u (m)
    pore_pressure : ndarray or None — (n_v,) p (Pa); None for a dry pad
    effective_stress : ndarray — (n_v, 4) σ'_xx, σ'_yy, σ'_zz, σ'_xy (Pa), tension positive
    darcy_flux : ndarray — (n_v, 2) w = −(k/μ)∇p (m/s); zero where k = 0 or dry
    t : float — time (s)
    """

    points: np.ndarray
    cells: np.ndarray
    displacement: np.ndarray
    pore_pressure: np.ndarray | None
    effective_stress: np.ndarray
    darcy_flux: np.ndarray
    t: float

    @property
    def total_stress(self) -> np.ndarray:
        """σ = σ' − p I (Pa), (n_v, 4) in the order of ``effective_stress``."""
        if self.pore_pressure is None:
            return self.effective_stress
        out = self.effective_stress.copy()
        out[:, :3] -= self.pore_pressure[:, None]
        return out


def pad_fields(pad: PoroviscoelasticPad, state: PadState) -> PadFields:
    """Vertex fields of ``state``.

    The effective stress follows the hereditary integrals: with u_G = g∞ u + Σ g_i H_i and
    u_K = k∞ u + Σ k_i H_i,  σ' = 2 G0 dev ε(u_G) + K0 ∇·u_K I  (saturated, k > 0); the
    volumetric part is absent at k = 0 (where p carries the mean stress) and is −p̂ for the
    dry pad.

    Parameters
    ----------
    pad : PoroviscoelasticPad — the model that produced ``state``
    state : PadState

    References
    ----------
    docs/theory.md, "Pad equations and boundary conditions", "Pad: poroviscoelastic finite elements".
    """
    mat, ops = pad.material, pad.ops
    bu, bp = ops.basis_u, ops.basis_p
    pr = mat.prony
    g = np.asarray(pr.g)
    k = np.asarray(pr.k)
    u_G = pr.g_inf * state.u + (g @ state.history if pr.n_terms else 0.0)
    u_K = pr.k_inf * state.u + (k @ state.history if pr.n_terms else 0.0)
    grad_G = bu.interpolate(u_G).grad  # (2, 2, n_el, n_qp)
    eps = 0.5 * (grad_G + np.swapaxes(grad_G, 0, 1))
    tr = eps[0, 0] + eps[1, 1]
    G0 = mat.shear_modulus
    s_xx = 2 * G0 * (eps[0, 0] - tr / 3)
    s_yy = 2 * G0 * (eps[1, 1] - tr / 3)
    s_zz = 2 * G0 * (-tr / 3)
    s_xy = 2 * G0 * eps[0, 1]
    if not mat.saturated:
        volumetric = -np.asarray(bp.interpolate(state.p))
    elif mat.incompressible:
        volumetric = np.zeros_like(tr)
    else:
        grad_K = bu.interpolate(u_K).grad
        volumetric = mat.bulk_modulus * (grad_K[0, 0] + grad_K[1, 1])
    stress = np.column_stack([bp.project(c) for c in (s_xx + volumetric, s_yy + volumetric,
                                                      s_zz + volumetric, s_xy)])
    if pad.drained:
        gp = bp.interpolate(state.p).grad
        flux = np.column_stack([bp.project(-mat.mobility * gp[0]), bp.project(-mat.mobility * gp[1])])
    else:
        flux = np.zeros((bp.N, 2))
    displacement = np.column_stack([state.u[bu.nodal_dofs[0]], state.u[bu.nodal_dofs[1]]])
    return PadFields(
        points=pad.pad_mesh.mesh.p.T.copy(),
        cells=pad.pad_mesh.mesh.t.T.copy(),
        displacement=displacement,
        pore_pressure=np.asarray(state.p).copy() if mat.saturated else None,
        effective_stress=stress,
        darcy_flux=flux,
        t=float(state.t),
    )
