"""``porolube explore``: a design explorer in the browser (docs/explore.md).

Move the pad's permeability, its modulus or the load and watch the bearing's steady
film and its storage, loss and damping across frequency redraw.  Each update solves the
steady state and the direct impedance K*(ω) (no creep test), reusing the pad and its
modal basis when only the operating conditions change.

=====================  ====================================================
module                 its one job
=====================  ====================================================
``state``              Design and Band (frozen records), the slider table
``update``             Explorer.update: design → steady state, K*(ω); pad cache
``overlays``           reference cases and the published chains as curves
``export``             the current design as a case TOML, the curves as CSV
``app``                the Bokeh page: widgets, figures, the solver thread
``server``             the Bokeh server on loopback; ``serve()``
=====================  ====================================================

``state``, ``update``, ``overlays`` and ``export`` import no web framework; ``app``
and ``server`` need Bokeh.

References
----------
docs/explore.md; docs/theory.md, "Steady state", "Fractional Kelvin–Voigt models".
"""
