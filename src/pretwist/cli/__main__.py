"""``python -m pretwist.cli``: the command line."""

from .app import main

raise SystemExit(main())
