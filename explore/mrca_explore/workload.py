"""Step inputs for `mrca accel --states` (JSON Lines, the `mrca eval step`
format: raw Q5.11 integers, 2048 = 1 m, 2048 = 1 m/s), generated so that a
sweep can make `robots` an axis. Deterministic for a seed."""

import json
import math
import random

ONE_M = 2048  # Q5.11


def random_steps(seed, n, count):
    """`count` independent crowded steps of `n` robots: positions and targets
    uniform in a box whose side grows with sqrt(n) so that robots interact,
    velocities up to 0.4 m/s, small accelerations, free_steps 0..11."""
    rng = random.Random(seed)
    side = int((1.0 + 1.2 * n ** 0.5) * ONE_M)
    r = rng.randint
    return "".join(json.dumps({"robots": [
        {"x": r(-side // 2, side // 2), "y": r(-side // 2, side // 2), "vx": r(-819, 819), "vy": r(-819, 819),
         "ax": r(-200, 200), "ay": r(-200, 200), "tx": r(-side // 2, side // 2), "ty": r(-side // 2, side // 2),
         "free_steps": r(0, 11)} for _ in range(n)]}) + "\n" for _ in range(count))


def circle_steps(seed, n, count):
    """`count` snapshots of `n` robots crossing a ring to the antipodes at
    0.32 m/s, from the start (step 0) to just past the centre, where every
    robot meets every other: the crowded moment of `mrca scenario circle`.
    Ring: 0.6 m of circumference per robot (at least 1.5 m radius), capped
    inside the Q5.11 range; positions jitter by up to 2 cm (seeded)."""
    rng = random.Random(seed)
    radius = min(max(1.5, 0.6 * n / (2 * math.pi)), 14.0)
    speed = 655  # 0.32 m/s
    lines = []
    for k in range(count):
        f = 0.55 * k / max(count - 1, 1)  # fraction of the trip
        robots = []
        for i in range(n):
            a = 2 * math.pi * i / n
            sx, sy = radius * math.cos(a), radius * math.sin(a)
            x, y = sx - 2 * f * sx, sy - 2 * f * sy
            jx, jy = rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)
            robots.append({"x": round((x + jx) * ONE_M), "y": round((y + jy) * ONE_M),
                           "vx": round(-speed * math.cos(a)), "vy": round(-speed * math.sin(a)), "ax": 0, "ay": 0,
                           "tx": round(-sx * ONE_M), "ty": round(-sy * ONE_M), "free_steps": 0})
        lines.append(json.dumps({"robots": robots}) + "\n")
    return "".join(lines)


GENERATORS = {"random": random_steps, "circle": circle_steps}


def generate(kind, seed, n, count):
    return GENERATORS[kind](seed, n, count)
