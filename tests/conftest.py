"""The test tiers and how the suite runs in parallel (pytest-xdist).

``python3 dev.py test`` runs everything over the cores (``-n auto --dist loadgroup``);
``python3 dev.py test --fast`` leaves out what is marked ``full`` here: the statistical
suite (model selection over noise draws), the browser tests, the flexible-pad creep
suite, the whole-study and whole-sweep end-to-end runs, every test marked ``slow``, and
every test that took more than :data:`FAST_LIMIT_S` in the full run recorded in
``tests/durations.json`` (a module-scoped fixture's set-up counts for each test that uses
it).  A test not recorded there is in the fast tier.  Refresh the record with
``PYTEST_STORE_DURATIONS=tests/durations.json python3 dev.py test``.

Parallel safety
---------------
* A module with its own module-scoped fixture (a study, a sweep, an earlier run computed
  once for its tests) runs on one worker, so the fixture is computed once, not once per
  worker: its tests get the xdist group of their file.
* Tests that send signals at chosen moments, fork, or drive a browser or a server under
  load are timing-sensitive: each such file is in a named group (:data:`GROUPS`), so its
  tests run one after another on one worker, never beside each other.
* The longest units are scheduled first (:data:`FIRST`), so no worker is left with a long
  test at the end while the other idles.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

#: A test that took longer than this in the recorded full run (s, setup + call + teardown) is ``full``.
FAST_LIMIT_S = 0.5
DURATIONS = Path(__file__).with_name("durations.json")

#: Files that run only in the full suite (their tests are marked ``full``).
FULL_ONLY = {
    "tests/verification/test_fitting_selection.py": "statistical: model selection over noise draws",
    "tests/verification/test_explore_browser.py": "browser",
    "tests/verification/test_flexible_creep.py": "the flexible-pad creep suite",
    "tests/verification/test_reproduce_quick.py": "the quick study against its stated bounds",
    "tests/verification/test_sweep_example.py": "the worked design sweep end to end",
    "tests/verification/test_sweep_resume.py": "a sweep stopped by SIGTERM and resumed",
    "tests/verification/test_explore_load.py": "the explorer under load (bursts of page loads, a browser)",
}
#: Kept in the fast tier whatever they cost, so that it exercises every module: a fit with its
#: files and figures, the explorer's page, sweeps (one with its figures), a run with its figures.
ALWAYS_FAST = {
    "tests/regression/test_fit_cli.py::test_a_fit_that_fails_its_checks_writes_everything_and_exits_1",
    "tests/verification/test_explore.py::test_page_shows_the_base_case_and_follows_a_slider",
    "tests/verification/test_sweep.py::test_method_both_reports_fitted_beside_direct",
    "tests/regression/test_rigid_cases.py::test_cli_run_writes_complete_outputs",
    "tests/test_cli.py::test_run_and_fit_have_their_own_default_folders",  # the fit's figures
    "tests/test_output_folders.py::test_a_sweep_under_a_file_size_limit_is_exit_5_and_resumes_later",  # a sweep's
}
#: Module-scoped fixtures that run a whole study or sweep: the tests that use them are ``full``.
FULL_ONLY_FIXTURES = {
    "tests/verification/test_reproduce.py": {"study"},
    "tests/verification/test_sweep.py": {"two_workers", "one_worker"},
}
#: Timing-sensitive files, by group: a group's tests run one after another on one worker.
GROUPS = {
    "tests/test_interrupts.py": "signals",
    "tests/verification/test_sweep_resume.py": "signals",
    "tests/test_parallel_figures.py": "signals",
    "tests/test_output_signals.py": "signals",
    "tests/verification/test_explore_browser.py": "browser",
    "tests/verification/test_explore_load.py": "browser",
}
#: Scheduled first, in this order (the longest units of the full run, measured).
FIRST = (
    "tests/verification/test_reproduce.py",
    "tests/verification/test_fitting_selection.py",
    "tests/verification/test_reproduce_quick.py",
    "tests/verification/test_sweep_example.py",
    "tests/verification/test_sweep.py",
    "tests/test_interrupts.py",
    "tests/verification/test_sweep_resume.py",
    "tests/test_parallel_figures.py",
    "tests/verification/test_harmonic_poles.py",
    "tests/test_cli_properties.py",
)


def pytest_configure(config):
    config.addinivalue_line("markers", "full: runs in the full suite only, not in dev.py test --fast")


def _path(item) -> str:
    return item.nodeid.split("::", 1)[0]


def _recorded() -> dict[str, dict[str, float]]:
    try:
        return json.loads(DURATIONS.read_text(encoding="utf-8"))["tests"]
    except (OSError, ValueError, KeyError):
        return {}


def _module_fixtures(item) -> set[str]:
    """The module-scoped fixtures defined in ``item``'s own file that it uses."""
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return set()
    return {name for name, defs in info.name2fixturedefs.items()
            for d in defs if d.scope in ("module", "package") and d.baseid.split("::", 1)[0] == _path(item)}


@pytest.hookimpl(tryfirst=True)  # before the -m selection, which must see the ``full`` marks
def pytest_collection_modifyitems(config, items):
    recorded = _recorded()
    # what each module fixture cost: the set-up of the first test that used it (the costliest set-up
    # recorded among the tests that use it)
    fixture_cost: dict[tuple[str, str], float] = {}
    for item in items:
        for name in _module_fixtures(item):
            key = (_path(item), name)
            fixture_cost[key] = max(fixture_cost.get(key, 0.0), recorded.get(item.nodeid, {}).get("setup", 0.0))
    for item in items:
        path = _path(item)
        fixtures = _module_fixtures(item)
        own = recorded.get(item.nodeid, {})
        cost = own.get("call", 0.0) + own.get("teardown", 0.0) + max(
            [own.get("setup", 0.0)] + [fixture_cost[(path, f)] for f in fixtures])
        if (path in FULL_ONLY or item.get_closest_marker("slow") is not None
                or (cost > FAST_LIMIT_S and item.nodeid not in ALWAYS_FAST)
                or set(getattr(item, "fixturenames", ())) & FULL_ONLY_FIXTURES.get(path, set())):
            item.add_marker(pytest.mark.full)
        group = GROUPS.get(path) or (path if fixtures else None)
        if group is not None:
            item.add_marker(pytest.mark.xdist_group(group))
    rank = {p: i for i, p in enumerate(FIRST)}
    items.sort(key=lambda item: rank.get(_path(item), len(rank)))  # stable: a file's tests keep their order


# --------------------------------------------------------------------------- recording the durations

_TIMES: dict[str, dict[str, float]] = {}


def pytest_runtest_logreport(report):
    if os.environ.get("PYTEST_STORE_DURATIONS"):
        _TIMES.setdefault(report.nodeid, {})[report.when] = round(report.duration, 2)


def pytest_sessionfinish(session, exitstatus):
    target = os.environ.get("PYTEST_STORE_DURATIONS")
    if not target or hasattr(session.config, "workerinput"):  # the controller writes, not each worker
        return
    tests = {k: {p: v for p, v in e.items() if v} for k, e in sorted(_TIMES.items()) if sum(e.values()) >= 0.05}
    record = {"about": "seconds per test phase of the full run (tests taking 0.05 s or more); written by "
                       "PYTEST_STORE_DURATIONS=tests/durations.json python3 dev.py test",
              "measured_with": os.environ.get("PYTEST_DURATIONS_NOTE", "python3 dev.py test"), "tests": tests}
    Path(target).write_text(json.dumps(record, indent=0) + "\n", encoding="utf-8")
