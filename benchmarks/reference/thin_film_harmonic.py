"""Direct impedance K*(iω) = −δW/δh_o of the linearised film + dynamic pad (independent).

About a converged steady state (thin_film_solve.State), every field moves as e^{st}.  The
monolithic system is linearised with the same exact film derivatives, and the pad becomes
its s-domain form (docs/theory.md, "Frequency domain"): skeleton moduli φ(s) times the
instantaneous ones (g_i = k_i), the Biot mass balance s∇·u − (k/μ)∇²p = 0 (weak form
s∫q∇·u + (k/μ)∫∇p·∇q = reaction), whose top reaction is minus the flux into the film,
and for k = 0 the incompressible, shear-only pad.  The film's squeeze term is s∫δh ψ_i dx
with δh = δh_o − δu_y.  With δh_o = 1 one complex sparse solve gives δP, and
K*(s) = −∫δP dx.  As s → 0 it tends to the steady stiffness K (checked by the caller).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

import thin_film_fe as fe
import thin_film_solve as ts


def impedance(bearing: ts.Bearing, st: ts.State, frequencies_hz) -> list[complex]:
    """K*(i 2π f) (N/m² per unit depth) at each frequency f (Hz)."""
    out = []
    pad = bearing.pad
    g = pad.grid
    t = fe.film_terms(g, st.P, st.h, bearing.phi)
    n = bearing.size
    J_real, _ = bearing.jacobian(t)
    col = bearing.column_scales(st.load, st.h_o)
    row = 1.0 / np.maximum(abs(J_real) @ col, 1e-300)
    keep = np.arange(n - 1)                      # drop the load row; h_o column → rhs
    for f in frequencies_hz:
        s = 2j * np.pi * f
        dyn = ts.Bearing(pad, fraction=complex(fe.prony_fraction(s)))
        J, _ = dyn.jacobian(t)
        extra = []
        if bearing.k > 0:
            # s ∫ q ∇·u on every free pressure row (interior Darcy and the top's reaction)
            Bt = (pad.div[pad.u_free][:, pad.p_free]).T.tocoo()
            extra.append(sp.coo_matrix((s * Bt.data, (bearing.nu + Bt.row, Bt.col)),
                                       shape=(n, n)))
        # film squeeze s ∫ δh ψ_i dx, δh = δh_o − δu_y (the corners' u_y are fixed)
        M = pad.top_mass[1:-1][:, 1:-1].tocoo()
        extra.append(sp.coo_matrix((-s * M.data, (bearing.P_pos[M.row], bearing.uy_pos[M.col])),
                                   shape=(n, n)))
        m1 = np.asarray(pad.top_mass.sum(axis=1)).ravel()[1:-1]
        extra.append(sp.coo_matrix((s * m1, (bearing.P_pos, np.full(g.n - 2, bearing.h_pos))),
                                   shape=(n, n)))
        J = (J + sum(extra[1:], extra[0])).tocsr()
        A = J[keep][:, keep]
        b = -np.asarray(J[keep][:, [bearing.h_pos]].todense()).ravel()
        Areg = A
        if bearing.k == 0:
            pm = pad.pmass.tocoo()
            eps = -ts.REGULARISATION * dyn.q_scale
            Areg = A + sp.coo_matrix((eps * pm.data, (pm.row + bearing.nu, pm.col + bearing.nu)),
                                     shape=A.shape)
        r, c = row[keep], col[keep]
        lu = ts.splu(sp.diags(r) @ Areg @ sp.diags(c))
        Ae = sp.diags(r) @ A @ sp.diags(c)
        z = lu.solve(r * b)
        for _ in range(10):
            res = r * b - Ae @ z
            if np.abs(res).max() < 1e-13 * np.abs(r * b).max():
                break
            z = z + lu.solve(res)
        dx = c * z
        out.append(complex(-(bearing.v[1:-1] @ dx[bearing.P_pos])))
    return out
