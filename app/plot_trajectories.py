#!/usr/bin/env python3
"""Draws the trajectories of a `mrca run` (docs/closed_loop.md).

Usage: plot_trajectories.py DIR [OUT.png]

Reads DIR/trajectories.csv and DIR/summary.json, writes DIR/trajectories.png
(or OUT.png): every robot's path from its start (circle) to its final
position, its target (cross, with the arrival tolerance), and every physical
contact (red star). Exit status: 0 written, 2 bad input, 3 matplotlib is not
installed (mrca run then says so in one line and carries on).
"""

import csv
import json
import os
import sys


def main(argv):
    if len(argv) < 2:
        print("usage: plot_trajectories.py DIR [OUT.png]", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.patches import Circle
    except ImportError:
        return 3
    run_dir = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(run_dir, "trajectories.png")
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            summary = json.load(f)
        paths = {}
        with open(os.path.join(run_dir, "trajectories.csv"), newline="") as f:
            for row in csv.DictReader(f):
                paths.setdefault(int(row["index"]), []).append((float(row["x_m"]), float(row["y_m"])))
    except (OSError, ValueError, KeyError) as e:
        print("plot_trajectories.py: %s: %s" % (run_dir, e), file=sys.stderr)
        return 2

    robots = summary["robots"]
    fig, ax = plt.subplots(figsize=(8, 8), dpi=110)
    cmap = plt.get_cmap("tab10" if len(robots) <= 10 else "turbo")
    tol = summary.get("arrival_rule", {}).get("tolerance_m", 0.05)
    for k, r in enumerate(robots):
        colour = cmap(k % 10) if len(robots) <= 10 else cmap(k / max(1, len(robots) - 1))
        pts = paths.get(r["index"], [])
        if pts:
            xs, ys = zip(*pts)
            ax.plot(xs, ys, "-", color=colour, lw=1.4, label="robot %d%s" % (
                r["id"], "" if r["reached"] else " (not reached)"))
            ax.plot(xs[-1], ys[-1], "s", color=colour, ms=5)
        sx, sy = r["start"]
        tx, ty = r["target"]
        ax.plot(sx, sy, "o", color=colour, ms=7, mfc="white", mew=1.6)
        ax.plot(tx, ty, "x", color=colour, ms=9, mew=2)
        ax.add_patch(Circle((tx, ty), tol, fill=False, color=colour, lw=0.6, ls=":"))
    contacts = summary["safety"]["contact_events"]
    for c in contacts:
        ax.plot(c["at"][0], c["at"][1], "*", color="red", ms=14, mec="black", zorder=5)
    # summary.json names the world only when it is not ODE.
    world = ", %s world" % summary["world"] if summary.get("world") else ""
    title = "%s: %d robots, policy %s%s\n%d/%d reached, %d contacts, min separation %s m" % (
        summary["scenario"], len(robots), summary["policy"], world, summary["reached_count"], len(robots),
        len(contacts), "%.3f" % summary["safety"]["min_separation_m"]
        if summary["safety"]["min_separation_m"] is not None else "-")
    ax.set_title(title)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)
    if len(robots) <= 12:
        ax.legend(loc="best", fontsize=8)
    ax.text(0.01, 0.01, "o start   x target   square: final   * contact", transform=ax.transAxes,
            fontsize=8, va="bottom")
    fig.tight_layout()
    fig.savefig(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
