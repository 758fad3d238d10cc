"""Finite-element pad models on structured, graded meshes (docs/theory.md, "Pad equations and boundary conditions").

=====================  ==================================================================
module                 its one job
=====================  ==================================================================
``mesh``               graded structured quadrilateral pad meshes
``mesh_defaults``      the default wall and surface cells (pure arithmetic)
``darcy``              rigid porous pad: Q1 Laplace, Dirichlet-to-Neumann
``darcy3d``            rigid porous pad of finite width: 3-D Hex2 Laplace, condensed
``elastic3d``          relaxed, steady flexible pad of finite width: 3-D Hex2, compliance
``prony``              Prony series: moduli, G*(ω), K*(ω), creep J(t), recursion
``records``            pad material, boundary conditions, DOF map, state, results
``operators``          the Q2/Q1 operators, assembled once per mesh
``poroviscoelastic``   Q2/Q1 Biot + Prony pad; steps, interface operators
``stepping``           step rules (backward Euler, BDF2, BDF3); creep steppers
``fields``             vertex fields: displacement, p, effective stress, flux
``vtu``                fields to VTU (meshio) for ParaView, atomically
``harmonic``           the pad in the s-domain: G*(s), K*(s), Biot; interface A_u, A_f
``modal``              modal reduction of a drained same-weight pad: steps and s, exact
``linalg``             banded Cholesky with blocked BLAS-3 sweeps; SuperLU column blocks
``cache``              value-keyed, memory-bounded reuse of operators and modal set-ups
=====================  ==================================================================
"""
