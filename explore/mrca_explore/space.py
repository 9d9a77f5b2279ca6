"""The space file: strict loading, the axes, and the points they span.

Every error is a SpaceError naming the field path ("axes.robots[2]: ..."),
so that the command can report it on one line with exit status 2. The
model's own refusals (a combination it cannot build) are not errors here:
they come back from `mrca accel --check` per point (measure.check_point).
"""

import copy
import hashlib
import itertools
import json
import os
import random

UNITS = ("update_unit", "collision_unit", "velocity_selector", "cordic")
UNIT_FIELDS = ("mapping", "count", "micro_architecture", "latency", "ii")
ARCH_TOP = ("clock_ns", "scheduler_cycles", "controller_cycles", "watchdog_cycles", "controller_schedule",
            "target_checkers", "controllers", "state_read_cycles", "controller_dispatch")
MAX_TARGET_CHECKERS = 1024  # 0: one per robot; the RTL takes at most one per robot
# Shared controllers (docs/timing.md "Shared controllers and the state
# memory"): 0 one per robot, else C; the state memory's read latency; the
# dispatch after the barrier.
MAX_CONTROLLERS = 1024
MAX_STATE_READ_CYCLES = 64
DISPATCHES = ("interleaved", "next_free")
# The neighbour selection's micro-architecture ("all_pairs" or "grid"), its
# distance lanes, 1..64, and its grid's cells a side, 2^(1..6), and the
# parallel CORDIC's micro-rotations per register stage, and the pipelined
# collision unit's register stages (docs/timing.md).
ARCH_NESTED = ("neighbour_select.micro_architecture", "neighbour_select.lanes", "neighbour_select.grid_bits",
               "cordic.rotations_per_stage", "collision_unit.stages")
NEIGHBOUR_MICRO = ("all_pairs", "grid")
MAX_LANES = 64
MAX_GRID_BITS = 6
MAX_ROTATIONS_PER_STAGE = 48  # the CORDIC's iteration cap; the model refuses more than its iterations
MAX_CD_STAGES = 6  # the model refuses fewer than 3, and any with the iterative unit
SCHEDULES = ("sequential", "overlapped")
POLICIES = ("thesis", "rvo")
MAPPINGS = ("per_robot", "shared")
TOP_KEYS = ("name", "description", "base", "params", "policy", "robots", "axes", "workload", "constraints",
            "objectives", "search", "target")
CONSTRAINTS = ("lut", "ff", "dsp", "bram", "control_period_s")
# Metrics an objective may minimise (every one is a column of points.csv).
OBJECTIVES = ("lut", "ff", "dsp", "bram", "latency_p50_cycles", "latency_p99_cycles", "latency_max_cycles",
              "latency_p99_ns", "latency_max_ns", "deadline_misses", "makespan_s", "contacts")
DEFAULT_OBJECTIVES = ["lut", "dsp", "latency_p99_cycles"]
SEARCH_KINDS = ("grid", "random", "nsga2")
GENERATORS = ("random", "circle")
MAX_ROBOTS = 1024


class SpaceError(Exception):
    """A bad space file: `field` is the path of the offending key."""

    def __init__(self, field, problem):
        super().__init__("%s: %s" % (field, problem) if field else problem)
        self.field = field
        self.problem = problem


def _strict_object(pairs):
    seen = {}
    for k, v in pairs:
        if k in seen:
            raise SpaceError(k, "duplicate key")
        seen[k] = v
    return seen


def read_json(path, what):
    """Parses a JSON file strictly (duplicate keys refused)."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise SpaceError(what, "cannot read %s (%s)" % (path, e.strerror))
    try:
        return json.loads(text, object_pairs_hook=_strict_object)
    except SpaceError as e:
        raise SpaceError(what, "%s: %s" % (path, e))
    except ValueError as e:
        raise SpaceError(what, "%s: not JSON (%s)" % (path, e))


def _only(obj, allowed, where):
    for k in obj:
        if k not in allowed:
            raise SpaceError(where + k if where else k,
                             "unknown key (expected one of: %s)" % ", ".join(allowed))


def _is_int(v):
    return isinstance(v, int) and not isinstance(v, bool)


def _positive_int(v, field, hi=None):
    if not _is_int(v) or v < 1 or (hi is not None and v > hi):
        raise SpaceError(field, "expected an integer in [1, %s], got %s" % (hi or "...", json.dumps(v)))
    return v


def canonical(obj):
    return json.dumps(obj, sort_keys=True, separators=(",", ":"))


def digest(obj, n=12):
    return hashlib.sha256(canonical(obj).encode()).hexdigest()[:n]


def file_digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


class Axis:
    """One swept key: `path` as written, `kind` arch, param, robots or policy."""

    def __init__(self, path, kind, values):
        self.path, self.kind, self.values = path, kind, values

    def apply(self, value, arch, params):
        """Sets the axis' key in the architecture or the parameters (robots
        and policy are the point's own fields)."""
        if self.kind not in ("arch", "param"):
            return
        keys = self.path.split(".")
        target = arch if self.kind == "arch" else params
        for k in keys[:-1]:
            target = target.setdefault(k, {})
        target[keys[-1]] = value


