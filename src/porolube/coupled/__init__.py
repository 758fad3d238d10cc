"""Coupled film–pad solvers (SPEC §6–§7, §10).

=================  ==================================================
module             its one job
=================  ==================================================
``rigid``          rigid-pad bearing record and its (P, h_o) system
``steady``         load-controlled steady state (Newton, line search)
``linear``         stiffness K and squeeze damping B by linearisation
``creep``          creep test: adaptive BDF2 on the index-1 DAE
``run``            whole-case pipeline and its output files
=================  ==================================================
"""
