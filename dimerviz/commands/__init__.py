"""The subcommands of ``dimerviz`` (dimerviz/cli.py): one module each, its flags beside its code."""
