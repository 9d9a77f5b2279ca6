"""`mrca explore SPACE.json --out DIR [--jobs J] [--storage URL] [--worker] [--dry-run]`"""

import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

from mrca_explore import measure
from mrca_explore import report
from mrca_explore import space as sp

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def _fail(msg, code=EXIT_BAD_INPUT):
    print("mrca explore: " + msg, file=sys.stderr)
    return code


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="mrca explore",
        description="Sweep accelerator architectures and parameters; every point measured by the model "
                    "(mrca accel or mrca run, mrca synth); writes points.csv, pareto.csv, report.md and plots "
                    "(docs/explore.md).")
    ap.add_argument("space", metavar="SPACE.json", help="the space file (docs/explore.md)")
    ap.add_argument("--out", metavar="DIR", help="output folder (required unless --dry-run); also the cache")
    ap.add_argument("--jobs", "-j", type=int, default=os.cpu_count() or 1,
                    help="points measured at once, each in its own processes (default: every core, %(default)s); "
                         "0 with --storage: measure none here, only queue them and wait for the workers' results")
    ap.add_argument("--storage", metavar="URL",
                    help="Optuna storage shared by workers (e.g. postgresql://user@host/db); "
                         "default: sqlite in DIR/study.db")
    ap.add_argument("--worker", action="store_true",
                    help="only measure points of the sweep in --storage (started by another mrca explore), "
                         "then exit; writes no report")
    ap.add_argument("--wait", type=float, default=300, metavar="S",
                    help="--worker: wait this long for the coordinator to queue the points (default %(default)s)")
    ap.add_argument("--dry-run", action="store_true",
                    help="list the points and the combinations the model refuses, measure nothing")
    ap.add_argument("--synth-cache", metavar="DIR",
                    help="keep the per-block syntheses here (default DIR/synth-cache); sweeps may share one")
    ap.add_argument("--grace-period", type=int, default=20, metavar="S",
                    help="a point whose worker sent no heartbeat for S seconds is presumed lost and retried "
                         "(default %(default)s)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument("--mrca", default=os.environ.get("MRCA_BIN", ""), help="the mrca binary (default: $MRCA_BIN)")
    return ap.parse_args(argv)


class Defaults:
    """Effective parameters per policy (`mrca eval um --dump-config`)."""

    def __init__(self, mrca):
        self.mrca, self.cache = mrca, {}

    def __call__(self, policy):
        if policy not in self.cache:
            p = subprocess.run([self.mrca, "eval", "um", "--dump-config", "--policy", policy],
                               capture_output=True, text=True)
            if p.returncode != 0:
                raise sp.SpaceError("", "%s eval --dump-config failed: %s" % (self.mrca, p.stderr.strip()))
            self.cache[policy] = json.loads(p.stdout)
        return self.cache[policy]


def arch_lookup(space):
    def arch_of(combo):
        return space.point(combo)["architecture"]
    return arch_of


def dry_run(space, bench, jobs):
    combos = space.chosen_combinations()
    print("%s: %d combinations, %d to evaluate (search %s)" % (space.name, space.grid_size(), len(combos),
                                                              space.search["kind"]))
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(jobs, 1)) as ex:
        points = list(ex.map(lambda c: _checked(bench, space.point(c)), combos))
    refused = [p for p in points if "refused" in p]
    axes = [a.path for a in space.axes]
    print("point        " + "  ".join(axes))
    for p in points:
        label = "refused     " if "refused" in p else p["hash"]
        print("%s " % label + "  ".join(json.dumps(p["combo"][a]) for a in axes))
    for p in refused:
        print("skipped: %s: %s" % (json.dumps(p["combo"], sort_keys=True), p["refused"]))
    print("%d points, %d skipped (the model refuses them)" % (len(points) - len(refused), len(refused)))
    return EXIT_OK


def _checked(bench, point):
    try:
        return bench.check_point(point)
    except measure.Refused as e:
        point["refused"] = str(e)
        return point


