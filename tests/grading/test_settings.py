"""The grading settings (lecture5.grading.settings): one default each, a stable hash, pickled to workers."""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import multiprocessing as mp
import pickle
from pathlib import Path

import pytest

from lecture5.grading import settings as S
from lecture5.grading.cli import parse_args
from lecture5.grading.settings import GradingSettings, format_size, normalize_db_url, parse_size

OUT = Path("/srv/out")


def _from(argv):
    return GradingSettings.from_args(parse_args(["subs", "--out", str(OUT), *argv]), OUT, "/venv/bin")


def test_the_command_line_defaults_are_the_dataclass_defaults():
    assert _from([]) == GradingSettings(out=OUT, bin_dir="/venv/bin")
    default = GradingSettings()
    assert (default.timeout, default.notebook_budget, default.max_output_bytes, default.memory_bytes,
            default.nproc, default.sandbox) == (None, 300, 2 * 1024**2, 2 * 1024**3, 128, True)


def test_every_option_reaches_its_field():
    s = _from(["--timeout", "7", "--notebook-budget", "60", "--max-output", "1k", "--memory", "512M",
               "--nproc", "16", "--no-sandbox"])
    assert s == GradingSettings(timeout=7, notebook_budget=60, max_output_bytes=1024,
                                memory_bytes=512 * 1024**2, nproc=16, sandbox=False, out=OUT, bin_dir="/venv/bin")
    assert s.kernel_data_dir == OUT / "kernels" and s.feedback_dir == OUT / "feedback" and s.log_dir == OUT / "logs"


def test_the_help_names_the_defaults(capsys):
    with pytest.raises(SystemExit):
        parse_args(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "default 2G" in text and "default 2M" in text and "default 300" in text and "default 128" in text


def test_settings_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        GradingSettings().nproc = 1


def _old_settings_hash(mhash, timeout, budget, max_output, sandbox, memory, nproc):
    """cli._settings_hash as it was before GradingSettings (the list OUT/state fingerprints hold)."""
    return hashlib.sha256(json.dumps(["1", mhash, timeout, budget, max_output, sandbox, memory, nproc],
                                     sort_keys=True).encode()).hexdigest()


def test_the_grading_hash_is_the_one_the_grader_always_wrote():
    assert GradingSettings().grading_hash("m" * 64) == \
        _old_settings_hash("m" * 64, None, 300, 2 * 1024**2, True, 2 * 1024**3, 128)
    s = _from(["--timeout", "5", "--memory", "1G", "--no-sandbox"])
    assert s.grading_hash("abc") == _old_settings_hash("abc", 5, 300, 2 * 1024**2, False, 1024**3, 128)


@pytest.mark.parametrize("change", [dict(timeout=5), dict(notebook_budget=10), dict(max_output_bytes=1),
                                    dict(memory_bytes=1024**3), dict(nproc=64), dict(sandbox=False)])
def test_every_setting_that_grades_changes_the_hash(change):
    base = GradingSettings(out=OUT)
    assert dataclasses.replace(base, **change).grading_hash("m") != base.grading_hash("m")


def test_folders_and_the_masters_hash():
    base = GradingSettings(out=OUT, bin_dir="/a")
    assert dataclasses.replace(base, out=Path("/elsewhere"), bin_dir="/b").grading_hash("m") == base.grading_hash("m")
    assert base.grading_hash("m") != base.grading_hash("n")
    assert S.GRADER_VERSION == "1"  # a new version grades everyone again: change it on purpose only


def _hash_in_child(settings: GradingSettings, conn) -> None:
    conn.send((settings, settings.grading_hash("m")))


def test_settings_survive_pickling_into_a_spawned_worker():
    s = GradingSettings(timeout=9, out=OUT, bin_dir="/venv/bin")
    assert pickle.loads(pickle.dumps(s)) == s
    ctx = mp.get_context("spawn")  # as lecture5.grading.batch starts its workers
    parent, child = ctx.Pipe()
    p = ctx.Process(target=_hash_in_child, args=(s, child))
    p.start()
    try:
        back, digest = parent.recv()
    finally:
        p.join(timeout=60)
    assert back == s and digest == s.grading_hash("m")


@pytest.mark.parametrize("text, size", [("2G", 2 * 1024**3), ("2GiB", 2 * 1024**3), ("512m", 512 * 1024**2),
                                        ("1.5k", 1536), ("4096", 4096), (" 2M ", 2 * 1024**2)])
def test_parse_size(text, size):
    assert parse_size(text) == size


def test_parse_size_refuses_what_is_no_size():
    with pytest.raises(argparse.ArgumentTypeError, match="2G"):
        parse_size("lots")


@pytest.mark.parametrize("n", [2 * 1024**3, 2 * 1024**2, 3 * 1024, 1000, 1536])
def test_format_size_reads_back(n):
    assert parse_size(format_size(n)) == n
    assert format_size(2 * 1024**3) == "2G" and format_size(1536) == "1536"


def test_normalize_db_url_picks_the_installed_driver(monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(S.importlib.util, "find_spec",
                        lambda name: None if name == "psycopg" else (object() if name == "psycopg2" else real(name)))
    assert normalize_db_url("postgresql://u@h/db") == "postgresql+psycopg2://u@h/db"
    assert normalize_db_url("postgres://u@h/db") == "postgresql+psycopg2://u@h/db"
    assert normalize_db_url("sqlite:///x.db") == "sqlite:///x.db"
    monkeypatch.setattr(S.importlib.util, "find_spec", lambda name: object())  # psycopg 3 is there
    assert normalize_db_url("postgresql://u@h/db") == "postgresql://u@h/db"
