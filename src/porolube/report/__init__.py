"""Plots and reports; matplotlib is imported lazily (Agg backend).

==================  ==================================================
module              its one job
==================  ==================================================
``bearing_plots``   film profiles, pore pressure, compliance, spectra
``rheology_plots``  chain fits: data, fit, residuals, K', K'', damping
==================  ==================================================
"""