def _classify(path, field, defaults):
    """Which configuration an axis path belongs to; `defaults` are the
    effective parameters (`mrca eval --dump-config`), the names a parameter
    axis may use."""
    if path in ("robots", "policy"):
        return path
    if path in ARCH_TOP or path in ARCH_NESTED:
        return "arch"
    keys = path.split(".")
    if len(keys) == 2 and keys[0] in UNITS and keys[1] in UNIT_FIELDS:
        return "arch"
    node = defaults
    for k in keys:
        if not isinstance(node, dict) or k not in node:
            raise SpaceError(field, "unknown key '%s' (expected robots, policy, %s, %s, UNIT.FIELD with UNIT in "
                             "%s and FIELD in %s, or a parameter of docs/config.md such as cordic.iterations)"
                             % (path, ", ".join(ARCH_TOP), ", ".join(ARCH_NESTED), "/".join(UNITS),
                                "/".join(UNIT_FIELDS)))
        node = node[k]
    if isinstance(node, dict):
        raise SpaceError(field, "'%s' is a group of parameters; name one of its keys (%s)"
                         % (path, ", ".join(node)))
    return "param"


def _check_value(axis_kind, path, v, field):
    """Type checks the file can make; value ranges are the model's to refuse."""
    if axis_kind == "robots":
        _positive_int(v, field, MAX_ROBOTS)
    elif axis_kind == "policy":
        if v not in POLICIES:
            raise SpaceError(field, "expected \"thesis\" or \"rvo\", got %s" % json.dumps(v))
    elif path.endswith(".mapping"):
        if v not in MAPPINGS:
            raise SpaceError(field, "expected \"per_robot\" or \"shared\", got %s" % json.dumps(v))
    elif path.endswith(".count"):
        if v != "n-1" and not (_is_int(v) and v >= 1):
            raise SpaceError(field, "expected a positive integer or \"n-1\", got %s" % json.dumps(v))
    elif path == "target_checkers":
        if not (_is_int(v) and 0 <= v <= MAX_TARGET_CHECKERS):
            raise SpaceError(field, "expected 0 (one per robot) or a number of shared checkers up to %d, got %s"
                             % (MAX_TARGET_CHECKERS, json.dumps(v)))
    elif path == "controllers":
        if not (_is_int(v) and 0 <= v <= MAX_CONTROLLERS):
            raise SpaceError(field, "expected 0 (one per robot) or a number of shared controllers up to %d, got %s"
                             % (MAX_CONTROLLERS, json.dumps(v)))
    elif path == "state_read_cycles":
        if not (_is_int(v) and 0 <= v <= MAX_STATE_READ_CYCLES):
            raise SpaceError(field, "expected 0..%d, got %s" % (MAX_STATE_READ_CYCLES, json.dumps(v)))
    elif path == "controller_dispatch":
        if v not in DISPATCHES:
            raise SpaceError(field, "expected \"interleaved\" or \"next_free\", got %s" % json.dumps(v))
    elif path == "neighbour_select.lanes":
        _positive_int(v, field, MAX_LANES)
    elif path == "neighbour_select.grid_bits":
        _positive_int(v, field, MAX_GRID_BITS)
    elif path == "neighbour_select.micro_architecture":
        if v not in NEIGHBOUR_MICRO:
            raise SpaceError(field, "expected \"all_pairs\" or \"grid\", got %s" % json.dumps(v))
    elif path == "cordic.rotations_per_stage":
        _positive_int(v, field, MAX_ROTATIONS_PER_STAGE)
    elif path == "collision_unit.stages":
        _positive_int(v, field, MAX_CD_STAGES)
    elif path == "controller_schedule":
        if v not in SCHEDULES:
            raise SpaceError(field, "expected \"sequential\" or \"overlapped\", got %s" % json.dumps(v))
    elif path.endswith(".micro_architecture"):
        if not isinstance(v, str):
            raise SpaceError(field, "expected a string, got %s" % json.dumps(v))
    elif isinstance(v, (dict, list)) or v is None:
        raise SpaceError(field, "expected a number, string or boolean, got %s" % json.dumps(v))


