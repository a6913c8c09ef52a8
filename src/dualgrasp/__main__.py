"""``python -m dualgrasp``: the same as the ``dualgrasp`` command."""

from dualgrasp.cli import main

raise SystemExit(main())
