"""``python -m snaphover.cli``: the ``snaphover`` command."""
import sys

from . import main

sys.exit(main())
