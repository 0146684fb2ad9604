"""Report sections: one module per section of the report or of its supplement (each defines
``SECTION``); modules starting with ``_`` are helpers. A section's ``build`` selects rows of its
declared result files and registers its tables and figures; its partial holds the prose."""
