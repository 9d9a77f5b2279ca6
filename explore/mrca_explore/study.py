"""The sweep on Optuna: its storage holds every point's result, so that a
rerun or an extended space reuses finished points, an interrupted sweep
resumes, and workers on several machines share one sweep (`--storage URL`).

One trial measures one point. Grid and random searches enqueue their points
(trial parameter `point`: the combination's index in the space); workers pop
them. NSGA-II proposes the axes' values itself. A worker's trial beats a
heartbeat; a trial whose worker died (no beat for the grace period) is
failed and re-enqueued by Optuna (RetryFailedTrialCallback), so a killed
worker loses nothing. Results are keyed by the point's hash: a trial of a
point already measured (a retry, a duplicate) reuses the result.
"""

import json
import os
import threading
import time
import warnings

import optuna
from optuna.storages import RDBStorage, RetryHeartbeatStaleTrialCallback
from optuna.trial import TrialState

from mrca_explore import measure
from mrca_explore import space as sp

HEARTBEAT_S = 5
GRACE_S = 20

# The heartbeat API is marked experimental; its messages and Optuna's
# per-trial log lines would drown the progress bar.
warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
warnings.filterwarnings("ignore", category=FutureWarning, module="optuna")
optuna.logging.set_verbosity(optuna.logging.WARNING)


def default_storage(out_dir):
    return "sqlite:///" + os.path.join(os.path.abspath(out_dir), "study.db")


class _Storage(RDBStorage):
    """RDBStorage whose claim of a waiting trial (WAITING -> RUNNING) is
    atomic between this process' threads too: SQLite has no row locks, so
    two threads could otherwise both claim one trial. Between processes a
    server database (PostgreSQL) locks the row itself."""

    _claim = threading.Lock()

    def _get_stale_trial_ids(self, study_id):
        # Optuna ignores a running trial that never beat (its worker died
        # between claiming it and the first beat): it would run forever.
        # Such a trial is stale once the grace period has passed since its
        # start (which Optuna stamps with the worker's local clock).
        import datetime
        from optuna.storages._rdb import models
        stale = super()._get_stale_trial_ids(study_id)
        session = self.scoped_session()
        try:
            now = datetime.datetime.now()
            for t in (session.query(models.TrialModel).filter(models.TrialModel.state == TrialState.RUNNING)
                      .filter(models.TrialModel.study_id == study_id).all()):
                if not t.heartbeats and t.datetime_start is not None and \
                        (now - t.datetime_start.replace(tzinfo=None)).total_seconds() > self.grace_period:
                    stale.append(t.trial_id)
        finally:
            session.close()
        return stale

    def set_trial_state_values(self, trial_id, state, values=None):
        if state == TrialState.RUNNING:
            with self._claim:
                return super().set_trial_state_values(trial_id, state, values)
        return super().set_trial_state_values(trial_id, state, values)


def _driver(url):
    """postgresql://... through psycopg2 (Debian's python3-psycopg2) when the
    newer psycopg, SQLAlchemy 2.1's default, is not installed."""
    if url.startswith("postgresql://") or url.startswith("postgres://"):
        try:
            import psycopg  # noqa: F401
        except ImportError:
            return "postgresql+psycopg2://" + url.split("://", 1)[1]
    return url


