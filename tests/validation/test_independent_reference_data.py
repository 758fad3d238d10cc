"""The independent converged reference (tests/validation/data/independent_reference.json).

Source: ``benchmarks/reference/independent_thin_film.py``, a separate discretisation of
the steady flexible bearing written from docs/theory.md (P2 triangles graded into the
outlet corner, a Galerkin P2 film on the pad's top nodes, one monolithic Newton system);
it imports nothing from porolube.  These tests check the stored data's schema and
self-consistency (the extrapolation can be redone from the stored levels), and, cheaply,
the independent solver itself: a very stiff pad against the rigid plane slider's closed
forms, and a manufactured solution for its P2 pad operator with its observed order.
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "validation" / "data" / "independent_reference.json"
sys.path.insert(0, str(ROOT / "benchmarks" / "reference"))

import independent_thin_film as ref  # noqa: E402
import thin_film_fe as fe  # noqa: E402
import thin_film_solve as ts  # noqa: E402

FIELDS = {"value", "uncertainty", "finest", "observed_order", "levels", "status"}


@pytest.fixture(scope="module")
def data():
    return json.loads(DATA.read_text(encoding="utf-8"))


def test_every_design_of_the_grid_is_there(data):
    assert set(data["designs"]) == set(ref.DESIGNS)


def test_schema_and_self_consistency(data):
    for name, d in data["designs"].items():
        design = ref.DESIGNS[name]
        assert d["design"] == {"E0_Pa": design.E0, "k_m2": design.k,
                               "load_N_per_m": design.W}, name
        assert d["method"] and d["command"].startswith(
            "python benchmarks/reference/independent_thin_film.py"), name
        assert d["seconds"] > 0 and len(d["levels"]) == len(d["level_seconds"]) >= 3
        for key in ref.STEADY_KEYS:
            q = d["quantities"][key]
            assert FIELDS <= set(q), (name, key)
            levels = q["levels"]
            assert len(levels) == len(d["levels"]) >= 3, (name, key)
            assert q["finest"] == levels[-1]
            assert q["uncertainty"] is not None and q["uncertainty"] >= 0
            # the finest level lies within the stated uncertainty of the extrapolated value
            assert abs(q["value"] - q["finest"]) <= q["uncertainty"] * (1 + 1e-12) + 1e-300
            # the extrapolation can be redone from the stored levels
            again = ref.extrapolate(levels)
            assert again["status"] == q["status"], (name, key)
            assert again["value"] == pytest.approx(q["value"], rel=1e-14, abs=0)
            if q["observed_order"] is not None:
                p = math.log2(abs(levels[-2] - levels[-3]) / abs(levels[-1] - levels[-2]))
                assert p == pytest.approx(q["observed_order"], rel=1e-12)
        v = {k: d["quantities"][k]["value"] for k in ref.STEADY_KEYS}
        assert v["steady.h_o_m"] > 0 and v["steady.min_film_m"] > 0
        assert v["steady.min_film_m"] <= v["steady.h_o_m"] * (1 + 1e-9)
        assert v["linear.stiffness_N_per_m2"] > 0 and v["linear.damping_Ns_per_m2"] > 0
        assert v["creep.final_compliance_m2_per_N"] > 0
        # the secant C(∞) over +2 % of load is at most the tangent compliance 1/K (h_o(W)
        # is convex): 0.94–0.99 on most designs, 0.68 and 0.75 on the 1 MPa pads, whose
        # h_o(W) bends sharply near 600 N/m
        ck = v["creep.final_compliance_m2_per_N"] * v["linear.stiffness_N_per_m2"]
        assert 0.5 < ck <= 1.0 + 1e-3, (name, ck)


def test_the_reference_is_converged_to_better_than_half_a_percent(data):
    """What the reference is for: judging 1 % targets needs a reference well inside 1 %."""
    for name, d in data["designs"].items():
        for key in ref.STEADY_KEYS:
            q = d["quantities"][key]
            assert q["uncertainty"] <= 5e-3 * abs(q["value"]), (name, key, q["uncertainty"])


def test_stiff_pad_reproduces_the_rigid_plane_slider():
    """E0 = 1.5e12 Pa (1e5 × the reference), k = 0: h_o, K and B of the rigid slider
    (docs/theory.md: 18.2712 µm, 6.5591e7 N/m², 6.8750e7 N·s/m² at 600 N/m), to the O(1/E0)
    deflection (2.6e-6 in h_o, 4.3e-6 in K and 1.5e-7 in B on the base mesh: the package's
    E0 × 1e4 study in docs/validation.md measured 2.66e-5, the same O(1/E0))."""
    mesh = fe.graded_mesh(ref.BASE_MESH, 0)
    bearing = ts.Bearing(fe.pad_matrices(mesh, 15e6 * 1e5, 0.0))
    st = bearing.continuation(600.0)
    K, _ = bearing.tangent(st)
    B = bearing.damping(st)
    h_exact = fe.rigid_slider(600.0)
    assert h_exact == pytest.approx(18.2712e-6, rel=1e-5)
    h_i = h_exact + fe.TILT
    K_exact = 6 * fe.MU * fe.U * fe.L**2 * fe.TILT / (h_i * h_exact * (h_i + h_exact) ** 2)
    B_exact = 2 * fe.L * 600.0 / (fe.TILT * fe.U)
    assert K_exact == pytest.approx(6.5591e7, rel=1e-4)
    assert B_exact == pytest.approx(6.8750e7, rel=1e-4)
    assert st.h_o == pytest.approx(h_exact, rel=1e-5)
    assert K == pytest.approx(K_exact, rel=1e-5)
    assert B == pytest.approx(B_exact, rel=1e-6)
    # the glued incompressible pad keeps its volume: ∫u_y dx = 0 over the top, exactly
    u, _, _, _ = bearing.fields(st.x)
    uy = u[bearing.pad.uy_top]
    assert abs(bearing.v @ uy) <= 1e-9 * np.abs(uy).max() * fe.L


def test_manufactured_solution_for_the_pad_operator_converges_at_order_three():
    """u = (A, B) sin(πx/L) sin(πy/H) (zero on the whole boundary) with the body force
    f = −∇·σ(u): the P2 elastic operator's L2 error falls at order 3 (slope within 0.25)."""
    from skfem import Basis, ElementTriP2, ElementVector, Functional, LinearForm, MeshTri, solve, \
        condense

    G, lam = 1.0e6, 1.5e6
    a, b = np.pi / fe.L, np.pi / fe.H
    A, Bc = 1e-5, -2e-5

    def exact(x, y):
        s = np.sin(a * x) * np.sin(b * y)
        return A * s, Bc * s

    @LinearForm
    def load(v, w):
        x, y = w.x
        s = np.sin(a * x) * np.sin(b * y)
        cc = np.cos(a * x) * np.cos(b * y)
        gd = (-A * a**2 * s + Bc * a * b * cc, A * a * b * cc - Bc * b**2 * s)
        f1 = G * (a**2 + b**2) * A * s - (G + lam) * gd[0]
        f2 = G * (a**2 + b**2) * Bc * s - (G + lam) * gd[1]
        return f1 * v[0] + f2 * v[1]

    @Functional
    def err2(w):
        e1, e2 = exact(*w.x)
        return (w["uh"][0] - e1) ** 2 + (w["uh"][1] - e2) ** 2

    sizes, errors = [], []
    for n in (4, 8, 16):
        m = MeshTri.init_tensor(np.linspace(0, fe.L, 2 * n + 1), np.linspace(-fe.H, 0, n + 1))
        ub = Basis(m, ElementVector(ElementTriP2()), intorder=6)
        K = fe.elastic_form.assemble(ub, G=G, lam=lam)
        u = solve(*condense(K, load.assemble(ub), D=ub.get_dofs()))
        errors.append(np.sqrt(err2.assemble(ub, uh=ub.interpolate(u))))
        sizes.append(fe.H / n)
    slope = np.polyfit(np.log(sizes), np.log(errors), 1)[0]
    print(f"manufactured solution: L2 errors {errors}, slope {slope:.3f}")
    assert slope == pytest.approx(3.0, abs=0.25), (slope, errors)
