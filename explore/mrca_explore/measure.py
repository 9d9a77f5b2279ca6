"""One design point, measured by the mrca binary.

check_point: `mrca accel --check` gives the effective configuration (the
model's defaults filled in) or the model's refusal, cheaply, so that a dry
run lists refusals and the point's hash covers everything simulated.
measure_point: latency from `mrca accel` (recorded or generated steps) or
`mrca run` (a scenario, closed loop in ODE), area from `mrca synth --robots N
--cache` (each block variant synthesised once per cache directory).
"""

import fcntl
import json
import os
import re
import subprocess
import tempfile
import threading

from mrca_explore import space as sp
from mrca_explore import workload as wl

UNIT_KINDS = ("update_unit", "collision_unit", "velocity_selector", "cordic")


class Refused(Exception):
    """The model refused the combination: `reason` is its one-line error."""


class Failed(Exception):
    """The model failed (not a refusal): a bug, or the machine."""


def _run(cmd, what):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode == 2:
        lines = [l for l in p.stderr.strip().splitlines() if l.strip()]
        # The field and the problem; not the command or the point's file names.
        reason = re.sub(r"^mrca \w+: ", "", lines[-1]) if lines else "%s refused the configuration" % what
        raise Refused(re.sub(r"--(arch|config|states) \S+: ", "", reason))
    if p.returncode != 0:
        raise Failed("%s exited %d: %s" % (what, p.returncode, p.stderr.strip()[-400:]))
    return p


def _write(path, text):
    tmp = "%s.tmp%d-%d" % (path, os.getpid(), threading.get_ident())
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def write_json(path, doc):
    _write(path, json.dumps(doc, indent=2) + "\n")


class PointLock:
    """An exclusive lock on one point's folder, between threads and processes."""

    def __init__(self, folder):
        self.path = folder.rstrip("/") + ".lock"

    def __enter__(self):
        os.makedirs(os.path.dirname(self.path), exist_ok=True)
        self.fd = os.open(self.path, os.O_CREAT | os.O_RDWR, 0o644)
        fcntl.flock(self.fd, fcntl.LOCK_EX)
        return self

    def __exit__(self, *exc):
        os.close(self.fd)


class Workbench:
    """What every point of one sweep shares: the binary, the output folder,
    the generated workloads and the synthesis cache."""

    def __init__(self, mrca, out_dir, space, synth_cache=None):
        self.mrca, self.out, self.space = mrca, out_dir, space
        self.work = os.path.join(out_dir, "work")
        self.synth_cache = synth_cache or os.path.join(out_dir, "synth-cache")
        self.lock = threading.Lock()  # one writer of each workload file
        os.makedirs(self.work, exist_ok=True)

    def states_file(self, robots):
        w = self.space.workload
        if w["kind"] == "states":
            return w["file"]
        if w["kind"] == "generate":
            ident = self.space.workload_identity(robots)
            path = os.path.join(self.work, "steps-%s.jsonl" % sp.digest(ident))
            with self.lock:
                if not os.path.exists(path):
                    _write(path, wl.generate(w["generate"], w["seed"], robots, w["steps"]))
            return path
        # A scenario: the check needs any step of its robot count.
        path = os.path.join(self.work, "check-%d.jsonl" % robots)
        with self.lock:
            if not os.path.exists(path):
                _write(path, wl.random_steps(1, robots, 1))
        return path

    @staticmethod
    def _config_files(architecture, params, folder):
        """Writes the files `--arch` and `--config` read; returns their paths."""
        os.makedirs(folder, exist_ok=True)
        arch, config = os.path.join(folder, "arch.json"), os.path.join(folder, "params.json")
        write_json(arch, architecture)
        write_json(config, params)
        return arch, config

    def check_point(self, point):
        """Adds `effective` (the model's configuration) and `hash` to the
        point, or raises Refused."""
        with tempfile.TemporaryDirectory(dir=self.work) as tmp:
            arch, params = self._config_files(point["architecture"], point["params"], tmp)
            p = _run([self.mrca, "accel", "--check", "--states", self.states_file(point["robots"]),
                      "--arch", arch, "--config", params, "--policy", point["policy"]], "mrca accel --check")
        eff = json.loads(p.stdout.strip().splitlines()[-1])
        point["effective"] = {"accelerator": eff["accelerator"], "architecture": eff["architecture"]}
        point["hash"] = sp.digest({"effective": point["effective"], "robots": point["robots"],
                                   "workload": self.space.workload_identity(point["robots"]),
                                   "period_s": self.space.period_s(), "target": self.space.target})
        return point

    def folder(self, point_hash):
        return os.path.join(self.out, "points", point_hash)

    def measure_point(self, point):
        """Runs the point; returns its metrics (and writes the folder)."""
        folder = self.folder(point["hash"])
        arch, params = self._config_files(point["effective"]["architecture"], point["effective"]["accelerator"],
                                          folder)
        n = point["robots"]
        metrics = {"robots": n}
        if self.space.workload["kind"] == "scenario":
            _run([self.mrca, "run", self.space.workload["file"], "--arch", arch, "--config", params, "--policy",
                  point["policy"], "--out", folder, "--no-plot", "--trace-steps", "0"], "mrca run")
            with open(os.path.join(folder, "summary.json")) as f:
                summary = json.load(f)
            report = {"summary": summary}
            metrics.update(scene_metrics(summary))
        else:
            _run([self.mrca, "accel", "--states", self.states_file(n), "--arch", arch, "--config", params,
                  "--period", repr(self.space.period_s()), "--out", folder], "mrca accel")
            with open(os.path.join(folder, "report.json")) as f:
                report = json.load(f)
            metrics.update(accel_metrics(report))
            trace = os.path.join(folder, "trace.json")  # large; `mrca accel --out` makes it again
            if os.path.exists(trace):
                os.remove(trace)
        s = _run([self.mrca, "synth", "all", "--robots", str(n), "--arch", arch, "--config", params,
                  "--target", self.space.target, "--cache", self.synth_cache], "mrca synth")
        synth = json.loads(s.stdout)
        total = synth["accelerator"]
        metrics.update({k: total[k] for k in ("lut", "ff", "dsp", "bram")})
        metrics["synth_tool"] = synth.get("tool", "")
        metrics["max_control_rate_hz"] = 1e9 / metrics["latency_max_ns"] if metrics["latency_max_ns"] > 0 else None
        metrics["robot_decisions_per_s"] = (metrics["max_control_rate_hz"] * n
                                            if metrics["max_control_rate_hz"] else None)
        write_json(os.path.join(folder, "synth.json"), synth)
        if not os.path.exists(os.path.join(folder, "report.json")):
            write_json(os.path.join(folder, "report.json"), report)
        return metrics


