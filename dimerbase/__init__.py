"""dimerbase: the leaf both ``dimerviz`` and ``sim`` build on; it imports neither.

- :mod:`dimerbase.errors`    ``DimervizError``, the one bad-input error (the CLI prints ``Error: ...``)
- :mod:`dimerbase.atomic`    atomic file writes (temporary file beside the target, then rename)
- :mod:`dimerbase.progress`  progress on stderr: a bar on a terminal, plain lines in a log
- :mod:`dimerbase.processes` directory locks, child processes that end with their parent
- :mod:`dimerbase.geometry`  the dimer's closed forms that a pour and an analysis both need

Only the standard library and numpy (tqdm for a bar on a terminal). See ARCHITECTURE.md.
"""
