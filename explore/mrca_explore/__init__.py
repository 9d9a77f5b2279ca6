"""mrca explore: architecture exploration for the mrca accelerator.

A space file (docs/explore.md) names a base architecture, axes to sweep, a
workload, constraints and objectives. Every point is measured by the mrca
binary itself (`mrca accel` or `mrca run` for latency, `mrca synth` for area),
never estimated; Optuna's storage carries the sweep so that it resumes, and
so that workers on other machines can share it.

Modules: space (load, validate, enumerate), workload (the step inputs),
measure (one point), study (Optuna: storage, workers, retries), pareto,
report (CSV, JSON, Markdown, plots), cli (the command line).
"""
