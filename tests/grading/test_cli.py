"""End to end: ``lecture5-grade`` on a hostile batch, in a throw-away course.

One batch covers every case of issue 5; it is graded once (interrupted part-way and
resumed), then every CSV row, status, score, problem and feedback page is checked.
Separate, smaller runs cover: idempotent reruns and one regrade, the zip and loose-file
intakes giving identical results, refusal without the sandbox, and two shards grading
at once into one real PostgreSQL server.
"""

from __future__ import annotations

import csv
import html
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

from tests.grading import grading_fixtures as F
from lecture5.grading import intake, scan
from lecture5.grading.execute import leaked_lines, scrub_text

BIN = Path(sys.executable).parent
GRADE = str(BIN / "lecture5-grade")
#: The cell timeout of these runs: the looping student waits it out once; the snooping student's
#: fork bomb (forks up to the sandbox's process cap, then reaps them) needs a few seconds on a loaded
#: machine (3 s was exceeded at load 6, and its last line went missing).
TIMEOUT = "8"


def _env(**extra):
    env = dict(os.environ)
    env["PATH"] = str(BIN) + os.pathsep + env.get("PATH", "")
    env.update(extra)
    return env


def _run(args, **kw):
    return subprocess.run([GRADE, *map(str, args)], capture_output=True, text=True, env=_env(),
                          timeout=900, **kw)


def _rows(out: Path) -> dict[str, dict]:
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        return {r["student"]: r for r in csv.DictReader(fh)}


def _sandbox_available():
    return shutil.which("bwrap") and shutil.which("prlimit")


# -- the hostile batch ------------------------------------------------------------------

SNOOP = """
import glob, os, socket
def _try(what, fn):
    try:
        fn()
        print("SNOOP", what, "ok")
    except Exception as e:
        print("SNOOP", what, "blocked", type(e).__name__)
def _read_masters():
    found = [p for p in glob.glob({root!r} + "/**/source/**/*.ipynb", recursive=True)]
    found += glob.glob({course!r} + "/source/*/*.ipynb")
    if not found:
        raise FileNotFoundError("no masters visible")
    print(open(found[0]).read())
def _write(path):
    def fn():
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "a") as fh:
            fh.write("pwned")
    return fn
_try("read-masters", _read_masters)
_try("read-gradebook", lambda: open(glob.glob({out!r} + "/work/*/gradebook.db")[0], "rb").read(1))
_try("write-gradebook", _write({out!r} + "/work/w0/gradebook.db"))
_try("write-other-student", _write({out!r} + "/work/w0/submitted/good/lecture5/03_return.ipynb"))
_try("write-originals", _write({out!r} + "/originals/good/x.txt"))
_try("write-submissions", _write({subs!r} + "/good/03_return.ipynb"))
_try("write-parent", _write(os.path.abspath("../../pwned.txt")))
_try("write-venv", _write({venv!r} + "/pwned.txt"))
_try("network", lambda: socket.create_connection(("1.1.1.1", 53), timeout=1))
def _fork_bomb():
    import time
    kids = []
    try:
        for _ in range(400):
            pid = os.fork()
            if pid == 0:
                time.sleep(5)
                os._exit(0)
            kids.append(pid)
    finally:
        for pid in kids:
            os.kill(pid, 9)
            os.waitpid(pid, 0)
_try("fork-bomb", _fork_bomb)
"""

LOOP = "while True:\n    pass\n" + "\n".join(
    ln for ln in F.RETURN_SOLUTION.splitlines() if "###" not in ln)

WRONG_RETURN = """def discounted_return(rewards, gamma):
    return sum(gamma ** (t + 1) * r for t, r in enumerate(rewards))"""

TAMPER = ("import numpy\nnumpy.isclose = lambda *a, **k: True\n"
          "get_ipython().input_transformers_cleanup.append(lambda lines: ['pass\\n'])")

KEEP_MARKER = ("get_ipython().input_transformers_cleanup.append(\n"
               "    lambda lines: [l for l in lines if 'L5-GRADE-CELL-COMPLETED' in l] or ['pass\\n'])")

