"""Input and output: case files, units, provenance.

=================  ==================================================
module             its one job
=================  ==================================================
``case``           TOML case files → a frozen, validated, SI ``Case``
``units``          pint at the boundary: quantity strings → SI floats
``provenance``     provenance records and atomic file writes
``creep_csv``      creep-test CSV → a frozen ``CreepData`` (line-numbered errors)
``fit_files``      a creep fit's files as bytes: fit.json, CSVs, figures
=================  ==================================================
"""
