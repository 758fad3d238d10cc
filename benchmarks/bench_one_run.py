"""Benchmark: one ``porolube.run(case, "creep")`` of a case file, nothing written.

    .venv/bin/python benchmarks/bench_one_run.py CASE.toml

It uses only what every version of the package has (``load_case`` and ``run`` with an
analysis name), so the same script times an earlier commit: put that commit's ``src`` first
on ``PYTHONPATH`` and give it that commit's case file (docs/performance.md, "Error estimates
and the corner-refined mesh").
"""
from __future__ import annotations

import sys


def main(argv: list[str]) -> int:
    import porolube
    from porolube.io.case import load_case

    if len(argv) != 1:
        print("usage: bench_one_run.py CASE.toml", file=sys.stderr)
        return 2
    result = porolube.run(load_case(argv[0]), "creep")
    print(porolube.__file__, result.status)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
