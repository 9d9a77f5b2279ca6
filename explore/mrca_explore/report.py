"""What a sweep writes: points.csv/json, pareto.csv, report.md and plots.

Everything here is a pure function of the results and the space, so a
second run over the same points writes identical files (the run's own
timing goes to run.json only).
"""

import csv
import io
import json
import os

from mrca_explore import pareto

METRIC_COLUMNS = ["lut", "ff", "dsp", "bram", "latency_min_cycles", "latency_p50_cycles", "latency_p99_cycles",
                  "latency_max_cycles", "latency_p50_ns", "latency_p99_ns", "latency_max_ns", "max_control_rate_hz",
                  "robot_decisions_per_s", "deadline_misses", "steps", "failed_steps", "selector_iterations",
                  "fallbacks", "overflows"]
UNIT_KINDS = ("update_unit", "collision_unit", "velocity_selector", "cordic")
UTIL_COLUMNS = ["util_" + k for k in UNIT_KINDS] + ["arb_wait_cycles_" + k for k in UNIT_KINDS]
SCENE_COLUMNS = ["all_reached", "reached", "contacts", "min_separation_m", "makespan_s"]
SHORT = {"update_unit": "UM", "collision_unit": "CD", "velocity_selector": "VS", "cordic": "CORDIC"}


