"""``python -m washenv.cli``: the same as the ``washenv`` command."""

from washenv.cli.main import main

raise SystemExit(main())
