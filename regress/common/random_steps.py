"""Seeded random control steps as `mrca eval step` / `mrca accel --states`
JSON Lines: N robots in a box sized so that they interact (raw Q5.11
integers, free_steps 0..11). The Python twin of random_states.hpp's idea for
the command-line tests and benchmarks; deterministic for a seed."""

import json
import random


def random_steps(seed, n, count):
    rng = random.Random(seed)
    side = int((1.0 + 1.2 * n ** 0.5) * 2048)
    r = rng.randint
    return "".join(json.dumps({"robots": [
        {"x": r(-side // 2, side // 2), "y": r(-side // 2, side // 2), "vx": r(-819, 819), "vy": r(-819, 819),
         "ax": r(-200, 200), "ay": r(-200, 200), "tx": r(-side // 2, side // 2), "ty": r(-side // 2, side // 2),
         "free_steps": r(0, 11)} for _ in range(n)]}) + "\n" for _ in range(count))
