"""``python -m pathfmu``: the ``pathfmu`` command line."""

import sys

from pathfmu.cli import main

sys.exit(main())
