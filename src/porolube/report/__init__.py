"""Plots and reports; matplotlib is imported lazily (Agg backend).

=================  ==================================================
module             its one job
=================  ==================================================
``bearing_plots``  film profiles, pore pressure, compliance, spectra
=================  ==================================================
"""
