"""Figures (matplotlib, imported lazily; the library never chooses a backend).

==================  ==================================================
module              its one job
==================  ==================================================
``figures``         a run's figures by name, rendered to PNG and PDF
``bearing_plots``   film profiles, against the rigid pad, load curve
``pad_plots``       pad fields: contour maps, deformed mesh
``harmonic_plots``  direct K*(ω): storage, loss, damping; fit vs direct
``rheology_plots``  chain fits: data, fit, residuals, K', K'', damping
``sweep_plots``     a sweep's summary figures: lines, heat maps, scatter
==================  ==================================================
"""
