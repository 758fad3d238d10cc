"""The lubricant film: modified Reynolds equation (SPEC §3–§4).

=================  ==================================================
module             its one job
=================  ==================================================
``reynolds``       conservative finite volumes, exact Jacobian, load,
                   friction, sub-ambient report, Swift–Stieber
``closed_form``    plane inclined slider: W, K, B, P(x), q, friction
=================  ==================================================
"""
