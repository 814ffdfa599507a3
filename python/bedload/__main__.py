"""python3 -m bedload: the `bedload` command (bedload.cli)."""

import sys

from .cli import main

sys.exit(main())
