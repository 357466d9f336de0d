"""A student's whole path: chapters solved to different degrees, ``l5.handin()``, the
progress table, the zip; then ``lecture5-grade`` on the zips (in a folder and inside an LMS
zip), then the Canvas and Moodle import files. Every count and cell is checked, against
values derived from the masters (their points), never typed in.
"""

from __future__ import annotations

import copy
import csv
import io
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import lecture5 as l5
from lecture5 import course, notebook
from lecture5.grading import intake
from lecture5.student import check_progress, manifest
from lecture5.student.table import NOT_TRIED, NOT_YET, PASSED

GRADE = str(Path(sys.executable).parent / "lecture5-grade")
CHAPTERS = manifest.chapters()
FILES = [c["file"] for c in CHAPTERS]
pytestmark = [
    pytest.mark.skipif(len(FILES) < 10, reason="the course's ten chapters are not all there"),
    pytest.mark.skipif(not (shutil.which("bwrap") and shutil.which("prlimit")), reason="no sandbox tools"),
]

ANA, BEN = "ana.silva@uni.example", "20240017"
# how Ana left each chapter: every answer solved / garbage / blank, or per exercise
PLAN = {0: "solve", 1: "blank", 2: "garbage", 3: ["solve", "garbage", "solve", "blank"], 4: "solve",
        5: "solve", 6: "solve", 7: "solve", 8: "missing", 9: "blank"}
RENAMED = {4: "{stem} (1).ipynb"}  # chapter 4 saved under JupyterLab's "copy" name
STATE = {"solve": PASSED, "garbage": NOT_YET, "blank": NOT_TRIED}


def _master(name):
    return notebook.load(course.SOURCE / name)


def _groups(nb):
    """The exercises of ``nb``: per grade cell, (answer cells above it, the grade cell)."""
    out, answers = [], []
    for cell in notebook.cells(nb):
        if cell.role == notebook.ANSWER:
            answers.append(cell)
        elif cell.role == notebook.GRADE:
            out.append((answers, cell))
            answers = []
    return out


def _answer(cell: notebook.Cell, master: dict, how: str) -> str:
    if how == "solve":  # the master's answer, as a student would type it (no markers)
        src = notebook.find(master, cell.grade_id).source
        return "\n".join(ln for ln in src.splitlines() if "### " not in ln)
    if how == "blank":
        return cell.source
    lines = cell.source.splitlines()  # garbage: an answer that runs, and is wrong
    first = re.match(r"(\w+)\s*=\s*None", lines[0])
    return "\n".join(
        (ln[:len(ln) - len(ln.lstrip())] + ("return None" if ln.startswith(" ") or not first
                                            else f"{first[1]} = -987.654"))
        if ln.strip() == "raise NotImplementedError()" else ln for ln in lines)


def _student_notebook(i: int, how):
    name = FILES[i]
    nb = copy.deepcopy(notebook.load(course.NOTEBOOKS / name))
    master = _master(name)
    groups = _groups(nb)
    plan = how if isinstance(how, list) else [how] * len(groups)
    plan = (list(plan) + ["blank"] * len(groups))[:len(groups)]   # exercises the plan does not name: blank
    for (answers, _), h in zip(groups, plan):
        for cell in answers:
            cell.raw["source"] = _answer(cell, master, h)
    return nb, plan


def _expected_points(i: int, plan) -> float:
    return sum(grade.points for (_, grade), h in zip(_groups(_master(FILES[i])), plan) if h == "solve")


