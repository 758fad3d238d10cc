"""Analyses: what a user asks of a bearing, strung together from the solvers (docs/architecture.md).

=================  =======================================================
module             its one job
=================  =======================================================
``run``            ``run(case, analyses)``: one entry point for every bearing
``results``        RunResult, StepFailure, Timings: the records of a run
``width_accuracy`` error estimates of a finite-width run (coarser companion)
``harmonic``       direct K*(ω), its poles and modes, fitted against direct
``fit_creep``      ``fit_creep(data)``: the pipeline behind ``porolube fit``
``fit_data``       ``fit_data(files)``: relaxation, oscillation, histories, joint fits
``runner``         many cases as tasks: Dask LocalCluster, a scheduler, or here
``sweep``          ``run_sweep(spec, out)``: ``porolube sweep``, resumable
``reproduce``      the reference study: every configuration, read back, compared
``history``        a case's load and speed history, its cycles and harmonics
``reproduce_job``  ``porolube reproduce``: run the study, write its report, progress, summary
=================  =======================================================

Solvers live in :mod:`porolube.coupled` and write no files; files are written by
:mod:`porolube.io.outputs` from the records returned here.
"""
