"""Mesh convergence of the reference pad's surface deflection (docs/theory.md, "Reference parameters", "Pad equations and boundary conditions"; docs/validation.md, "Pad").

The reference pad (L = 25 mm, H = 6.25 mm, glued walls and base) under the parabolic film
pressure P(x) = 1.5 (W/L) · 4x(L − x)/L² that carries W = 600 N/m, in its steady state.
Uniform meshes of 2n × n/2 Q2 cells; the observed order of the mid-surface deflection
comes from three successive meshes.  The glued top corners, where the loaded surface meets
a clamped wall, are singular points of the elastic field; the incompressible (k = 0) pad
feels them most, and converges at order ≈ 1 rather than 2 (see docs/validation.md).
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import PadMaterial, PoroviscoelasticPad

L, H, W = 25e-3, 6.25e-3, 600.0


def _mid_deflection(material, n):
    mesh = pad_mesh(L, H, 2 * n, n // 2)
    pad = PoroviscoelasticPad(mesh, material)
    P = 1.5 * W / L * 4 * mesh.x_nodes * (L - mesh.x_nodes) / L**2
    state, resp = pad.steady_state(P)
    # the load carried is the integral of the nodal pressure's linear interpolant
    assert np.sum(pad.ops.nodal_length * P) == pytest.approx(np.trapezoid(P, mesh.x_nodes), rel=1e-12)
    probe = pad.ops.basis_u.probes(np.array([[L / 2], [0.0]]))
    return float((probe @ state.u)[1])


@pytest.mark.parametrize("material, ns, order_range, expected_um", [
    (PadMaterial.reference(saturated=False), (8, 16, 32), (1.8, 2.2), -60.5118),
    (PadMaterial.reference(permeability=1e-14), (8, 16, 32), (1.8, 2.2), -13.0687),
    (PadMaterial.reference(permeability=0.0), (16, 32, 64), (0.8, 1.4), -9.3238),
], ids=["dry", "drained k=1e-14", "k=0"])
def test_reference_pad_deflection_converges(material, ns, order_range, expected_um):
    u = np.array([_mid_deflection(material, n) for n in ns])
    order = np.log2((u[1] - u[0]) / (u[2] - u[1]))
    assert order_range[0] < order < order_range[1]
    extrapolated = u[2] + (u[2] - u[1]) / (2**order - 1)
    # the Richardson estimate agrees with the 256 × 64-cell solution (computed once, listed in
    # docs/validation.md) within 0.05 %, and the finest mesh here is within 0.5 % of it
    assert extrapolated * 1e6 == pytest.approx(expected_um, rel=5e-4)
    assert abs(u[2] - extrapolated) < 5e-3 * abs(extrapolated)
