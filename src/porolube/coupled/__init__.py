"""Coupled film–pad solvers (SPEC §6–§7, §10): pure computation, no files, no figures.

=====================  ==================================================
module                 its one job
=====================  ==================================================
``models``             BearingModel protocol and the MODELS registry
``bearing``            the slider over the film grid; Newton scales
``records``            SteadyResult, CreepResult, LoadCurve; the settling rule
``newton``             the damped Newton both kinds of pad use
``rigid``              rigid-pad bearing and its (P, h_o) system
``steady``             rigid pad: load-controlled steady state, W(h_o)
``creep``              rigid pad: creep test, adaptive BDF2 on the DAE
``flexible``           flexible pad condensed onto the film
``flexible_steady``    flexible pad: steady state (Newton, continuation)
``continuation``       flexible pad: branch h_o(W) past folds; capacity
``flexible_creep``     flexible pad: creep test with per-step balances
``linear``             stiffness K and squeeze damping B, both kinds
``harmonic``           linearised bearing: K*(s), one complex solve per s
=====================  ==================================================
"""
