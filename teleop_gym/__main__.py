"""``python -m teleop_gym ...`` is ``teleop-gym ...``."""

import sys

from teleop_gym.app.cli import main

sys.exit(main())
