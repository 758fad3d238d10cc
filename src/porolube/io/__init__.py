"""Input and output: case files, units, provenance.

====================  ==================================================================
module                its one job
====================  ==================================================================
``case``              TOML case files → a frozen, validated, SI ``Case``
``case_width``        ``geometry.width``: the plane default, a finite pad's force load
``case_toml``         a case written back as TOML, units spelled out
``case_file``         reading a case file safely (capped, regular files, BOM, TOML)
``case_errors``       one-line messages for case-file mistakes
``ranges``            what the solvers handle: checks across keys, ignored settings
``overrides``         ``--set KEY=VALUE``: parsing, applying, the name tag
``units``             pint at the boundary: "number unit" strings → SI floats
``provenance``        provenance records and atomic file writes
``published``         the reference study's data: published values, quick settings, bounds
``table_csv``         numeric CSV tables: header, columns, the line of every defect
``creep_csv``         creep-test CSV → a frozen ``CreepData`` (line-numbered errors)
``rheo_data``         relaxation, oscillation, history (and creep) files → ``MeasuredData``
``fit_files``         a creep fit's files as bytes: fit.json, CSVs, figures
``data_fit_files``    a material fit's files as bytes: fit.json, fit_curve.csv, spectra
``sweep_file``        TOML sweep files → a validated ``SweepSpec`` (every case)
``sweep_table``       a sweep's record, attempt logs and table (CSV, Parquet)
``history_case``      the ``[history]`` section and its table files
``history_files``     a history run's files: history.csv, snapshots, VTU
``output_reference``  every output file, key and column: docs/outputs.md, result.json's schema
====================  ==================================================================
"""
