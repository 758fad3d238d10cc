"""Coupled film–pad solvers (docs/theory.md, "Steady state", "Creep test", "Closed-form checks"): pure computation, no files, no figures.

(Also: ``history_load`` — prescribed W(t), U(t); ``history_steppers`` — one step of each pad
kind under them; ``history`` — the transient run, docs/transient.md; ``rigid_width`` and
``width_model`` — a rigid pad of finite width and its model; ``flexible_width`` and
``flexible_width_model`` — a flexible pad of finite width (steady state, K, B) and its model,
docs/finite-width.md.)

=====================  ==========================================="""
