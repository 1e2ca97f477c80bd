"""An ensemble of DAgger station students as one policy: the mean of the members'
logits (docs/reports/2026-12-24-assistedgoal-learners.md, "An ensemble of students"). The package
does the work (:mod:`teleop_gym.learning.ensemble`); this script is ``teleop-gym ensemble``.

    python agents/ensemble_students.py runs/stations/seed_0 runs/stations/seed_1 \\
        runs/stations/seed_2 --out agents/policies/legacy/assist_goal_v1_station_ensemble
"""

from __future__ import annotations

import sys

from teleop_gym.app.cli import main

if __name__ == "__main__":
    sys.exit(main(["ensemble", *sys.argv[1:]]))
