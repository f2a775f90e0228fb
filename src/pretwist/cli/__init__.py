"""The command line: ``pretwist COMMAND`` (:func:`main`), also ``python -m pretwist.cli``."""

from .app import main

__all__ = ["main"]
