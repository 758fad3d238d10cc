"""Coupled film–pad solvers (SPEC §6–§7, §10): pure computation, no files, no figures.

=====================  ==========================================="""
