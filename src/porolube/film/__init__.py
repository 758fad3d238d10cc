"""The lubricant film: modified Reynolds equation (docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation").

======================  ==================================================
module                  its one job
======================  ==================================================
``reynolds``            conservative finite volumes, exact Jacobian, load,
                        friction, sub-ambient report, Swift–Stieber
``closed_form``         plane inclined slider: W, K, B, P(x), q, friction
``reynolds2d``          2-D film over a finite pad's face: Q2 forms, symmetry edge
``reynolds2d_field``    the 2-D film on a Q2 film thickness, ∂R/∂h
``width_series``        finite rigid slider by a sine series (independent check)
======================  ==================================================
"""
