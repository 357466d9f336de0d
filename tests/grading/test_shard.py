"""Sharding (lecture5.grading.shard): ``--shard K/N`` and ``--shard auto``, K and N from a Slurm job
array or a Kubernetes Indexed Job; first the pure functions, then through the command line."""

from __future__ import annotations

import argparse
import collections

import pytest

from lecture5.grading.cli import parse_args
from lecture5.grading.shard import parse_shard, shard_from_env, shard_of

# -- the pure functions ---------------------------------------------------------------

def test_shard_of_is_a_fixed_hash():
    # the same on every machine and in every release: shards of one class must not move
    assert [shard_of(s, 3) for s in ("alice", "bob", "carol", "dave")] == [3, 2, 3, 2]
    assert [shard_of(s, 2) for s in ("alice", "bob", "carol")] == [1, 2, 2]
    assert {shard_of(f"s{i}", 1) for i in range(50)} == {1}


def test_shard_of_spreads_a_class_over_every_shard():
    counts = collections.Counter(shard_of(f"student{i}", 4) for i in range(400))
    assert set(counts) == {1, 2, 3, 4} and min(counts.values()) > 60


@pytest.mark.parametrize("text, shard", [("1/1", (1, 1)), ("3/4", (3, 4)), ("auto", ("auto", None)),
                                         ("auto/5", ("auto", 5))])
def test_parse_shard(text, shard):
    assert parse_shard(text) == shard


@pytest.mark.parametrize("text, words", [("0/3", "between 1 and N"), ("4/3", "between 1 and N"),
                                         ("x", "K/N"), ("1/2/3", "K/N"), ("auto/0", "N must be"),
                                         ("auto/x", "N must be")])
def test_parse_shard_refuses(text, words):
    with pytest.raises(argparse.ArgumentTypeError, match=words):
        parse_shard(text)


def test_shard_from_env_reads_slurm_and_kubernetes_without_the_process_environment():
    slurm = {"SLURM_ARRAY_TASK_ID": "7", "SLURM_ARRAY_TASK_COUNT": "3", "SLURM_ARRAY_TASK_MIN": "3",
             "SLURM_ARRAY_TASK_STEP": "2"}
    assert shard_from_env(None, slurm) == (3, 3)
    assert shard_from_env(3, slurm) == (3, 3)
    # a one-task array: its only task is shard 1, whatever its id
    assert shard_from_env(None, {"SLURM_ARRAY_TASK_ID": "12", "SLURM_ARRAY_TASK_COUNT": "1"}) == (1, 1)
    assert shard_from_env(4, {"JOB_COMPLETION_INDEX": "0"}) == (1, 4)
    # Slurm wins when both are set (an array job on a cluster that also runs Kubernetes)
    assert shard_from_env(None, dict(slurm, JOB_COMPLETION_INDEX="0")) == (3, 3)


@pytest.mark.parametrize("n, env, words", [
    (None, {}, "neither SLURM_ARRAY_TASK_ID"),
    (None, {"SLURM_ARRAY_TASK_ID": "1"}, "SLURM_ARRAY_TASK_COUNT is not"),
    (None, {"SLURM_ARRAY_TASK_ID": "1", "SLURM_ARRAY_TASK_COUNT": "two"}, "'two' is not a whole number"),
    (None, {"SLURM_ARRAY_TASK_ID": "3", "SLURM_ARRAY_TASK_COUNT": "3", "SLURM_ARRAY_TASK_STEP": "2"},
     "is not one of 3 tasks"),
    (2, {"SLURM_ARRAY_TASK_ID": "0", "SLURM_ARRAY_TASK_COUNT": "3"}, "3 tasks, not 2"),
    (None, {"JOB_COMPLETION_INDEX": "1"}, "auto/N"),
    (2, {"JOB_COMPLETION_INDEX": "2"}, "between 0 and 1"),
    (2, {"JOB_COMPLETION_INDEX": "-1"}, "between 0 and 1"),
])
def test_shard_from_env_refuses(n, env, words):
    with pytest.raises(ValueError, match=words):
        shard_from_env(n, env)


# -- through the command line -----------------------------------------------------------

