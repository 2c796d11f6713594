"""`python3 -m coremorph ...`: the command line (coremorph.cli)."""

import sys

from .cli import main

if __name__ == "__main__":  # importing the module (a package walk) must not run the command line
    sys.exit(main())
