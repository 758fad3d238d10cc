"""Quick against default: the differences stay within the bounds the quick report states (issue 13).

One rigid and one flexible configuration are run both ways (the default numerics and
``--quick``) and every quantity the study reports (h_o; linear K, B; the fitted elements;
C(t) at four times; the direct K′, K″ at four frequencies; the load capacity) is compared
with the bounds shipped in ``porolube/data/quick_bounds.json``, which the quick report
prints.  The bounds were measured by ``benchmarks/reproduce_quick_vs_default.py`` over all
ten configurations; when the numerics change they must be measured again, and this test
says so.
"""
from __future__ import annotations

import pytest

from porolube.analysis.reproduce import case_quantities, quantity_differences, quick_bounds, run_study
from porolube.report.report import bound_groups, format_bound, report_markdown

#: the cheapest configurations at the default numerics (measured: docs/performance.md)
NAMES = ("rigid_porous_k1e-14", "flexible_porous_k1e-14")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def studies(tmp_path_factory):
    out = tmp_path_factory.mktemp("quick_vs_default")
    return {mode: run_study(out / mode, quick=mode == "quick", names=NAMES, plots=False)
            for mode in ("default", "quick")}


def test_bounds_ship_for_every_configuration():
    from porolube.analysis.reproduce import CONFIGURATIONS

    bounds = quick_bounds()
    assert bounds is not None, "porolube/data/quick_bounds.json is missing: run benchmarks/reproduce_quick_vs_default.py"
    assert sorted(bounds["bounds"]) == sorted(CONFIGURATIONS)
    for name, b in bounds["bounds"].items():
        assert all(v >= bounds["measured"][name][k] for k, v in b.items()), name


@pytest.mark.parametrize("name", NAMES)
def test_quick_values_are_within_the_stated_bounds(studies, name):
    bounds = quick_bounds()["bounds"][name]
    default, quick = studies["default"].case(name), studies["quick"].case(name)
    diff = quantity_differences(case_quantities(quick), case_quantities(default))
    assert sorted(diff) == sorted(bounds), "the quantities compared changed: measure the bounds again"
    over = {k: (v, bounds[k]) for k, v in diff.items() if v > bounds[k]}
    assert not over, f"{name}: quick differs from default beyond the stated bounds {over}; measure them again " \
                     "(benchmarks/reproduce_quick_vs_default.py) if the numerics changed on purpose"


def test_the_quick_report_states_these_bounds(studies):
    md = report_markdown(studies["quick"], [])
    table = md.split("## Quick against default")[1].split("## Provenance")[0]
    for name in NAMES:
        groups = bound_groups(quick_bounds()["bounds"][name])
        row = next(line for line in table.splitlines() if line.startswith(f"| {name} |"))
        for title, value in groups.items():
            assert format_bound(value, absolute="absolute" in title) in row, (name, title)
