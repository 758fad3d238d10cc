"""Coupled film–pad solvers (SPEC §6–§7, §10): pure computation, no files, no figures.

(Also: ``history_load`` — prescribed W(t), U(t); ``history_steppers`` — one step of each pad
kind under them; ``history`` — the transient run, docs/transient.md.)

=====================  ==========================================="""
