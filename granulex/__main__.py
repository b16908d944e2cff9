"""``python -m granulex``: the command line (granulex.apps.cli)."""

import sys

from granulex.apps.cli import main

sys.exit(main())