@pytest.fixture(scope="module")
def path(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("handin")
    ana, ben = tmp / "ana", tmp / "ben"
    ana.mkdir()
    ben.mkdir()
    plans = {}
    for i, name in enumerate(FILES):
        how = PLAN.get(i, "blank")
        if how == "missing":
            continue
        nb, plans[i] = _student_notebook(i, how)
        target = RENAMED[i].format(stem=Path(name).stem) if i in RENAMED else name
        notebook.write(nb, ana / target)
    for name in FILES[:2]:  # Ben saved only the first two chapters, untouched
        shutil.copy(course.NOTEBOOKS / name, ben / name)
    env_before = dict(os.environ)
    out = io.StringIO()
    from contextlib import redirect_stdout
    with redirect_stdout(out):
        ana_zip = l5.handin(ana, name=ANA, progress_bar=False)
    ana_text = out.getvalue()
    with redirect_stdout(io.StringIO()):
        ben_zip = l5.handin(ben, name=BEN, progress_bar=False)
    assert dict(os.environ) == env_before
    return {"tmp": tmp, "ana": ana, "ben": ben, "plans": plans, "ana_zip": ana_zip, "ben_zip": ben_zip,
            "ana_text": ana_text}


def test_progress_table_says_what_each_exercise_is(path):
    text = path["ana_text"]
    progress = check_progress(path["ana"], progress_bar=False)
    want = {PASSED: 0, NOT_YET: 0, NOT_TRIED: 0}
    for i, plan in path["plans"].items():
        ch = progress.chapters[i]
        assert [e.state for e in ch.exercises] == [STATE[h] for h in plan], ch.file
        for h in plan:
            want[STATE[h]] += 1
        assert ch.path is not None and ch.saved == pytest.approx(ch.path.stat().st_mtime)
    assert {s: progress.count(s) for s in want} == want
    assert f"{want[PASSED]} passed, {want[NOT_YET]} not yet, {want[NOT_TRIED]} not tried" in text
    assert f"{len(path['plans'])} of {len(FILES)} chapters" in text
    missing = [FILES[i] for i, h in PLAN.items() if h == "missing"]
    for name in missing:
        assert f"{name}   MISSING" in text and f"warning: {name} is missing" in text
    renamed = RENAMED[4].format(stem=Path(FILES[4]).stem)
    assert f"[saved as '{renamed}']" in text and f"rename it to {FILES[4]}" in text
    assert "Save every notebook first" in text
    for m in course.masters():  # nothing of a hidden test or a solution is shown
        assert not [ln for ln in notebook.secret_lines(m) if ln in text]


def test_the_zip_holds_the_saved_files_byte_for_byte(path):
    ana, z = path["ana"], path["ana_zip"]
    assert z == ana / f"lecture5-handin-{ANA}.zip"
    with zipfile.ZipFile(z) as zf:
        names = sorted(n for n in zf.namelist() if n != "lecture5-login.txt")
        assert names == sorted(p.name for p in ana.glob("*.ipynb"))
        assert "lecture5-login.txt" in zf.namelist()   # the login the notebooks were worked under
        assert all(zf.read(n) == (ana / n).read_bytes() for n in names)


def test_intake_reads_the_zips_as_the_students_losing_nothing(path, tmp_path):
    folder = tmp_path / "zips"
    folder.mkdir()
    for z in (path["ana_zip"], path["ben_zip"]):
        shutil.copy(z, folder / z.name)
    direct = {ANA: intake.gather(path["ana"])[0], BEN: intake.gather(path["ben"])[0]}
    batch, warnings = intake.gather(folder)
    assert set(batch) == {ANA, BEN} and warnings == []
    for student, sub in batch.items():
        originals = {p.name: p.read_bytes() for p in path[student == ANA and "ana" or "ben"].glob("*.ipynb")}
        with zipfile.ZipFile(path[student == ANA and "ana_zip" or "ben_zip"]) as zf:   # and the login it carries
            originals["lecture5-login.txt"] = zf.read("lecture5-login.txt")
        assert sub.files == originals
    lms_zip = tmp_path / "canvas-download.zip"  # Canvas prefixes each upload: <name>_<ids>_<file>
    with zipfile.ZipFile(lms_zip, "w") as zf:
        zf.write(path["ana_zip"], f"submissions/silvaana_4411_90210_{path['ana_zip'].name}")
        zf.write(path["ben_zip"], f"submissions/ferreiraben_4412_90211_{path['ben_zip'].name}")
    lms_batch, _ = intake.gather(lms_zip)
    assert {s: b.fingerprint() for s, b in lms_batch.items()} == {
        "silvaana": batch[ANA].fingerprint(), "ferreiraben": batch[BEN].fingerprint()}


CANVAS = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "Lecture 5: MDPs (5501)", "Final Score"]
MOODLE = ["First name", "Last name", "ID number", "Institution", "Department", "Email address",
          "Assignment: Lecture 5 (Real)", "Last downloaded from this course"]


def _write_csv(path, header, rows):
    with open(path, "w", encoding="utf-8-sig", newline="") as fh:
        csv.writer(fh).writerow(header)
        csv.writer(fh).writerows(rows)


def _read_csv(path):
    with open(path, encoding="utf-8-sig", newline="") as fh:
        return list(csv.reader(fh))


