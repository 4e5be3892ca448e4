"""The one error type dimerviz raises for bad input; the CLI prints it as ``Error: ...``."""


class DimervizError(ValueError):
    """Bad input: the message names the file, line or field and what to do."""
