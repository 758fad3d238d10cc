"""Input and output: case files, units, provenance.

=================  ==================================================
module             its one job
=================  ==================================================
``case``           TOML case files → a frozen, validated, SI ``Case``
``units``          pint at the boundary: quantity strings → SI floats
``provenance``     provenance records and atomic file writes
``creep_csv``      creep-test CSV → a frozen ``CreepData`` (line-numbered errors)
``sweep_file``     TOML sweep files → a validated ``SweepSpec`` (every case)
``sweep_table``    a sweep's record, attempt logs and table (CSV, Parquet)
=================  ==================================================
"""