def test_grade_the_zips_then_canvas_and_moodle(path, tmp_path):
    subs = tmp_path / "subs"
    subs.mkdir()
    for z in (path["ana_zip"], path["ben_zip"]):
        shutil.copy(z, subs / z.name)
    max_score = sum(c.points for m in course.masters() for c in notebook.cells(notebook.load(m))
                    if c.role == notebook.GRADE)
    canvas = tmp_path / "canvas_export.csv"
    _write_csv(canvas, CANVAS, [
        ["    Points Possible", "", "", "", "", f"{max_score:g}", "(read only)"],
        ["Silva, Ana", "77", "S77", ANA, "Robotics, Sec. 1", "", "81.5"],
        ["Silva, Ana", "78", "S78", "ana.silva2@uni.example", "Robotics, Sec. 2", "", "64"],
        ['Ønes, Bård "Bo"', "79", "S79", "bo.ones@uni.example", "Robotics, Sec. 1", "", "70"],
    ])
    moodle = tmp_path / "moodle_export.csv"
    _write_csv(moodle, MOODLE, [
        ["Ana", "Silva", "20240016", "Uni, Lisboa", "Robotics", ANA, "-", "1718000000"],
        ["Ben", "Ferreira", BEN, "Uni, Porto", "Robotics", "ben.f@uni.example", "-", "1718000000"],
        ["Chloé", "D'Arcy, Jr.", "20240018", "Uni", "Robotics", "chloe@uni.example", "-", "1718000000"],
    ])
    out = tmp_path / "out"
    base = [GRADE, str(subs), "--out", str(out), "--no-progress", "--workers", "1"]
    proc = subprocess.run(base + ["--lms", "canvas", "--roster", str(canvas)],
                          capture_output=True, text=True, timeout=1200)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    with open(out / "grades.csv", encoding="utf-8", newline="") as fh:
        rows = {r["student"]: r for r in csv.DictReader(fh)}
    assert set(rows) == {ANA, BEN}
    ana, ben = rows[ANA], rows[BEN]
    stems = [Path(f).stem for f in FILES]
    expected = {}
    for i, stem in enumerate(stems):
        if i in path["plans"]:
            expected[stem] = _expected_points(i, path["plans"][i])
    for stem in stems:
        want = expected.get(stem)
        assert ana[stem] == ("" if want is None else f"{want:g}"), stem
    assert float(ana["score"]) == pytest.approx(sum(expected.values()))
    assert float(ana["max_score"]) == pytest.approx(max_score)
    assert ana["status"] == "missing-notebooks"
    renamed = RENAMED[4].format(stem=stems[4])
    assert f"{stems[4]} was submitted as '{renamed}'" in ana["problems"]
    for i, stem in enumerate(stems):
        assert ben[stem] == ("0" if i < 2 else ""), stem
    assert ben["status"] == "missing-notebooks" and ben["score"] == "0"
    # Canvas: the roster, Ana's score in the Lecture 5 column, everyone else listed
    out_rows = _read_csv(out / "lms-canvas.csv")
    assert out_rows[0] == CANVAS and len(out_rows) == 5
    assert [r[5] for r in out_rows[1:]] == [f"{max_score:g}", ana["score"], "", ""]
    assert [r[6] for r in out_rows[1:]] == ["(read only)", "81.5", "64", "70"]
    listed = (out / "lms-canvas.txt").read_text(encoding="utf-8")
    assert "1 scores" in listed and "2 missing" in listed and "1 unmatched" in listed
    assert "ana.silva2@uni.example" in listed and 'Ønes, Bård "Bo"' in listed and BEN in listed
    # Moodle, from the same records (--export-only grades nothing): matched by email and by ID number
    proc = subprocess.run(base + ["--export-only", "--lms", "moodle", "--roster", str(moodle)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert _read_csv(out / "grades.csv")[1:] == [list(r.values()) for r in rows.values()]
    out_rows = _read_csv(out / "lms-moodle.csv")
    assert out_rows[0] == MOODLE and [r[6] for r in out_rows[1:]] == [ana["score"], "0", ""]
    assert [r[3] for r in out_rows[1:]] == ["Uni, Lisboa", "Uni, Porto", "Uni"]
    listed = (out / "lms-moodle.txt").read_text(encoding="utf-8")
    assert "2 scores" in listed and "1 missing" in listed and "D'Arcy, Jr." in listed
    assert "unmatched" not in listed
