"""Figures, tables and reports (matplotlib, imported lazily; the library never chooses a backend).

=======================  ==================================================
module                   its one job
=======================  ==================================================
``figures``              a run's figures by name, rendered to PNG and PDF
``bearing_plots``        film profiles, against the rigid pad, load curve
``width_plots``          a finite pad: pressure map, mid-width section vs plane
``pad_plots``            pad fields: contour maps, deformed mesh
``harmonic_plots``       direct K*(ω): storage, loss, damping; fit vs direct
``rheology_plots``       chain fits: data, fit, residuals, K', K'', damping
``fit_plots``            ``porolube fit``'s figures: creep, log–log, residuals, spectra
``material_plots``       a material fit's figures: G′ G″ on log axes, G(t), histories
``reproduce_tables``     the study's tables beside ours (CSV, Markdown)
``reproduce_figures``    the study's figures, the published chains dashed
``report``               report.md and report.html of a reproduce study
``sweep_plots``          a sweep's summary figures: lines, heat maps, scatter
``history_plots``        a history run: film and load against time, loops, snapshots
``titles``               figure titles wrapped to the figure's width
``ticks``                log-axis tick labels as plain text ("10⁻³"), not mathtext
``layout``               a grid of line plots' margins, measured from its labels
``parallel``             figure files drawn on two cores (a forked process)
=======================  ==================================================
"""
