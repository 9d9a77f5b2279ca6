"""Seeded random control steps as `mrca eval step` / `mrca accel --states`
JSON Lines for the command-line tests and benchmarks: the generator of
`mrca explore`'s random workload (explore/mrca_explore/workload.py), so that
tests, benchmarks and sweeps share one definition."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "explore"))
from mrca_explore.workload import random_steps  # noqa: E402,F401
