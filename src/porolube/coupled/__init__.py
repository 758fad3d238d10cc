"""Coupled film–pad solvers (SPEC §6–§7, §10).

===================  ==================================================
module               its one job
===================  ==================================================
``rigid``            rigid-pad bearing record and its (P, h_o) system
``steady``           load-controlled steady state (Newton, line search)
``linear``           stiffness K and squeeze damping B by linearisation
``creep``            creep test: adaptive BDF2 on the index-1 DAE
``run``              whole-case pipeline and its output files
``flexible``         flexible pad condensed onto the film; steady state
``continuation``     steady branch h_o(W) past folds; load capacity
``flexible_creep``   creep test of a flexible pad (variable-step BDF3, balances)
``flexible_run``     the whole flexible case; load-curve output; extra files
``flexible_plots``   film against the rigid pad, pad fields, load curve
``harmonic``         direct K*(ω): linearised bearing, one complex solve per s
===================  ==================================================
"""