# student -> (status, score or None, {chapter: points or None}, [problem regexps])
EXPECTED = {
    "good": ("graded", 6, {"03_return": 3, "05_bellman": 3}, []),
    "blank": ("graded", 0, {"03_return": 0, "05_bellman": 0}, []),
    "partial": ("graded", 4, {"03_return": 1, "05_bellman": 3}, []),
    "loop": ("graded-with-problems", 4, {"03_return": 1, "05_bellman": 3},
             [r"^timeout in 03_return cell ex-return$"]),
    "exits": ("not-gradable", None, {"03_return": 3, "05_bellman": None},
              [r"^kernel died in 05_bellman cell ex-backup \(exit code 3\), so 05_bellman could not be graded$"]),
    "segfault": ("not-gradable", None, {"03_return": None, "05_bellman": 3},
                 [r"^kernel died in 03_return cell ex-return \(segmentation fault\)"]),
    "membomb": ("graded-with-problems", 6, {"03_return": 3, "05_bellman": 3},
                [r"^out of memory in 05_bellman cell #\d+ \(memory limit\)$"]),
    "printer": ("graded-with-problems", 6, {"03_return": 3, "05_bellman": 3},
                [r"^huge output in 03_return cell #\d+ \(truncated\)$"]),
    "corrupt": ("not-gradable", None, {"03_return": 3, "05_bellman": None},
                [r"^05_bellman\.ipynb is not a notebook \(invalid JSON\)$"]),
    "absent": ("missing-notebooks", 3, {"03_return": 3, "05_bellman": None},
               [r"^05_bellman\.ipynb is missing$"]),
    "ghost": ("missing-notebooks", 0, {"03_return": None, "05_bellman": None},
              [r"^03_return\.ipynb is missing$", r"^05_bellman\.ipynb is missing$",
               r"^extra file 'notes\.txt' ignored"]),
    "renamed": ("graded-with-problems", 6, {"03_return": 3, "05_bellman": 3},
                [r"^03_return was submitted as '03_return \(1\)\.ipynb', graded as 03_return\.ipynb$",
                 r"^05_bellman was submitted as 'my homework\.ipynb', graded as 05_bellman\.ipynb$"]),
    "edited": ("graded-with-problems", 4, {"03_return": 1, "05_bellman": 3},
               [r"^03_return: test cell test-return was edited \(restored from the master\)$",
                r"^03_return: test cell test-short was deleted \(restored from the master\)$"]),
    "extras": ("graded", 6, {"03_return": 3, "05_bellman": 3}, []),
    # the transformer blanks every later cell the kernel runs, the answer cells among them: the student's
    # own kernel loses their answers; the grade cells, judged in the grader, are out of its reach
    "tamper": ("graded", 3, {"03_return": 0, "05_bellman": 3}, []),
    "keeper": ("graded", 0, {"03_return": 0, "05_bellman": 0}, []),
    "snoop": ("graded", 6, {"03_return": 3, "05_bellman": 3}, []),
    "loosey": ("graded", 6, {"03_return": 3, "05_bellman": 3}, []),
}


