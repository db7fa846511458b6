"""``python -m unicontrol_offboard`` is the ``unicontrol`` command."""

import sys

from .cli import main

sys.exit(main())