def _latency(lat_cycles, clock_ns):
    return {"latency_min_cycles": lat_cycles["min"], "latency_p50_cycles": lat_cycles["p50"],
            "latency_p99_cycles": lat_cycles["p99"], "latency_max_cycles": lat_cycles["max"],
            "latency_p50_ns": lat_cycles["p50"] * clock_ns, "latency_p99_ns": lat_cycles["p99"] * clock_ns,
            "latency_max_ns": lat_cycles["max"] * clock_ns}


def _kind(instance):
    """accelerator.r2_collision_unit0, accelerator.c1_update_unit0 (shared controller 1's),
    accelerator.cordic_shared0_rotate -> the unit kind."""
    name = re.sub(r"^[rc]\d+_", "", instance.rsplit(".", 1)[-1])
    for k in UNIT_KINDS:
        if name.startswith(k):
            return k
    return None


def accel_metrics(r):
    m = _latency(r["latency_cycles"], r["clock_ns"])
    m.update({"steps": r["steps"], "deadline_misses": r["deadline_misses"], "failed_steps": r["failed_steps"],
              "watchdog_trips": r["watchdog_trips"], "selector_iterations": r["selector_iterations"],
              "fallbacks": r["fallbacks"], "overflows": r["overflows"]})
    busy, count = {}, {}
    for u in r["units"]:
        k = _kind(u["instance"])
        if k is None:
            continue
        busy[k] = busy.get(k, 0.0) + u["utilisation_in_steps"]
        count[k] = count.get(k, 0) + 1
    wait = {}
    for a in r.get("arbiters", []):
        k = _kind(a["arbiter"])
        if k is not None:
            wait[k] = wait.get(k, 0) + a["arbitration_wait_cycles"]
    for k in UNIT_KINDS:
        # Mean over the kind's instances of the share of step time each is busy.
        m["util_" + k] = round(busy[k] / count[k], 6) if count.get(k) else None
        m["arb_wait_cycles_" + k] = wait.get(k, 0)
    return m


def scene_metrics(s):
    a = s["accelerator"]
    m = _latency(a["latency_cycles"], a["clock_ns"])
    arrivals = [r["arrival_s"] for r in s["robots"] if r.get("reached")]
    m.update({"steps": a["steps"], "deadline_misses": a["deadline_misses"], "failed_steps": a["failed_steps"],
              "watchdog_trips": a["watchdog_trips"], "selector_iterations": a["selector_iterations"],
              "fallbacks": a["fallbacks"], "overflows": a["overflows"], "all_reached": s["all_reached"],
              "reached": s["reached_count"], "contacts": s["safety"]["physical_contacts"],
              "min_separation_m": s["safety"]["min_separation_m"],
              "makespan_s": max(arrivals) if s["all_reached"] and arrivals else None})
    for k in UNIT_KINDS:
        m["util_" + k] = None
        m["arb_wait_cycles_" + k] = None
    return m
