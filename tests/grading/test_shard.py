"""``--shard auto``: K and N from a Slurm job array or a Kubernetes Indexed Job."""

from __future__ import annotations

import pytest

from lecture5.grading.cli import parse_args
from lecture5.grading.shard import shard_of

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