def _fmt(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return ("%.6g" % v) if abs(v) < 1e15 else ("%.6e" % v)
    return str(v)


def columns(space):
    cols = ["point"] + [a.path for a in space.axes]
    for k in ("robots", "policy"):
        if k not in cols:
            cols.append(k)
    cols += ["feasible", "reason"] + METRIC_COLUMNS + UTIL_COLUMNS
    if space.workload["kind"] == "scenario":
        cols += SCENE_COLUMNS
    return cols


def row_values(r, cols):
    out = {}
    for c in cols:
        if c == "point":
            out[c] = r["point"]
        elif c in r["combo"]:
            out[c] = r["combo"][c]
        elif c in ("robots", "policy", "feasible", "reason"):
            out[c] = r[c]
        else:
            out[c] = r["metrics"].get(c)
    return out


def write_csv(path, rows, cols):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        v = row_values(r, cols)
        w.writerow([_fmt(v[c]) for c in cols])
    with open(path, "w") as f:
        f.write(buf.getvalue())


def family(combo, arch_of):
    """Which unit kinds are shared: the plot's marker groups."""
    shared = [SHORT[k] for k in UNIT_KINDS if arch_of(combo).get(k, {}).get("mapping") == "shared"]
    if not shared:
        return "all per-robot"
    if len(shared) == len(UNIT_KINDS):
        return "all shared"
    return "shared " + "+".join(shared)


def group_keys(space):
    """Axes that change the question rather than the answer: a design for 3
    robots does not compete with one for 64, so each value gets its own front."""
    return [k for k in ("robots", "policy") if space.axis(k) is not None]


def group_label(r, keys):
    return ", ".join("%s %s" % (k, r[k]) for k in keys)


def pareto_rows(rows, objectives, keys=()):
    """The non-dominated feasible rows, per group of `keys` values, in row order."""
    feasible = [r for r in rows if r["feasible"] and all(r["metrics"].get(m) is not None for m in objectives)]
    groups = {}
    for r in feasible:
        groups.setdefault(tuple(r[k] for k in keys), []).append(r)
    on_front = {id(r) for g in groups.values() for r in pareto.front(g, objectives)}
    return [r for r in feasible if id(r) in on_front]


def write_all(out, space, rows, arch_of):
    """rows: results in the space's point order. Returns the Pareto rows."""
    cols = columns(space)
    write_csv(os.path.join(out, "points.csv"), rows, cols)
    with open(os.path.join(out, "points.json"), "w") as f:
        json.dump({"space": space.name, "objectives": space.objectives, "constraints": space.constraints,
                   "points": [dict(r, family=family(r["combo"], arch_of)) for r in rows]}, f, indent=1, sort_keys=True)
        f.write("\n")
    front = pareto_rows(rows, space.objectives, group_keys(space))
    write_csv(os.path.join(out, "pareto.csv"), front, cols)
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(markdown(space, rows, front, arch_of))
    plots(out, space, rows, front, arch_of)
    return front


def _table(rows, cols, space):
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        v = row_values(r, cols)
        lines.append("| " + " | ".join(_fmt(v[c]) for c in cols) + " |")
    return "\n".join(lines)


def markdown(space, rows, front, arch_of):
    axes = [a.path for a in space.axes]
    key_cols = ["point"] + axes + [c for c in ("robots",) if c not in axes] + \
        [c for c in ("lut", "ff", "dsp", "bram", "latency_p50_cycles", "latency_p99_cycles", "latency_p99_ns",
                     "max_control_rate_hz", "deadline_misses") if c not in axes]
    if space.workload["kind"] == "scenario":
        key_cols += ["all_reached", "contacts", "makespan_s"]
    refused = [r for r in rows if r["refused"]]
    infeasible = [r for r in rows if not r["refused"] and not r["feasible"]]
    feasible = [r for r in rows if r["feasible"]]
    w = space.workload
    if w["kind"] == "generate":
        wtext = "%d generated `%s` steps (seed %d) per point" % (w["steps"], w["generate"], w["seed"])
    else:
        wtext = "`%s` (%s)" % (os.path.basename(w["file"]), w["kind"])
    out = ["# Exploration: %s" % space.name, ""]
    if space.description:
        out += [space.description, ""]
    out += ["## The question", "",
            "Which micro-architecture minimises %s, starting from `%s`, over %s?"
            % (", ".join("`%s`" % m for m in space.objectives), space.base_label,
               ", ".join("`%s` in %s" % (a.path, json.dumps(a.values)) for a in space.axes) or "no axes"),
            "", "- workload: " + wtext,
            "- constraints: " + (", ".join("%s <= %s" % (k, v) for k, v in sorted(space.constraints.items()))
                                 or "none"),
            "- search: %s; %d combinations, %d points evaluated: %d feasible, %d infeasible, %d refused by the model"
            % (space.search["kind"], space.grid_size(), len(rows), len(feasible), len(infeasible), len(refused)),
            "- area: Yosys synth_%s (%s), the accelerator's total for the point's robots"
            % (space.target, next((r["metrics"].get("synth_tool") for r in rows if r["metrics"].get("synth_tool")),
                                  "not run")),
            "- latency: simulated cycles of the timed model, one control step each (`mrca accel`%s)"
            % (" / `mrca run`" if w["kind"] == "scenario" else ""), ""]
    out += ["## Best feasible point per objective", ""]
    keys = group_keys(space)
    if feasible:
        out += ["| objective | best | point | " + " | ".join(axes) + " |", "|---|---|---|" + "---|" * len(axes)]
        for g in sorted({tuple(r[k] for k in keys) for r in feasible}):
            part = [r for r in feasible if tuple(r[k] for k in keys) == g]
            for m in space.objectives:
                cand = [r for r in part if r["metrics"].get(m) is not None]
                if not cand:
                    continue
                b = min(cand, key=lambda r: (r["metrics"][m], r["index"]))
                out.append("| %s | %s | %s | %s |" % (m, _fmt(b["metrics"][m]), b["point"],
                                                      " | ".join(_fmt(b["combo"][a]) for a in axes)))
    else:
        out.append("No point meets the constraints.")
    keys = group_keys(space)
    out += ["", "## Pareto front (%d points, non-dominated among the feasible%s)"
            % (len(front), ", per " + " and ".join(keys) if keys else ""), ""]
    if not front:
        out += ["Empty.", ""]
    elif keys:
        for g in sorted({tuple(r[k] for k in keys) for r in front}):
            part = [r for r in front if tuple(r[k] for k in keys) == g]
            out += ["### " + group_label(part[0], keys), "", _table(part, key_cols, space), ""]
    else:
        out += [_table(front, key_cols, space), ""]
    if infeasible:
        out += ["## What made points infeasible", ""]
        counts = {}
        for r in infeasible:
            for why in r["reason"].split("; "):
                kind = why.split(" ")[0] if why.split(" ")[0] in ("lut", "ff", "dsp", "bram") else why.split(" ", 1)[-1]
                counts[kind] = counts.get(kind, 0) + 1
        out += ["| constraint | points |", "|---|---|"]
        out += ["| %s | %d |" % (k, n) for k, n in sorted(counts.items(), key=lambda x: (-x[1], x[0]))]
        out.append("")
    if refused:
        out += ["## Combinations the model refused", "", "| %s | reason |" % " | ".join(axes),
                "|" + "---|" * (len(axes) + 1)]
        out += ["| %s | %s |" % (" | ".join(_fmt(r["combo"][a]) for a in axes), r["reason"]) for r in refused]
        out.append("")
    out += ["## All points", "", "`points.csv` (every column), `points.json`, `pareto.csv`; per point "
            "`points/HASH/` holds `config.json` (everything simulated), `report.json` and `synth.json`.", ""]
    return "\n".join(out)


def _scale(ax, xs, ys):
    """Logarithmic axes where the values span more than a decade and a bit."""
    for values, setter in ((xs, ax.set_xscale), (ys, ax.set_yscale)):
        v = [x for x in values if x and x > 0]
        if v and max(v) / min(v) > 20:
            setter("log")


def plots(out, space, rows, front, arch_of):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    matplotlib.rcParams["svg.hashsalt"] = "mrca"  # deterministic SVG ids

    def save(fig, stem):
        for ext in ("png", "svg"):
            fig.savefig(os.path.join(out, "%s.%s" % (stem, ext)), dpi=110, bbox_inches="tight",
                        metadata={"Date": None} if ext == "svg" else {"Software": None})
        plt.close(fig)

    measured = [r for r in rows if not r["refused"] and r["metrics"].get("latency_p99_cycles") is not None]
    if not measured:
        return
    area = next((m for m in space.objectives if m in ("lut", "ff", "dsp", "bram")), "lut")
    markers = "osD^v<>ph*XP8d"
    fams = sorted({family(r["combo"], arch_of) for r in measured})
    fig, ax = plt.subplots(figsize=(7.5, 5))
    front_ids = {r["point"] for r in front}
    for i, fam in enumerate(fams):
        pts = [r for r in measured if family(r["combo"], arch_of) == fam]
        ok = [r for r in pts if r["feasible"]]
        bad = [r for r in pts if not r["feasible"]]
        ax.scatter([r["metrics"][area] for r in ok], [r["metrics"]["latency_p99_cycles"] for r in ok],
                   marker=markers[i % len(markers)], label=fam, alpha=0.8)
        if bad:
            ax.scatter([r["metrics"][area] for r in bad], [r["metrics"]["latency_p99_cycles"] for r in bad],
                       marker=markers[i % len(markers)], facecolors="none", edgecolors="grey", alpha=0.6)
    keys = group_keys(space)
    on_front = [r for r in measured if r["point"] in front_ids]
    for j, g in enumerate(sorted({tuple(r[k] for k in keys) for r in on_front})):
        # The front is over every objective; the line is its trade-off in this
        # plane: the points no other front point beats in both area and latency.
        part = [r for r in on_front if tuple(r[k] for k in keys) == g]
        fr = sorted(pareto.front(part, [area, "latency_p99_cycles"]), key=lambda r: r["metrics"][area])
        ax.plot([r["metrics"][area] for r in fr], [r["metrics"]["latency_p99_cycles"] for r in fr],
                linestyle="--", drawstyle="steps-post", color=("k", "tab:red", "tab:blue", "tab:green")[j % 4], lw=0.9,
                label="Pareto front%s (%s)" % (" " + group_label(fr[0], keys) if keys else "",
                                               ", ".join(space.objectives)))
    _scale(ax, [r["metrics"][area] for r in measured], [r["metrics"]["latency_p99_cycles"] for r in measured])
    ax.set_xlabel(area.upper() + " (Yosys synth_%s)" % space.target)
    ax.set_ylabel("step latency p99, cycles")
    ax.set_title("%s: area against latency (hollow: infeasible)" % space.name)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "pareto")

    if space.axis("robots") is not None:
        fig, ax = plt.subplots(figsize=(7.5, 5))
        groups = {}
        for r in measured:
            key = json.dumps({k: v for k, v in r["combo"].items() if k != "robots"}, sort_keys=True)
            groups.setdefault(key, []).append(r)
        for key, pts in sorted(groups.items()):
            pts.sort(key=lambda r: r["robots"])
            label = ", ".join("%s=%s" % (k.split(".")[0].replace("_unit", "") + ("." + k.split(".")[1][:5]
                                                                                  if "." in k else ""), v)
                              for k, v in json.loads(key).items()) or "base"
            ax.plot([r["robots"] for r in pts], [r["metrics"]["latency_p99_cycles"] for r in pts], marker="o",
                    label=label[:60])
        _scale(ax, [r["robots"] for r in measured], [r["metrics"]["latency_p99_cycles"] for r in measured])
        ax.set_xlabel("robots")
        ax.set_ylabel("step latency p99, cycles")
        ax.set_title("%s: latency against N" % space.name)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6)
        save(fig, "latency_vs_robots")

    shown = [r for r in (front or measured) if any(r["metrics"].get("util_" + k) is not None for k in UNIT_KINDS)]
    if shown:
        shown = shown[:24]
        fig, ax = plt.subplots(figsize=(max(7.5, 0.45 * len(shown) * len(UNIT_KINDS) / 2), 4.5))
        width = 0.8 / len(UNIT_KINDS)
        for j, k in enumerate(UNIT_KINDS):
            ax.bar([i + j * width for i in range(len(shown))],
                   [r["metrics"].get("util_" + k) or 0.0 for r in shown], width, label=SHORT[k])
        ax.set_xticks([i + 0.4 - width / 2 for i in range(len(shown))])
        ax.set_xticklabels([r["point"][:6] for r in shown], rotation=60, fontsize=7)
        ax.set_ylabel("mean utilisation in steps")
        ax.set_ylim(0, 1)
        ax.set_title("%s: utilisation per unit kind (%s)" % (space.name, "Pareto points" if front else "points"))
        ax.legend(fontsize=8)
        fig.tight_layout()
        save(fig, "utilisation")
