"""The ``mjship`` command line: :func:`main` and one module per command."""

from mjship.cli.main import UsageError, main

__all__ = ["UsageError", "main"]
