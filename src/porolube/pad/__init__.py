"""Finite-element pad models on structured, graded meshes (SPEC §5).

=================  ==================================================
module             its one job
=================  ==================================================
``mesh``           graded structured quadrilateral pad meshes
=================  ==================================================
"""
