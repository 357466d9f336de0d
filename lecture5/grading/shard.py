"""Sharding: several machines grade one class, each its share of the students.

``--shard K/N`` grades the students :func:`shard_of` puts in share K; ``--shard auto``
reads K and N from the scheduler (:func:`shard_from_env`: a Slurm job array, a
Kubernetes Indexed Job). The shards share one gradebook (``--db``, PostgreSQL).
"""

from __future__ import annotations

import argparse
import hashlib
import os

__all__ = ["parse_shard", "shard_from_env", "shard_of"]


def parse_shard(text: str):
    """``K/N`` → ``(K, N)``; ``auto`` / ``auto/N`` → ``("auto", N or None)`` (see :func:`shard_from_env`).

    The ``type=`` of ``--shard``: a wrong value raises :class:`argparse.ArgumentTypeError`.

    Examples
    --------
    >>> parse_shard("2/3"), parse_shard("auto"), parse_shard("auto/4")
    ((2, 3), ('auto', None), ('auto', 4))
    """
    if text == "auto" or text.startswith("auto/"):
        n = text[5:]
        if n and not (n.isdigit() and int(n) >= 1):
            raise argparse.ArgumentTypeError(f"--shard {text}: N must be a whole number of shards, 1 or more")
        return ("auto", int(n) if n else None)
    try:
        k, n = (int(x) for x in text.split("/"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--shard wants K/N (for example 1/3), auto or auto/N, not {text!r}")
    if not 1 <= k <= n:
        raise argparse.ArgumentTypeError(f"--shard {text}: K must be between 1 and N")
    return k, n


def _number(env, name: str, default=None) -> int:
    value = env.get(name, default)
    try:
        return int(value)
    except (TypeError, ValueError):
        raise ValueError(f"--shard auto: {name}={value!r} is not a whole number") from None


def _slurm(n: int | None, env) -> tuple[int, int]:
    if env.get("SLURM_ARRAY_TASK_COUNT") in (None, ""):
        raise ValueError("--shard auto: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is "
                         "not; run inside an sbatch --array job, or give --shard K/N")
    task, count = _number(env, "SLURM_ARRAY_TASK_ID"), _number(env, "SLURM_ARRAY_TASK_COUNT")
    first = _number(env, "SLURM_ARRAY_TASK_MIN", task if count == 1 else 0)
    step = _number(env, "SLURM_ARRAY_TASK_STEP", 1)
    offset, rest = divmod(task - first, step or 1)
    k = offset + 1
    if rest or not 1 <= k <= count:
        raise ValueError(f"--shard auto: Slurm task {task} is not one of {count} tasks from "
                         f"{first} in steps of {step}; give --shard K/N")
    if n is not None and n != count:
        raise ValueError(f"--shard auto/{n}: the Slurm array has {count} tasks, not {n}")
    return k, count


def _kubernetes(n: int | None, env) -> tuple[int, int]:
    index = _number(env, "JOB_COMPLETION_INDEX")
    if n is None:
        raise ValueError("--shard auto: JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job) but "
                         "it does not say how many shards there are: give --shard auto/N with the "
                         "Job's completions as N")
    if not 0 <= index < n:
        raise ValueError(f"--shard auto/{n}: JOB_COMPLETION_INDEX={index} must be between 0 and {n - 1}")
    return index + 1, n


def shard_from_env(n: int | None, env=None) -> tuple[int, int]:
    """``(K, N)`` of ``--shard auto`` from the scheduler's environment; ``ValueError`` if it says none.

    * a Slurm job array: ``SLURM_ARRAY_TASK_ID`` and ``SLURM_ARRAY_TASK_COUNT`` (with
      ``SLURM_ARRAY_TASK_MIN`` and ``_STEP``, so ``--array=0-3`` and ``--array=1-4`` both give
      shards 1..4); an N given as ``auto/N`` must agree;
    * a Kubernetes Indexed Job: ``JOB_COMPLETION_INDEX`` (0-based) with N from ``auto/N``
      (the Job's ``completions``).

    Examples
    --------
    >>> shard_from_env(None, {"SLURM_ARRAY_TASK_ID": "0", "SLURM_ARRAY_TASK_COUNT": "4",
    ...                       "SLURM_ARRAY_TASK_MIN": "0"})
    (1, 4)
    >>> shard_from_env(3, {"JOB_COMPLETION_INDEX": "2"})
    (3, 3)
    """
    env = os.environ if env is None else env
    if env.get("SLURM_ARRAY_TASK_ID") not in (None, ""):
        return _slurm(n, env)
    if env.get("JOB_COMPLETION_INDEX") not in (None, ""):
        return _kubernetes(n, env)
    raise ValueError("--shard auto: neither SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT (a Slurm "
                     "job array) nor JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set; "
                     "give --shard K/N")


def shard_of(student: str, n: int) -> int:
    """The shard (1..n) a student belongs to: a stable hash, the same on every machine.

    Examples
    --------
    >>> [shard_of(s, 2) for s in ("alice", "bob", "carol")]
    [1, 2, 2]
    >>> shard_of("alice", 1)
    1
    """
    return int(hashlib.sha256(student.encode()).hexdigest(), 16) % n + 1
