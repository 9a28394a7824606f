"""python -m rocketgym TOOL [ARGS...]: the package's C tools (see rocketgym._tools)."""

import sys

from ._tools import main

sys.exit(main())
