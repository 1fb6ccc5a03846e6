"""``python -m snaphover.cli``: the ``snaphover`` command."""
import sys

from . import main

if __name__ == "__main__":  # not on import (the docs' autosummary imports every module)
    sys.exit(main())
