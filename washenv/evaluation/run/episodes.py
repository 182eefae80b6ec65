"""One job run as one episode: its row of episodes.csv and, if asked for, its trace.

Unstable episodes are recorded as unstable with empty metrics (the statistics exclude
them and say how many there were); a trace keeps the steps before the simulation became
unstable. The episode itself is :func:`washenv.evaluation.run.rollout_loop.run_policy_episode`'s.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, MutableMapping
from typing import Any

import numpy as np

from washenv.evaluation.run.jobs import Job
from washenv.evaluation.run.rollout_loop import run_policy_episode
from washenv.evaluation.run.schema import (
    TRACE_KEYS,
    EpisodeDetail,
    EpisodeRow,
    metric_columns,
)

#: A worker's policies, built once each: (spec, trust_model) -> Policy.
BuiltPolicies = MutableMapping[tuple[str, bool], Any]


def run_episode(job: Job, built: BuiltPolicies | None = None
                ) -> tuple[EpisodeRow, dict[str, np.ndarray] | None]:
    """Run one episode and return its row (and its trace, if asked for): the job says
    everything, its env (``job.env``, ``job.env_id``) included.

    ``built`` holds the policies this worker has built (None: build afresh): a policy is
    built once per worker and run from its ``reset(seed, context)`` each episode, which
    starts it afresh (the same episodes as a policy built for each, bit for bit)."""
    import gymnasium as gym

    from washenv import SPIN_CONTROL_ID
    from washenv.loads import LoadSpec
    from washenv.loads.wet import WetLoad
    from washenv.policy import make_policy

    t0 = time.perf_counter()
    key = (job.policy, job.trust_model)
    policy = None if built is None else built.get(key)
    if policy is None:
        policy = make_policy(job.policy, trust_model=job.trust_model)
        if built is not None:
            built[key] = policy
    # No TimeLimit: the env ends every episode at its profile's end itself, and other
    # profiles or control periods than the registered default have other lengths.
    env = gym.make(job.env_id, **{"max_episode_steps": -1, **job.env})
    load_type = WetLoad if job.env_id == SPIN_CONTROL_ID else LoadSpec
    load = load_type.from_dict(job.load)
    trace: dict[str, list] = {k: [] for k in TRACE_KEYS}

    def record(steps: int, info: Mapping[str, Any], done: bool) -> None:
        if steps and job.record_trace and not info.get("unstable"):  # not the reset's info
            for k in trace:
                trace[k].append(info[k])

    outcome = run_policy_episode(env, policy, seed=job.seed, load=load, on_step=record)
    info, steps = outcome.info, outcome.steps
    env.close()
    ep = info["episode_summary"]
    unstable = bool(ep["unstable"])
    metrics = {col: "" if unstable else ep.get(col, float("nan"))  # no headline if score=None
               for col in metric_columns(ep if "rmc_end" in ep else ())}
    detail = EpisodeDetail(unstable_reason=str(info.get("unstable_reason") or ""),
                           t_end_s=float(info.get("t", float("nan"))),
                           profile_s=float(getattr(getattr(env.unwrapped, "profile", None),
                                                   "duration", float("nan"))))
    row = EpisodeRow(policy=job.policy, load=load.name, seed=job.seed, metrics=metrics,
                     unstable=unstable,
                     termination="unstable" if unstable else ";".join(info.get("termination",
                                                                               [])),
                     steps=steps, wall_s=round(time.perf_counter() - t0, 3), detail=detail)
    out = None
    if job.record_trace:
        out = {k: np.asarray(v, dtype=float) for k, v in trace.items()}
        out["policy"] = np.asarray(job.policy)
        out["load"] = np.asarray(load.name)
    return row, out