SCHEDULER_VARS = ("SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN",
                  "SLURM_ARRAY_TASK_STEP", "JOB_COMPLETION_INDEX")
DB = ["--db", "postgresql://grader@dbhost/lecture5"]


@pytest.fixture
def env(monkeypatch):
    for name in SCHEDULER_VARS:
        monkeypatch.delenv(name, raising=False)

    def set_env(**values):
        for name, value in values.items():
            monkeypatch.setenv(name, str(value))
    return set_env


def _shard(*shard):
    return parse_args(["subs", "--out", "out", *DB, "--shard", *shard]).shard


def _error(capsys, *shard):
    with pytest.raises(SystemExit) as exc:
        _shard(*shard)
    assert exc.value.code == 2
    return capsys.readouterr().err


@pytest.mark.parametrize("first", [0, 1, 7])
def test_slurm_array_tasks_are_shards_one_to_n_whatever_the_first_id(env, first):
    seen = []
    for task in range(first, first + 4):
        env(SLURM_ARRAY_TASK_ID=task, SLURM_ARRAY_TASK_COUNT=4, SLURM_ARRAY_TASK_MIN=first)
        seen.append(_shard("auto"))
    assert seen == [(1, 4), (2, 4), (3, 4), (4, 4)]


def test_slurm_array_with_a_step(env):
    shards = []
    for task in (0, 5, 10):
        env(SLURM_ARRAY_TASK_ID=task, SLURM_ARRAY_TASK_COUNT=3, SLURM_ARRAY_TASK_MIN=0, SLURM_ARRAY_TASK_STEP=5)
        shards.append(_shard("auto"))
    assert shards == [(1, 3), (2, 3), (3, 3)]


def test_every_student_is_graded_by_exactly_one_array_task(env):
    students = [f"student{i}" for i in range(40)]
    owners = {s: [] for s in students}
    for task in range(1, 6):
        env(SLURM_ARRAY_TASK_ID=task, SLURM_ARRAY_TASK_COUNT=5, SLURM_ARRAY_TASK_MIN=1)
        k, n = _shard("auto")
        for s in students:
            if shard_of(s, n) == k:
                owners[s].append(task)
    assert all(len(tasks) == 1 for tasks in owners.values())


def test_kubernetes_indexed_job_needs_n_on_the_command_line(env, capsys):
    env(JOB_COMPLETION_INDEX=0)
    assert _shard("auto/3") == (1, 3)
    env(JOB_COMPLETION_INDEX=2)
    assert _shard("auto/3") == (3, 3)
    err = _error(capsys, "auto")
    assert "JOB_COMPLETION_INDEX" in err and "auto/N" in err
    env(JOB_COMPLETION_INDEX=3)
    assert "between 0 and 2" in _error(capsys, "auto/3")


def test_neither_scheduler_is_a_clear_error(env, capsys):
    err = _error(capsys, "auto")
    assert "SLURM_ARRAY_TASK_ID" in err and "JOB_COMPLETION_INDEX" in err and "--shard K/N" in err


def test_disagreeing_or_broken_variables_are_refused(env, capsys):
    env(SLURM_ARRAY_TASK_ID=1, SLURM_ARRAY_TASK_COUNT=4, SLURM_ARRAY_TASK_MIN=0)
    assert "4 tasks, not 3" in _error(capsys, "auto/3")
    env(SLURM_ARRAY_TASK_ID="x")
    assert "'x' is not a whole number" in _error(capsys, "auto")
    env(SLURM_ARRAY_TASK_ID=9, SLURM_ARRAY_TASK_COUNT=4, SLURM_ARRAY_TASK_MIN=0)
    assert "is not one of 4 tasks" in _error(capsys, "auto")
    assert "N must be a whole number" in _error(capsys, "auto/zero")


def test_explicit_shards_and_the_db_rule_are_unchanged(env, capsys):
    env(SLURM_ARRAY_TASK_ID=2, SLURM_ARRAY_TASK_COUNT=4, SLURM_ARRAY_TASK_MIN=1)
    assert _shard("3/4") == (3, 4)  # an explicit K/N wins over the environment
    with pytest.raises(SystemExit):
        parse_args(["subs", "--out", "out", "--shard", "auto"])
    assert "--shard needs --db" in capsys.readouterr().err
