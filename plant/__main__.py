"""``python -m plant``: the same as the ``unicontrol-plant`` console script."""

import sys

from .cli import main

sys.exit(main())
