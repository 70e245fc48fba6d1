"""Monte Carlo campaigns on Dask (docs/campaigns.md): a base scenario run across dispersions
(start state, target, payload, mass-property errors, timing, damping, mode), every run
through the C planner, batches of runs as tasks of a dask.distributed cluster, results in
Parquet part files written as batches complete (resumable).

    from symgen.campaign import load_config, run_campaign
    summary = run_campaign(load_config("paper-4.3-dispersion"), "out/c43", workers=2)

Modules: config (TOML validation), distributions, runner (one run: draws, scenario, robots,
C planner, metrics; run_batch is the Dask task), models (payload / mass-error robots and
their compiled planners), engine (Dask, batching, timing), store (the folder, part files),
report (runs.parquet, summary.json, worst runs), figures, cli (`symgen campaign`).
"""
from .config import CampaignConfig, CampaignConfigError, load_config, parse_config_text  # noqa: F401

# the engine needs the `campaign` extra (dask[distributed], pyarrow): imported on first use,
# so that `symgen` without it still starts


def __getattr__(name):
    if name == "run_campaign":
        from .engine import run_campaign

        return run_campaign
    if name == "OutputError":
        from .store import OutputError

        return OutputError
    raise AttributeError(name)