class Progress:
    def __init__(self, total, enabled):
        self.bar = None
        self.done = 0
        self.total = total
        if enabled and total:
            try:
                from tqdm import tqdm
                self.bar = tqdm(total=total, unit="point", desc="mrca explore", file=sys.stderr,
                                mininterval=1.0, dynamic_ncols=True)
            except ImportError:
                self.bar = None
        self.t0 = time.time()

    def __call__(self, result):
        self.done += 1
        if self.bar is not None:
            self.bar.set_postfix_str(result["point"][:8], refresh=False)
            self.bar.update(1)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    if not a.mrca or not os.access(a.mrca, os.X_OK):
        return _fail("--mrca: %r is not an executable (run through `mrca explore`, or set MRCA_BIN)" % a.mrca)
    if a.jobs < 0 or (a.jobs == 0 and (a.worker or not a.storage or a.dry_run)):
        return _fail("--jobs: expected at least 1, got %d (0 only for a coordinator with --storage, whose "
                     "workers measure every point)" % a.jobs)
    if not a.dry_run and not a.out:
        return _fail("--out: required (the folder for the results and the cache)")
    if a.worker and not a.storage:
        return _fail("--worker: needs --storage URL (the sweep to join)")
    try:
        space = sp.Space(a.space, Defaults(a.mrca))
    except sp.SpaceError as e:
        return _fail("%s: %s" % (a.space, e))
    out = a.out or tempfile.mkdtemp(prefix="mrca-explore-dry-run-")  # a dry run leaves nothing behind
    os.makedirs(out, exist_ok=True)
    if a.grace_period < 2:
        return _fail("--grace-period: expected at least 2 s, got %d" % a.grace_period)
    bench = measure.Workbench(a.mrca, out, space, a.synth_cache)
    if a.dry_run:
        try:
            return dry_run(space, bench, a.jobs)
        finally:
            if not a.out:
                shutil.rmtree(out, ignore_errors=True)

    from optuna.trial import TrialState  # Optuna: only past validation and --dry-run
    from mrca_explore import study
    t0 = time.time()
    try:
        sweep = study.Sweep(space, bench, a.storage or study.default_storage(out), grace_s=a.grace_period)
    except sp.SpaceError as e:
        return _fail("%s: %s" % (a.space, e))
    except Exception as e:  # the storage: a bad URL, a server that is not there
        return _fail("--storage %s: %s" % (a.storage or study.default_storage(out), str(e).splitlines()[0]))
    indices = sorted(sweep.selected)
    if a.worker:
        # Workers may start before the coordinator has queued the points
        # (a batch array starts them all at once): wait for them.
        deadline = time.time() + a.wait
        while not sweep.study.get_trials(deepcopy=False) and time.time() < deadline:
            time.sleep(1.0)
    if space.search["kind"] == "nsga2":
        total = space.search["trials"]
    else:
        total = len(sweep.outstanding(indices)) if a.worker else len(sweep.enqueue_missing(indices))
    progress = Progress(total, not a.no_progress)
    sweep.progress = progress
    try:
        sweep.work(a.jobs)
    finally:
        progress.close()
    wall = time.time() - t0
    if a.worker:
        print("mrca explore: %d points measured, %d reused, %d refused in %.1f s"
              % (sweep.evaluated, sweep.reused, sweep.refused, wall), file=sys.stderr)
        return EXIT_OK

    by_index = {}
    for t in sweep.study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.PRUNED)):
        r = t.user_attrs.get("result")
        if r is not None:
            by_index[r["index"]] = r
    if space.search["kind"] != "nsga2":
        missing = [i for i in indices if i not in by_index]
        if missing:
            return _fail("%d points did not finish (the model failed on them: see the trials' errors); "
                         "rerun to retry" % len(missing), EXIT_FAILED)
        rows = [by_index[i] for i in indices]
    else:
        rows = [by_index[i] for i in sorted(by_index)]
    # Feasibility is the space's judgement of measured metrics: a rerun with
    # other constraints re-judges the points it reuses (the study keeps
    # the judgement of the run that measured them).
    rows = [r if r["refused"] else dict(r, **dict(zip(("feasible", "reason"), study.judge(r["metrics"], space))))
            for r in rows]
    refused = sum(1 for r in rows if r["refused"])
    # Reused: measured before (this study, another worker, or a folder of an earlier sweep).
    print("mrca explore: %d points measured, %d reused, %d refused in %.1f s"
          % (sweep.evaluated, len(rows) - sweep.evaluated - refused, refused, wall), file=sys.stderr)
    front = report.write_all(out, space, rows, arch_lookup(space))
    with open(os.path.join(out, "run.json"), "w") as f:
        json.dump({"space": space.path, "points": len(rows), "measured": sweep.evaluated,
                   "reused": len(rows) - sweep.evaluated - refused, "refused": refused, "pareto": len(front),
                   "jobs": a.jobs,
                   "wall_s": round(wall, 2), "storage": "default" if not a.storage else "given"}, f, indent=2)
        f.write("\n")
    feasible = sum(1 for r in rows if r["feasible"])
    print("mrca explore: %d points (%d feasible, %d refused), %d on the Pareto front; wrote %s: report.md, "
          "points.csv, pareto.csv, points.json, pareto.png/svg%s, utilisation.png/svg, points/"
          % (len(rows), feasible, sum(1 for r in rows if r["refused"]), len(front), out,
             ", latency_vs_robots.png/svg" if space.axis("robots") else ""), file=sys.stderr)
    return EXIT_OK