def open_storage(url, grace_s=GRACE_S):
    url = _driver(url)
    kwargs = {}
    if url.startswith("sqlite"):
        kwargs["engine_kwargs"] = {"connect_args": {"timeout": 120}}
    return _Storage(url, heartbeat_interval=max(1, min(HEARTBEAT_S, grace_s // 4)), grace_period=grace_s,
                      heartbeat_stale_trial_callback=RetryHeartbeatStaleTrialCallback(max_retry=3), **kwargs)


class Sweep:
    """The points of a space, the study that carries them, and the work of
    measuring them (shared by the coordinator and every worker)."""

    def __init__(self, space, bench, storage_url, progress=None, grace_s=GRACE_S):
        self.space, self.bench = space, bench
        self.storage = _retry(lambda: open_storage(storage_url, grace_s))
        self.combos = list(space.combinations())
        self._index = {sp.canonical(c): i for i, c in enumerate(self.combos)}
        # One study per set of points and objectives: an extended space is a
        # new study, whose finished points come back from their folders.
        self.study_name = "mrca-explore-%s-%s" % (space.name, sp.digest(
            {"combos": self.combos, "objectives": space.objectives, "search": space.search,
             "workload": space.workload_identity(None), "period_s": space.period_s(), "target": space.target,
             "base": space.base_arch, "params": space.base_params, "policy": space.policy}, 8))
        directions = ["minimize"] * len(space.objectives)
        sampler = None
        if space.search["kind"] == "nsga2":
            sampler = optuna.samplers.NSGAIISampler(seed=space.search["seed"],
                                                    constraints_func=_constraints_of)
        try:
            self.study = _retry(lambda: optuna.create_study(storage=self.storage, study_name=self.study_name,
                                                            directions=directions, sampler=sampler,
                                                            load_if_exists=True))
        except ValueError as e:
            raise sp.SpaceError("objectives", "the study %s in this storage has other objectives (%s); "
                                "use another --out or --storage" % (self.study_name, e))
        self.progress = progress
        self.lock = threading.Lock()
        self.evaluated = 0   # points this process simulated
        self.reused = 0      # points found measured (storage or folder)
        self.refused = 0
        self._checked = {}   # combination index -> checked point (or Refused)
        self.selected = set(range(len(self.combos)))
        if space.search["kind"] == "random":
            self.selected = {self.index_of(c) for c in space.chosen_combinations()}

    # -- points ------------------------------------------------------------
    def checked(self, index):
        """The point of combination `index` after the model's check (cached)."""
        with self.lock:
            if index in self._checked:
                return self._checked[index]
        point = self.space.point(self.combos[index])
        try:
            self.bench.check_point(point)
        except measure.Refused as e:
            point["refused"] = str(e)
        with self.lock:
            self._checked[index] = point
        return point

    def index_of(self, combo):
        return self._index[sp.canonical(combo)]

    # -- one trial -----------------------------------------------------------
    def objective(self, trial):
        if self.space.search["kind"] == "nsga2":
            combo = {a.path: a.values[trial.suggest_categorical("i:" + a.path, list(range(len(a.values))))]
                     for a in self.space.axes}
            index = self.index_of(combo)
        else:
            if not self._queued(trial):  # asked as the queue ran dry (another worker took the last point)
                raise optuna.TrialPruned("not a queued point")
            index = trial.suggest_int("point", 0, len(self.combos) - 1)
        point = self.checked(index)
        result = self.result_of(point, index)
        trial.set_user_attr("result", result)
        if self.progress:
            self.progress(result)
        if result["refused"]:
            raise optuna.TrialPruned(result["reason"])
        if self.space.search["kind"] == "nsga2":
            trial.set_user_attr("constraint", [0.0 if result["feasible"] else 1.0])
        values = [result["metrics"].get(m) for m in self.space.objectives]
        if any(v is None for v in values):
            raise optuna.TrialPruned("no %s" % ", ".join(m for m, v in zip(self.space.objectives, values) if v is None))
        return values

    def _queued(self, trial):
        for t in self.study.get_trials(deepcopy=False):
            if t.number == trial.number:
                return "point" in t.system_attrs.get("fixed_params", {})
        return False

    def result_of(self, point, index):
        base = {"index": index, "combo": point["combo"], "robots": point["robots"], "policy": point["policy"]}
        if "refused" in point:
            with self.lock:
                self.refused += 1
            h = sp.digest({"refused": point["combo"], "space": self.space.name})
            return dict(base, point=h, refused=True, feasible=False, reason="refused: " + point["refused"],
                        metrics={})
        h = point["hash"]
        with measure.PointLock(self.bench.folder(h)):  # one measurement of a point at a time on this machine
            metrics = self._measured(point)
        feasible, reason = judge(metrics, self.space)
        return dict(base, point=h, refused=False, feasible=feasible, reason=reason, metrics=metrics)

    def _measured(self, point):
        h = point["hash"]
        cached = self._cached(h)
        if cached is not None:
            with self.lock:
                self.reused += 1
            return cached
        metrics = self.bench.measure_point(point)
        with self.lock:
            self.evaluated += 1
        measure.write_json(os.path.join(self.bench.folder(h), "config.json"),
                           {"point": h, "space": self.space.name, "combo": point["combo"],
                            "robots": point["robots"], "policy": point["policy"],
                            "workload": self.space.workload_identity(point["robots"]),
                            "control_period_s": self.space.period_s(), "target": self.space.target,
                            "accelerator": point["effective"]["accelerator"],
                            "architecture": point["effective"]["architecture"]})
        # Written last: a folder with metrics.json is a finished point.
        measure.write_json(os.path.join(self.bench.folder(h), "metrics.json"), metrics)
        return metrics

    def _cached(self, h):
        path = os.path.join(self.bench.folder(h), "metrics.json")
        if os.path.exists(path):
            with open(path) as f:
                return json.load(f)
        for t in self.study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.PRUNED)):
            r = t.user_attrs.get("result")
            if r is not None and r["point"] == h and not r["refused"]:
                return r["metrics"]
        return None

    # -- the queue -----------------------------------------------------------
    def enqueue_missing(self, indices):
        """Enqueues the points of `indices` that no trial has finished, is
        running or is waiting for. Returns how many are outstanding."""
        trials = self.study.get_trials(deepcopy=False)
        have = set()
        for t in trials:
            if t.state in (TrialState.COMPLETE, TrialState.PRUNED, TrialState.RUNNING, TrialState.WAITING):
                if "point" in t.params:
                    have.add(t.params["point"])
                elif t.state == TrialState.WAITING and "point" in t.system_attrs.get("fixed_params", {}):
                    have.add(t.system_attrs["fixed_params"]["point"])
        for i in indices:
            if i not in have:
                self.study.enqueue_trial({"point": i})
        return self.outstanding(indices)

    def outstanding(self, indices):
        done = set()
        for t in self.study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.PRUNED)):
            if "point" in t.params:
                done.add(t.params["point"])
        return [i for i in indices if i not in done]

    def _count(self, state):
        return len(self.study.get_trials(deepcopy=False, states=(state,)))

    def work(self, jobs, poll_s=2.0):
        """Pops and measures waiting trials on `jobs` threads until none is
        waiting and none is running (another worker's, or a stale one that
        Optuna then fails and re-enqueues)."""
        if self.space.search["kind"] == "nsga2":
            done = len(self.study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.PRUNED)))
            left = max(self.space.search["trials"] - done, 0)
            if left:
                self.study.optimize(self.objective, n_trials=left, n_jobs=jobs, catch=(measure.Failed,))
            return

        if jobs == 0:
            # A coordinator that measures nothing: the workers take every
            # point; wait until none is waiting or running (failing stale
            # ones, which Optuna re-enqueues), counting what they finish.
            finished = 0
            while True:
                optuna.storages.fail_stale_trials(self.study)
                done = self._count(TrialState.COMPLETE) + self._count(TrialState.PRUNED)
                while self.progress and finished < done:
                    finished += 1
                    self.progress({"point": ""})
                if self._count(TrialState.WAITING) == 0 and self._count(TrialState.RUNNING) == 0:
                    return
                time.sleep(poll_s)

        def one_worker():
            while True:
                optuna.storages.fail_stale_trials(self.study)
                if self._count(TrialState.WAITING) > 0:
                    self.study.optimize(self.objective, n_trials=1, catch=(measure.Failed,))
                    continue
                if self._count(TrialState.RUNNING) > 0:
                    time.sleep(poll_s)  # others' points: wait for them, or for their heartbeat to go stale
                    continue
                return

        threads = [threading.Thread(target=one_worker, daemon=True) for _ in range(max(jobs, 1))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()


def _lost_race(e):
    """Did another process create the same table, type or study first? A
    unique-key violation, or (PostgreSQL, CREATE TABLE racing CREATE TABLE)
    a ProgrammingError whose driver error is DuplicateTable/DuplicateObject."""
    import sqlalchemy.exc
    if isinstance(e, (sqlalchemy.exc.IntegrityError, optuna.exceptions.DuplicatedStudyError)):
        return True
    return (isinstance(e, sqlalchemy.exc.ProgrammingError)
            and type(getattr(e, "orig", None)).__name__ in ("DuplicateTable", "DuplicateObject"))


def _retry(make, tries=5):
    """Processes that start together race to create the storage's tables and
    the study (all but one lose, see _lost_race): the losers retry."""
    for k in range(tries):
        try:
            return make()
        except Exception as e:  # noqa: BLE001 (re-raised unless it is a lost race)
            if k == tries - 1 or not _lost_race(e):
                raise
            time.sleep(0.5 + k)


def _constraints_of(trial):
    return trial.user_attrs.get("constraint", [0.0])


def judge(m, space):
    """Feasible under the space's constraints? With the reasons when not."""
    why = []
    for k in ("lut", "ff", "dsp", "bram"):
        if k in space.constraints and m.get(k) is not None and m[k] > space.constraints[k]:
            why.append("%s %d > %d" % (k, m[k], space.constraints[k]))
    if "control_period_s" in space.constraints and m.get("deadline_misses", 0) > 0:
        why.append("%d deadline misses at %g s (max latency %g ns)"
                   % (m["deadline_misses"], space.constraints["control_period_s"], m["latency_max_ns"]))
    if m.get("failed_steps"):
        why.append("%d steps failed (watchdog)" % m["failed_steps"])
    if "all_reached" in m and not m["all_reached"]:
        why.append("%d robots did not arrive" % (m["robots"] - m["reached"]))
    if m.get("contacts"):
        why.append("%d contacts" % m["contacts"])
    return (not why), "; ".join(why)
