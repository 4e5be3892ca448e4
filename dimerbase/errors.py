"""The one error type dimerviz raises for bad input; the CLI prints it as ``Error: ...``."""


class DimervizError(ValueError):
    """Bad input: the message names the file, line or field and what to do."""


class DoubtfulInputWarning(UserWarning):
    """Input used as asked but not what it seems: an unsettled, unfinished or inexactly resumed pour, a
    trajectory frame. The CLI prints it as ``Warning: ...``; results carry the state (analysis.json)."""