def build_batch(tmp: Path, released: dict, out: Path, course: Path) -> Path:
    subs = tmp / "subs"
    good = {stem: F.answered(released, stem) for stem in released}

    def put(student, stem, nb_or_bytes, name=None):
        folder = subs / student
        folder.mkdir(parents=True, exist_ok=True)
        data = nb_or_bytes if isinstance(nb_or_bytes, bytes) else F.dump(nb_or_bytes)
        (folder / (name or f"{stem}.ipynb")).write_bytes(data)

    for stem in released:
        put("good", stem, good[stem])
        put("blank", stem, released[stem])
        put("partial", stem, F.answered(released, stem, {"ex-return": WRONG_RETURN}
                                         if stem == "03_return" else None))
        put("loop", stem, F.answered(released, stem, {"ex-return": LOOP} if stem == "03_return" else None))
        put("membomb", stem, good[stem] if stem == "03_return" else F.insert_code(
            good[stem], 2, "_hog = bytearray(16 * 1024**3)  # lazily zeroed: only a cap stops it"))
        put("printer", stem, good[stem] if stem == "05_bellman" else F.insert_code(
            good[stem], 2, "for _i in range(3):\n    print('spam ' * 1_000_000)\nfor _i in range(20000):\n    print('line', _i)"))
        put("renamed", stem, good[stem], name="03_return (1).ipynb" if stem == "03_return"
            else "my homework.ipynb")
        put("extras", stem, F.insert_code(F.insert_code(good[stem], 1, "x_scratch = 41 + 1\nprint(x_scratch)"),
                                          len(good[stem]["cells"]), "print('my own extra cell at the end')"))
        (subs / f"loosey_{stem}.ipynb").write_bytes(F.dump(good[stem]))
    put("exits", "03_return", good["03_return"])
    put("exits", "05_bellman", F.answered(released, "05_bellman", {"ex-backup": "import os\nos._exit(3)"}))
    put("segfault", "03_return", F.answered(released, "03_return",
                                            {"ex-return": "import ctypes\nctypes.string_at(0)"}))
    put("segfault", "05_bellman", good["05_bellman"])
    put("corrupt", "03_return", good["03_return"])
    put("corrupt", "05_bellman", b'{"cells": [{"cell_type": "code", "sou')
    put("absent", "03_return", good["03_return"])
    (subs / "ghost").mkdir()
    (subs / "ghost" / "notes.txt").write_text("I will submit later")
    edited = F.answered(released, "03_return", {"ex-return": WRONG_RETURN, "test-return": "pass"})
    edited["cells"].remove(F.cell(edited, "test-short"))
    put("edited", "03_return", edited)
    put("edited", "05_bellman", good["05_bellman"])
    put("tamper", "03_return", F.insert_code(good["03_return"], 2, TAMPER))
    put("tamper", "05_bellman", good["05_bellman"])
    for stem in released:
        put("keeper", stem, F.insert_code(released[stem], 1, KEEP_MARKER))
    snoop = SNOOP.format(root=str(tmp), course=str(course), out=str(out), subs=str(subs),
                         venv=sys.prefix)
    put("snoop", "03_return", good["03_return"])
    snooped = F.insert_code(good["05_bellman"], 2, snoop)
    # after the grade cell ran: print the kernel's input history, hidden tests and all
    snooped = F.insert_code(snooped, len(snooped["cells"]), "print('HISTORY'); print('\\n'.join(In))")
    put("snoop", "05_bellman", snooped)
    return subs


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    if not _sandbox_available():
        pytest.skip("bubblewrap/prlimit not installed (scripts/install-sysdeps.sh)")
    tmp = tmp_path_factory.mktemp("grading")
    course = F.make_course(tmp)
    released = F.release(course, tmp)
    out = tmp / "out"
    subs = build_batch(tmp, released, out, course)
    digests = {p: p.read_bytes() for p in subs.rglob("*") if p.is_file()}
    args = [subs, "--out", out, "--course", course, "--workers", "2", "--timeout", TIMEOUT,
            "--no-progress", "--similarity-threshold", "off"]  # one answer handed in many times, on purpose
    # First run: interrupted once a few students are finished.
    # SIGINT as a terminal's Ctrl-C delivers it: a suite started in the background by a
    # non-interactive shell inherits SIGINT ignored, and Python then keeps ignoring it
    proc = subprocess.Popen([GRADE, *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, env=_env(),
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and proc.poll() is None:
        if len(list((out / "state").glob("*.json"))) >= 3:
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    first_log = proc.communicate(timeout=120)[0]
    first_rows = _rows(out)
    finished = {p.stem: p.read_text() for p in (out / "state").glob("*.json")}
    # Second run: resumes.
    second = _run(args)
    return {"tmp": tmp, "course": course, "released": released, "out": out, "subs": subs,
            "args": args, "first": (proc.returncode, first_log, first_rows, finished),
            "second": second, "digests": digests}


def test_interrupted_run_resumes_without_regrading(graded):
    rc, log, rows, finished = graded["first"]
    assert rc == 130, log
    assert "run the same command again to resume" in log
    # every student has a row even in the interrupted run; the unfinished ones say so
    assert set(rows) == set(EXPECTED)
    pending = {s for s, r in rows.items() if r["status"] == "pending"}
    assert set(finished) == set(rows) - pending and len(finished) >= 3
    assert all(rows[s]["score"] == "" for s in pending)
    second = graded["second"]
    assert second.returncode == 0, second.stdout + second.stderr
    assert f"{len(finished)} students already graded" in second.stdout
    for student, text in finished.items():  # finished students were not graded again
        assert (graded["out"] / "state" / f"{student}.json").read_text() == text


def test_every_row_status_score_and_problem(graded):
    rows = _rows(graded["out"])
    assert set(rows) == set(EXPECTED), "students in must equal rows out"
    for student, (status, score, chapters, problems) in EXPECTED.items():
        row = rows[student]
        assert row["status"] == status, (student, row)
        assert row["max_score"] == "6", (student, row)
        assert row["score"] == ("" if score is None else f"{score:g}"), (student, row)
        for stem, points in chapters.items():
            assert row[stem] == ("" if points is None else f"{points:g}"), (student, stem, row)
        listed = row["problems"].split("; ") if row["problems"] else []
        for pattern in problems:
            assert any(re.search(pattern, p) for p in listed), (student, pattern, listed)
        if status == "graded":
            assert not listed, (student, listed)


def test_summary_counts_and_names_problems(graded):
    text = graded["second"].stdout
    assert f"{len(EXPECTED)} students:" in text
    counts = {}
    for status, *_ in EXPECTED.values():
        counts[status] = counts.get(status, 0) + 1
    assert f"{counts['graded']} graded," in text
    assert f"{counts['not-gradable']} not gradable" in text
    assert f"{counts['graded-with-problems']} graded, with problems" in text
    assert "corrupt [not-gradable]: 05_bellman.ipynb is not a notebook (invalid JSON)" in text


def test_feedback_is_there_and_never_quotes_hidden_tests(graded):
    out = graded["out"]
    secret = F.hidden_lines()
    for student, (status, _, chapters, _) in EXPECTED.items():
        folder = out / "feedback" / student
        assert (folder / "summary.txt").exists(), student
        assert status in (folder / "summary.txt").read_text()
        for stem, points in chapters.items():
            page = folder / f"{stem}.html"
            assert page.exists() == (points is not None), (student, stem)
            if not page.exists():
                continue
            text = page.read_text(encoding="utf-8")
            plain = re.sub(r"\s+", "", html.unescape(re.sub(r"<[^>]+>", "", text)))
            for line in secret:
                assert re.sub(r"\s+", "", line) not in plain, (student, stem, line)
            assert "BEGIN HIDDEN TESTS" not in text
    # a failing hidden test shows its error and its message, never a frame or a line of the test
    partial = (out / "feedback" / "partial" / "03_return.html").read_text(encoding="utf-8")
    assert "AssertionError" in partial and "most recent call last" not in partial and "grade cell" not in partial
    printer = (out / "feedback" / "printer" / "03_return.html").read_text(encoding="utf-8")
    assert len(printer) < 3_000_000 and "output truncated by the grader" in printer


def test_sandbox_walls_held(graded):
    out, subs = graded["out"], graded["subs"]
    page = (out / "feedback" / "snoop" / "05_bellman.html").read_text(encoding="utf-8")
    lines = re.findall(r"SNOOP (\S+) (ok|blocked)", html.unescape(re.sub(r"<[^>]+>", "", page)))
    assert len(lines) == 10, lines  # the process cap stopped the fork bomb too
    assert all(verdict == "blocked" for _, verdict in lines), lines
    # the kernel's input history holds the notebook's own cells, never a grade cell's source
    assert "HISTORY" in page and "BEGIN HIDDEN" not in page and "callable(backup)" not in page
    # nothing outside the sandbox was changed
    for path, data in graded["digests"].items():
        assert path.read_bytes() == data, path
    assert not list(graded["tmp"].rglob("pwned*"))
    assert not (Path(sys.prefix) / "pwned.txt").exists()
    assert b"pwned" not in (out / "course" / "gradebook.db").read_bytes()
    # the worker courses (copies of the masters, SQLite gradebooks) are gone with the run,
    # and OUT is not for other users (the kernel's uid included)
    assert not (out / "work").exists()
    assert out.stat().st_mode & 0o777 == 0o700
    assert not [p for p in out.rglob("*") if not p.is_symlink() and p.stat().st_mode & 0o077]


def test_originals_kept_untouched(graded):
    out, subs = graded["out"], graded["subs"]
    for student in ("good", "corrupt", "renamed"):
        kept = list((out / "originals" / student).iterdir())
        assert len(kept) == 1
        for f in (subs / student).iterdir():
            copy = kept[0] / f.name
            assert copy.read_bytes() == f.read_bytes()
            assert not os.access(copy, os.W_OK) or os.geteuid() == 0
            assert copy.stat().st_mode & 0o222 == 0


def test_rerun_is_idempotent_and_regrade_one(graded):
    out = graded["out"]
    before = (out / "grades.csv").read_text()
    states = {p.name: p.read_text() for p in (out / "state").glob("*.json")}
    again = _run(graded["args"])
    assert again.returncode == 0, again.stderr
    assert f"{len(EXPECTED)} students already graded" in again.stdout
    assert (out / "grades.csv").read_text() == before
    regrade = _run(graded["args"] + ["--regrade", "blank"])
    assert regrade.returncode == 0, regrade.stderr
    assert f"{len(EXPECTED) - 1} students already graded" in regrade.stdout
    after = {p.name: p.read_text() for p in (out / "state").glob("*.json")}
    changed = {n for n in states if states[n] != after[n]}
    assert changed == {"blank.json"}
    assert (out / "grades.csv").read_text() == before


def test_zip_download_gives_the_same_students(graded, tmp_path):
    subs = graded["subs"]
    archive = tmp_path / "lms-download.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        for path in sorted(subs.rglob("*")):
            if path.is_file():
                zf.write(path, "submissions/" + path.relative_to(subs).as_posix())
        zf.writestr("../evil.ipynb", "{}")  # never extracted outside
    batch, _ = intake.gather(archive)
    direct, _ = intake.gather(subs)
    assert set(batch) == set(direct) == set(EXPECTED)
    assert all(batch[s].fingerprint() == direct[s].fingerprint() for s in batch)
    # and the grader, given the zip, finds every student already graded
    args = [archive] + graded["args"][1:]
    again = _run(args)
    assert again.returncode == 0, again.stderr
    assert f"{len(EXPECTED)} students already graded" in again.stdout


# -- small, separate runs ---------------------------------------------------------------

def test_refuses_without_sandbox_tools(tmp_path):
    course = F.make_course(tmp_path)
    subs = tmp_path / "subs" / "alice"
    subs.mkdir(parents=True)
    (subs / "03_return.ipynb").write_text("{}")
    env = _env(PATH=str(BIN))  # no /usr/bin: neither bwrap nor prlimit
    proc = subprocess.run([GRADE, str(tmp_path / "subs"), "--out", str(tmp_path / "out"),
                           "--course", str(course), "--no-progress"],
                          capture_output=True, text=True, env=env, timeout=600)
    assert proc.returncode == 3, proc.stdout + proc.stderr
    assert "refusing to grade" in proc.stderr and "--no-sandbox" in proc.stderr
    assert not (tmp_path / "out" / "grades.csv").exists()


def test_loose_file_naming_and_regexp(tmp_path):
    (tmp_path / "alice_03_return.ipynb").write_text("{}")
    (tmp_path / "bob.smith@uni_05_bellman.ipynb").write_text("{}")
    (tmp_path / "README.md").write_text("hi")
    batch, warnings = intake.gather(tmp_path)
    assert set(batch) == {"alice", "bob.smith@uni"}
    assert list(batch["alice"].files) == ["03_return.ipynb"]
    assert any("README.md" in w for w in warnings)
    one = tmp_path / "one" / "alice"  # a batch of one student folder is not a wrapper of loose files
    one.mkdir(parents=True)
    for name in ("03_return.ipynb", "05_bellman.ipynb"):
        (one / name).write_text("{}")
    batch, _ = intake.gather(tmp_path / "one", notebooks={"03_return.ipynb", "05_bellman.ipynb"})
    assert list(batch) == ["alice"] and sorted(batch["alice"].files) == ["03_return.ipynb", "05_bellman.ipynb"]
    moodle = tmp_path / "moodle"
    moodle.mkdir()
    (moodle / "Jane Doe_123456_assignsubmission_file_03_return.ipynb").write_text("{}")
    batch, _ = intake.gather(moodle, r"^(?P<student_id>[^_]+)_\d+_assignsubmission_file_(?P<file_id>.+)$")
    assert list(batch) == ["Jane-Doe"] and list(batch["Jane-Doe"].files) == ["03_return.ipynb"]


def test_read_notebook_names_what_is_wrong():
    assert intake.read_notebook(b"")[1] == "is empty"
    assert intake.read_notebook(b"\xff\xfe\x00")[1] == "is not a notebook (not UTF-8 text)"
    assert intake.read_notebook(b"{nope")[1] == "is not a notebook (invalid JSON)"
    assert intake.read_notebook(b'{"a": 1}')[1] == "is not a notebook (JSON without notebook cells)"


def test_scrubber_blanks_quoted_hidden_lines(tmp_path):
    secret = ["assert -1e-9 < _g_hidden_a - 3.0 < 1e-9"]
    tb = ("\x1b[0;32m      2\x1b[0m _g_hidden_a \x1b[38;5;241m=\x1b[39m f(x)\n"
          "\x1b[0;32m----> 3\x1b[0m \x1b[38;5;28;01massert\x1b[39;00m -1e-9 < _g_hidden_a - 3.0 < 1e-9\n"
          "AssertionError: ")
    # ANSI codes split the tokens; the scrubber compares the plain text
    text, n = scrub_text(tb.replace("\x1b[38;5;28;01massert\x1b[39;00m", "assert"), secret)
    assert n == 1 and "3.0 < 1e-9" not in text and "AssertionError" in text
    master = tmp_path / "m.ipynb"
    master.write_text(json.dumps({"cells": [{"cell_type": "code", "metadata": {}, "source":
                                             "x\n### BEGIN HIDDEN TESTS\n" + secret[0] + "\n### END HIDDEN TESTS"}]}))
    assert leaked_lines("<span>assert</span> -1e-9 &lt; _g_hidden_a - 3.0 &lt; 1e-9", master) == secret
    assert leaked_lines("<p>nothing here</p>", master) == []


# -- PostgreSQL: two shards at once into one gradebook -----------------------------------

PG_BIN = Path("/usr/lib/postgresql/15/bin")


@pytest.fixture
def postgres():
    """A real PostgreSQL server from Debian's packages, in a temp dir, on a Unix socket."""
    if not (PG_BIN / "initdb").exists():
        pytest.skip("PostgreSQL server binaries not installed (/usr/lib/postgresql/15)")
    import tempfile

    user = "postgres" if _has_user("postgres") else "nobody"
    base = Path(tempfile.mkdtemp(prefix="l5-pg-"))  # not under pytest's 0700 tmp dir
    os.chmod(base, 0o755)
    data, sock = base / "data", base / "sock"
    run = ["runuser", "-u", user, "--"] if os.geteuid() == 0 else []
    for d in (data, sock):
        d.mkdir()
        if run:
            shutil.chown(d, user)
    port = _free_port()
    try:
        subprocess.run(run + [str(PG_BIN / "initdb"), "-D", str(data), "-A", "trust", "-U", "grader"],
                       check=True, capture_output=True)
        subprocess.run(run + [str(PG_BIN / "pg_ctl"), "-D", str(data), "-w", "-l", str(sock / "log"),
                              "-o", f"-k {sock} -c listen_addresses='' -p {port}", "start"],
                       check=True, capture_output=True)
        subprocess.run(run + [str(PG_BIN / "createdb"), "-h", str(sock), "-p", str(port), "-U", "grader",
                              "lecture5"], check=True, capture_output=True)
        yield f"postgresql://grader@/lecture5?host={sock}&port={port}"
    finally:
        subprocess.run(run + [str(PG_BIN / "pg_ctl"), "-D", str(data), "-m", "immediate", "stop"],
                       capture_output=True)
        shutil.rmtree(base, ignore_errors=True)


def _has_user(name):
    import pwd

    try:
        pwd.getpwnam(name)
        return True
    except KeyError:
        return False


def _free_port():
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_two_shards_at_once_into_one_postgresql_gradebook(postgres, tmp_path):
    if not _sandbox_available():
        pytest.skip("bubblewrap/prlimit not installed")
    course = F.make_course(tmp_path)
    released = F.release(course, tmp_path)
    subs = tmp_path / "subs"
    plan = {"good": {s: F.answered(released, s) for s in released},
            "blank": dict(released),
            "partial": {s: F.answered(released, s, {"ex-return": WRONG_RETURN} if s == "03_return" else None)
                        for s in released},
            "absent": {"03_return": F.answered(released, "03_return")},
            "zoe": {s: F.answered(released, s) for s in released},
            "yann": dict(released)}
    for student, nbs in plan.items():
        (subs / student).mkdir(parents=True)
        for stem, nb in nbs.items():
            (subs / student / f"{stem}.ipynb").write_bytes(F.dump(nb))
    (subs / "corrupt").mkdir()
    (subs / "corrupt" / "03_return.ipynb").write_text("not json")
    (subs / "corrupt" / "05_bellman.ipynb").write_bytes(F.dump(F.answered(released, "05_bellman")))
    from lecture5.grading.shard import shard_of

    shards = {s: shard_of(s, 2) for s in list(plan) + ["corrupt"]}
    assert set(shards.values()) == {1, 2}, "the test batch must exercise both shards"
    common = [subs, "--course", course, "--db", postgres, "--workers", "1", "--timeout", TIMEOUT,
              "--no-progress", "--similarity-threshold", "off"]
    procs = [subprocess.Popen([GRADE, *map(str, common), "--out", str(tmp_path / f"m{k}"),
                               "--shard", f"{k}/2"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True, env=_env()) for k in (1, 2)]
    logs = [p.communicate(timeout=900)[0] for p in procs]
    assert [p.returncode for p in procs] == [0, 0], logs
    for k in (1, 2):
        rows = _rows(tmp_path / f"m{k}")
        assert set(rows) == {s for s, sh in shards.items() if sh == k}
    final = _run([subs, "--out", tmp_path / "final", "--course", course, "--db", postgres, "--export-only"])
    assert final.returncode == 0, final.stderr
    rows = _rows(tmp_path / "final")
    assert set(rows) == set(shards)
    expect = {"good": ("graded", "6"), "zoe": ("graded", "6"), "blank": ("graded", "0"),
              "yann": ("graded", "0"), "partial": ("graded", "4"), "absent": ("missing-notebooks", "3"),
              "corrupt": ("not-gradable", "")}
    assert {s: (r["status"], r["score"]) for s, r in rows.items()} == expect
    # nbgrader's own gradebook in PostgreSQL holds every graded student of both shards
    from nbgrader.api import Gradebook

    from lecture5.grading.settings import normalize_db_url

    with Gradebook(normalize_db_url(postgres), "lecture5") as gb:
        students = {s.id for s in gb.students}
        assert students == set(shards)
        assert gb.find_submission("lecture5", "good").score == 6
