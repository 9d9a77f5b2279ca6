"""Non-dominated points (every objective minimised)."""


def dominates(a, b):
    """a dominates b: no worse in every objective, better in one."""
    return all(x <= y for x, y in zip(a, b)) and any(x < y for x, y in zip(a, b))


def front(rows, objectives):
    """The rows no other row dominates (ties: equal points all stay), in
    their given order. O(n^2): sweeps have thousands of points, not millions."""
    vals = [[r["metrics"][m] for m in objectives] for r in rows]
    return [r for i, r in enumerate(rows) if not any(dominates(vals[j], vals[i]) for j in range(len(rows)) if j != i)]