class Space:
    """A loaded, validated space file. `defaults` is a callable giving the
    effective parameters of a policy (the names parameter axes may use)."""

    def __init__(self, path, defaults):
        self.path = os.path.abspath(path)
        self.dir = os.path.dirname(self.path)
        doc = read_json(self.path, "space")
        if not isinstance(doc, dict):
            raise SpaceError("", "a space file is a JSON object")
        _only(doc, TOP_KEYS, "")
        self.name = doc.get("name", os.path.splitext(os.path.basename(path))[0])
        if not isinstance(self.name, str) or not self.name:
            raise SpaceError("name", "expected a non-empty string")
        self.description = doc.get("description", "")
        self.base_arch, self.base_label = self._load_base(doc)
        self.base_params = self._load_params(doc)
        self.policy = doc.get("policy", self.base_params.get("policy", "rvo"))
        if self.policy not in POLICIES:
            raise SpaceError("policy", "expected \"thesis\" or \"rvo\", got %s" % json.dumps(self.policy))
        self.target = doc.get("target", "xilinx")
        if self.target not in ("xilinx", "ice40"):
            raise SpaceError("target", "expected \"xilinx\" or \"ice40\", got %s" % json.dumps(self.target))
        self.robots = doc.get("robots")
        if self.robots is not None:
            _positive_int(self.robots, "robots", MAX_ROBOTS)
        self.axes = self._load_axes(doc.get("axes", {}), defaults)
        self.workload = self._load_workload(doc.get("workload"))
        self.constraints = self._load_constraints(doc.get("constraints", {}))
        self.objectives = self._load_objectives(doc.get("objectives", DEFAULT_OBJECTIVES))
        self.search = self._load_search(doc.get("search", {"kind": "grid"}))

    # -- sections --------------------------------------------------------
    def _load_base(self, doc):
        if "base" not in doc:
            raise SpaceError("base", "missing (an architecture file, relative to the space file, or an object)")
        base = doc["base"]
        if isinstance(base, str):
            p = os.path.join(self.dir, base)
            arch = read_json(p, "base")
            if not isinstance(arch, dict):
                raise SpaceError("base", "%s: an architecture is a JSON object" % base)
            return arch, base
        if isinstance(base, dict):
            return copy.deepcopy(base), "inline"
        raise SpaceError("base", "expected a file name or an architecture object, got %s" % json.dumps(base))

    def _load_params(self, doc):
        p = doc.get("params", {})
        if isinstance(p, str):
            p = read_json(os.path.join(self.dir, p), "params")
        if not isinstance(p, dict):
            raise SpaceError("params", "expected a parameter file name or object (docs/config.md)")
        return copy.deepcopy(p)

    def _load_axes(self, axes, defaults):
        if not isinstance(axes, dict):
            raise SpaceError("axes", "expected an object: key path -> list of values")
        out = []
        for path, values in axes.items():
            field = "axes." + path
            if not isinstance(values, list) or not values:
                raise SpaceError(field, "expected a non-empty list of values")
            kind = _classify(path, field, defaults(self.policy))
            for i, v in enumerate(values):
                _check_value(kind, path, v, "%s[%d]" % (field, i))
            if len({canonical(v) for v in values}) != len(values):
                raise SpaceError(field, "a value is listed twice")
            out.append(Axis(path, kind, values))
        return out

    def axis(self, path):
        for a in self.axes:
            if a.path == path:
                return a
        return None

    def _load_workload(self, w):
        if w is None:
            raise SpaceError("workload", "missing ({\"states\": FILE}, {\"scenario\": FILE} or "
                             "{\"generate\": \"random\"|\"circle\", \"steps\": K, \"seed\": S})")
        if not isinstance(w, dict):
            raise SpaceError("workload", "expected an object")
        kinds = [k for k in ("states", "scenario", "generate") if k in w]
        if len(kinds) != 1:
            raise SpaceError("workload", "give exactly one of states, scenario, generate")
        kind = kinds[0]
        if kind in ("states", "scenario"):
            _only(w, (kind,), "workload.")
            if not isinstance(w[kind], str):
                raise SpaceError("workload." + kind, "expected a file name")
            p = os.path.join(self.dir, w[kind])
            if not os.path.isfile(p):
                raise SpaceError("workload." + kind, "no such file: %s" % w[kind])
            if self.axis("robots") is not None:
                raise SpaceError("axes.robots", "the robots come from the %s file; sweep robots with "
                                 "{\"generate\": ...}" % kind)
            wl = {"kind": kind, "file": p, "digest": file_digest(p)}
            if kind == "scenario":
                scene = read_json(p, "workload.scenario")
                if not isinstance(scene, dict) or not isinstance(scene.get("robots"), list):
                    raise SpaceError("workload.scenario", "%s: no robots list (docs/scenario.md)" % w[kind])
                wl["robots"] = len(scene["robots"])
            else:
                with open(p) as f:
                    first = next((l for l in f if l.strip()), None)
                try:
                    wl["robots"] = len(json.loads(first)["robots"]) if first else 0
                except (ValueError, KeyError, TypeError):
                    raise SpaceError("workload.states", "%s: line 1 is not a step (mrca eval step format)" % w[kind])
            return wl
        _only(w, ("generate", "steps", "seed"), "workload.")
        if w["generate"] not in GENERATORS:
            raise SpaceError("workload.generate", "expected \"random\" or \"circle\", got %s" % json.dumps(w["generate"]))
        steps = _positive_int(w.get("steps", 50), "workload.steps", 100000)
        seed = w.get("seed", 1)
        if not _is_int(seed):
            raise SpaceError("workload.seed", "expected an integer, got %s" % json.dumps(seed))
        if self.robots is None and self.axis("robots") is None:
            raise SpaceError("robots", "a generated workload needs robots (a number, or an axis)")
        return {"kind": "generate", "generate": w["generate"], "steps": steps, "seed": seed}

    def _load_constraints(self, c):
        if not isinstance(c, dict):
            raise SpaceError("constraints", "expected an object")
        _only(c, CONSTRAINTS, "constraints.")
        for k, v in c.items():
            if k == "control_period_s":
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v <= 3600:
                    raise SpaceError("constraints.control_period_s", "expected a period in (0, 3600] s, got %s"
                                     % json.dumps(v))
            elif not _is_int(v) or v < 0:
                raise SpaceError("constraints." + k, "expected a non-negative integer budget, got %s" % json.dumps(v))
        return dict(c)

    def _load_objectives(self, o):
        if not isinstance(o, list) or not o:
            raise SpaceError("objectives", "expected a non-empty list of metrics to minimise")
        for i, m in enumerate(o):
            if m not in OBJECTIVES:
                raise SpaceError("objectives[%d]" % i, "unknown metric %s (expected one of: %s)"
                                 % (json.dumps(m), ", ".join(OBJECTIVES)))
        if len(set(o)) != len(o):
            raise SpaceError("objectives", "a metric is listed twice")
        if self.workload["kind"] != "scenario":
            for i, m in enumerate(o):
                if m in ("makespan_s", "contacts"):
                    raise SpaceError("objectives[%d]" % i, "%s needs a scenario workload" % m)
        return list(o)

    def _load_search(self, s):
        if not isinstance(s, dict) or "kind" not in s:
            raise SpaceError("search", "expected {\"kind\": \"grid\"|\"random\"|\"nsga2\", ...}")
        kind = s["kind"]
        if kind not in SEARCH_KINDS:
            raise SpaceError("search.kind", "expected one of %s, got %s" % (", ".join(SEARCH_KINDS), json.dumps(kind)))
        if kind == "grid":
            _only(s, ("kind",), "search.")
            return {"kind": "grid"}
        key = "samples" if kind == "random" else "trials"
        _only(s, ("kind", key, "seed"), "search.")
        if key not in s:
            raise SpaceError("search." + key, "missing (how many points to evaluate)")
        n = _positive_int(s[key], "search." + key, 1000000)
        seed = s.get("seed", 1)
        if not _is_int(seed):
            raise SpaceError("search.seed", "expected an integer, got %s" % json.dumps(seed))
        return {"kind": kind, key: n, "seed": seed}

    # -- points ----------------------------------------------------------
    def grid_size(self):
        n = 1
        for a in self.axes:
            n *= len(a.values)
        return n

    def combinations(self):
        """Every combination of the axes, in file order (the last axis fastest)."""
        for values in itertools.product(*[a.values for a in self.axes]):
            yield dict(zip([a.path for a in self.axes], values))

    def chosen_combinations(self):
        """The combinations the search evaluates up front: all (grid), a
        seeded sample (random); nsga2 proposes its own (study.py)."""
        combos = list(self.combinations())
        if self.search["kind"] == "random" and self.search["samples"] < len(combos):
            idx = sorted(random.Random(self.search["seed"]).sample(range(len(combos)), self.search["samples"]))
            combos = [combos[i] for i in idx]
        return combos

    def point(self, combo):
        """The configuration of one combination, before the model checks it."""
        arch = copy.deepcopy(self.base_arch)
        params = copy.deepcopy(self.base_params)
        policy = combo.get("policy", self.policy)
        robots = combo.get("robots", self.robots)
        if self.workload["kind"] != "generate":
            robots = self.workload["robots"]
        for a in self.axes:
            a.apply(combo[a.path], arch, params)
        return {"combo": combo, "architecture": arch, "params": params, "policy": policy, "robots": robots}

    def workload_identity(self, robots):
        w = self.workload
        if w["kind"] == "generate":
            return {"generate": w["generate"], "steps": w["steps"], "seed": w["seed"], "robots": robots}
        return {w["kind"]: w["digest"]}

    def period_s(self):
        return self.constraints.get("control_period_s", 0.1)
