"""Atomic writes (shared with dimerviz, which sim may import: the flow is sim -> dimerviz-free files)."""

from dimerviz.atomic import write_json, write_text  # noqa: F401
