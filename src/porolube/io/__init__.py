"""Input and output: case files, units, provenance.

=================  ==================================================
module             its one job
=================  ==================================================
``case``           TOML case files → a frozen, validated, SI ``Case``
``units``          pint at the boundary: quantity strings → SI floats
``provenance``     provenance records and atomic file writes
=================  ==================================================
"""
