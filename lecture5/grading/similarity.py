"""Similar code answers across a batch: ``OUT/similarity.csv`` and ``OUT/similarity.html``, for a human.

Every pair of students is compared on every **code answer cell** (a code cell whose nbgrader
metadata has ``solution: true``), cell by cell: alice's ``ex-backup`` with bob's ``ex-backup``.
Before the comparison the released template of that cell is taken out (the ``def`` line, the
docstring, ``# YOUR CODE HERE``: any line of the student's cell that equals a line of the
release, whitespace aside), and what is left must hold at least :data:`MIN_TOKENS` Python
tokens, else the cell is not compared at all.

The comparison is copydetect's (Lingenfelter, after MOSS: Schleimer, Wilkerson & Aiken 2003,
*Winnowing: local algorithms for document fingerprinting*): the code is tokenized by Pygments,
every name becomes ``V`` (``F`` for a function, ``S`` for a string), whitespace and comments
go, and the hashes of its k-grams (:data:`K` characters of that filtered text) are its
fingerprints; the template's fingerprints are boilerplate and never count. A pair's score is
the larger of the two shares of each answer's fingerprinted tokens that the other answer also
has: 1.0 when one answer is contained in the other with names changed, comments rewritten or
lines re-spaced, near 0 for answers written apart. Reordering helpers leaves most k-grams
intact, so it barely lowers the score.

Above the threshold (:data:`DEFAULT_THRESHOLD`, ``lecture5-grade --similarity-threshold``) a
pair is named in both students' ``problems``. That is a reason for a person to read both
answers, never a verdict, and it never changes a score.

Examples
--------
>>> template = "def f(xs):\\n    '''Sum.'''\\n    # YOUR CODE HERE\\n    raise NotImplementedError()"
>>> strip_template("def f(xs):\\n    '''Sum.'''\\n    return sum(xs)", template)
'    return sum(xs)'
>>> n_tokens("total = 0  # a comment\\nfor x in xs:\\n    total += x")
12
"""

from __future__ import annotations

import csv
import html
import io
import os
import tempfile
from collections import Counter
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

from ..notebook import cells

__all__ = ["K", "WINDOW", "MIN_TOKENS", "FLOOR", "DEFAULT_THRESHOLD", "TOP_PAIRS", "Pair",
           "answer_cells", "strip_template", "n_tokens", "compare", "write_report", "submitted",
           "for_batch", "flag", "parse_threshold",
           "CSV_COLUMNS"]

#: k-gram length in characters of copydetect's filtered code, where a name is one character
#: (``V``): copydetect's own default noise threshold, 25, which is about a line of real code
#: (``forVinrange(V.V):V+=V[V]`` is 25). A shorter match is too common to mean anything.
K = 25
#: Winnowing window 1: every k-gram is a fingerprint. Answer cells are short, so the cost is
#: nothing, and the result does not depend on Python's per-process string hashes, which with a
#: wider window would decide which k-grams are kept: a rerun writes the same report.
WINDOW = 1
#: Answers with fewer Python tokens than this (after the template is taken out) are not
#: compared. 30 tokens is two or three lines: below that an exercise has one natural answer
#: (``return epsilon * horizon * (horizon + 1) / 2`` is 12 tokens; the one-line
#: ``return sum(gamma ** t * r for t, r in enumerate(rewards))`` is 19), and two students who
#: write it alike have shown nothing.
MIN_TOKENS = 30
#: Pairs scoring below this are left out of similarity.csv: a fifth of an answer in common is
#: what shared idioms give (``forVinrange(V.V):`` and the like).
FLOOR = 0.2
#: Pairs scoring at least this are named in both students' problems: half of one answer is in the
#: other. Measured on tests/grading/solutions/ (six or seven answers per code lab, written apart,
#: in different styles): independent answers score at most 0.27 (two ``mc_cliff_cost``, one
#: from geometric slip times, one stepping arrays), copies with names changed, comments
#: rewritten and helpers or statements reordered from 0.66 (a short ``discounted_return``) to 1.0.
DEFAULT_THRESHOLD = 0.5
#: Pairs shown side by side in similarity.html (all pairs are in the CSV).
TOP_PAIRS = 50

CSV_COLUMNS = ["chapter", "cell", "student_a", "student_b", "score", "score_a", "score_b",
               "shared_lines"]


@dataclass
class Pair:
    """Two students' answers to one cell, and how much of each the other one shares."""

    chapter: str
    cell: str
    student_a: str
    student_b: str
    score_a: float          # share of a's fingerprinted tokens that b also has
    score_b: float
    code_a: str             # the answers as compared: template lines taken out
    code_b: str
    slices_a: list          # [(start, end)] character ranges of code_a that b shares
    slices_b: list

    @property
    def score(self) -> float:
        return max(self.score_a, self.score_b)

    def shared_lines(self) -> tuple[int, int]:
        return _lines_in(self.code_a, self.slices_a), _lines_in(self.code_b, self.slices_b)


def _norm(line: str) -> str:
    return "".join(line.split())


def answer_cells(nb) -> dict[str, str]:
    """``{grade id: source}`` of the code answer cells of ``nb`` (``solution: true``, code)."""
    return {c.grade_id: c.source for c in cells(nb)
            if c.is_solution and c.cell_type == "code" and c.grade_id}


def strip_template(source: str, template: str) -> str:
    """``source`` without the lines it shares with ``template`` (whitespace aside), each template
    line taken out at most as often as the template has it."""
    left = Counter(_norm(ln) for ln in template.splitlines() if _norm(ln))
    kept = []
    for line in source.splitlines():
        key = _norm(line)
        if not key:
            continue
        if left[key] > 0:
            left[key] -= 1
            continue
        kept.append(line)
    return "\n".join(kept)


def _lexer():
    from pygments.lexers import PythonLexer

    return PythonLexer()


def n_tokens(code: str) -> int:
    """Python tokens of ``code``, not counting whitespace and comments (Pygments' reading)."""
    from pygments import token

    return sum(1 for kind, text in _lexer().get_tokens(code)
               if text.strip() and kind not in token.Comment and kind not in token.Text)


def _fingerprint(code: str, boilerplate):
    from copydetect import CodeFingerprint

    return CodeFingerprint("answer.py", K, WINDOW, boilerplate=boilerplate, fp=io.StringIO(code))


def _lines_in(code: str, slices) -> int:
    starts = [0]
    for i, ch in enumerate(code):
        if ch == "\n":
            starts.append(i + 1)
    hit = set()
    for a, b in slices:
        for n, s in enumerate(starts):
            end = starts[n + 1] if n + 1 < len(starts) else len(code) + 1
            if s < b and a < end and code[max(s, a):min(end, b)].strip():
                hit.add(n)
    return len(hit)


def compare(students: dict[str, dict[str, dict]], released: dict[str, dict],
            floor: float = FLOOR) -> list[Pair]:
    """Every pair of students on every code answer cell, scoring at least ``floor``, best first.

    ``students`` is ``{student: {chapter: notebook}}``, ``released`` ``{chapter: notebook}``.
    """
    import numpy as np
    from copydetect import compare_files

    pairs = []
    for chapter, rel in sorted(released.items()):
        for cell, template in sorted(answer_cells(rel).items()):
            boilerplate = np.array(sorted(_fingerprint(template, None).hashes)) if template.strip() else []
            prints = {}
            for student in sorted(students):
                nb = students[student].get(chapter)
                source = answer_cells(nb).get(cell) if nb else None
                if not source:
                    continue
                code = strip_template(source, template)
                if n_tokens(code) < MIN_TOKENS:
                    continue
                fp = _fingerprint(code, boilerplate)
                if fp.hashes:
                    prints[student] = fp
            for a, b in combinations(sorted(prints), 2):
                fa, fb = prints[a], prints[b]
                if not fa.hashes & fb.hashes:
                    continue
                _, (sa, sb), (cut_a, cut_b) = compare_files(fa, fb)
                if max(sa, sb) < floor:
                    continue
                pairs.append(Pair(chapter, cell, a, b, float(sa), float(sb), fa.raw_code, fb.raw_code,
                                  [(int(x), int(y)) for x, y in zip(*cut_a)],
                                  [(int(x), int(y)) for x, y in zip(*cut_b)]))
    pairs.sort(key=lambda p: (-round(p.score, 6), p.chapter, p.cell, p.student_a, p.student_b))
    return pairs


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
        fh.write(text)
    os.replace(tmp, path)


def _csv(pairs: list[Pair]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow(CSV_COLUMNS)
    for p in pairs:
        la, lb = p.shared_lines()
        writer.writerow([p.chapter, p.cell, p.student_a, p.student_b, f"{p.score:.3f}",
                         f"{p.score_a:.3f}", f"{p.score_b:.3f}", f"{la}/{lb}"])
    return buf.getvalue()


def _marked(code: str, slices) -> str:
    """``code`` HTML-escaped, with the shared ranges in ``<mark>``."""
    out, at = [], 0
    for a, b in sorted(slices):
        a, b = max(a, at), min(b, len(code))
        if a >= b:
            continue
        out += [html.escape(code[at:a]), "<mark>", html.escape(code[a:b]), "</mark>"]
        at = b
    out.append(html.escape(code[at:]))
    return "".join(out)


_STYLE = """body{font-family:sans-serif;margin:1.5em;color:#222}
table.pair{border-collapse:collapse;width:100%;margin-bottom:2em}
table.pair td{vertical-align:top;width:50%;border:1px solid #ccc;padding:.3em}
pre{white-space:pre-wrap;font-size:.85em;margin:0}mark{background:#ffd54f}
h2{font-size:1.05em;margin-bottom:.3em}.flag{color:#b00020;font-weight:bold}"""


def _html(pairs: list[Pair], threshold: float) -> str:
    shown = pairs[:TOP_PAIRS]
    parts = ["<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">",
             # no script, no fetch: the page holds student code, which is hostile input
             "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
             "style-src 'unsafe-inline'\">",
             "<title>lecture5-grade: similar answers</title>", f"<style>{_STYLE}</style></head><body>",
             "<h1>Similar code answers</h1>",
             f"<p>{len(pairs)} pairs of answers to one code cell score at least {min(FLOOR, threshold):g} "
             f"(all in similarity.csv); the top {len(shown)} are below, with what the two share "
             f"highlighted. The release's template lines are taken out, and answers under {MIN_TOKENS} "
             f"tokens are not compared. "
             + (f"Pairs at or above {threshold:g} are named in both students' problems. " if threshold <= 1
                else "No pair is named in problems (--similarity-threshold off). ")
             + "A high score is a reason to read both answers, never a verdict: shared "
             "textbook idioms, the course's own helpers and short exercises with one natural "
             "answer score high too.</p>"]
    for n, p in enumerate(shown, 1):
        flag = ' <span class="flag">above the threshold</span>' if p.score >= threshold else ""
        la, lb = p.shared_lines()
        parts.append(
            f"<h2 id=\"pair-{n}\">{n}. {html.escape(p.chapter)} cell {html.escape(p.cell)}: "
            f"{html.escape(p.student_a)} and {html.escape(p.student_b)}, score {p.score:.2f}{flag}</h2>"
            "<table class=\"pair\"><tr>"
            f"<td><b>{html.escape(p.student_a)}</b> ({p.score_a:.0%} shared, {la} lines)"
            f"<pre>{_marked(p.code_a, p.slices_a)}</pre></td>"
            f"<td><b>{html.escape(p.student_b)}</b> ({p.score_b:.0%} shared, {lb} lines)"
            f"<pre>{_marked(p.code_b, p.slices_b)}</pre></td></tr></table>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


def write_report(out: Path, students: dict[str, dict[str, dict]], released: dict[str, dict],
                 threshold: float = DEFAULT_THRESHOLD) -> dict[str, list[str]]:
    """Write ``OUT/similarity.csv`` and ``OUT/similarity.html``; ``{student: problems to add}``.

    ``students`` is ``{student: {chapter: notebook}}`` (the submissions as intake reads them),
    ``released`` ``{chapter: released notebook}``. Each pair at or above ``threshold`` gives both
    students one problem, naming the other student, the chapter, the cell and the score.
    """
    out = Path(out)
    pairs = compare(students, released, floor=min(FLOOR, threshold))
    _write_atomic(out / "similarity.csv", _csv(pairs))
    _write_atomic(out / "similarity.html", _html(pairs, threshold))
    problems: dict[str, list[str]] = {}
    for p in pairs:
        if p.score < threshold:
            continue
        for me, other in ((p.student_a, p.student_b), (p.student_b, p.student_a)):
            problems.setdefault(me, []).append(
                f"similar to {other}'s answer in {p.chapter} cell {p.cell} (score {p.score:.2f}): "
                "see similarity.html")
    return problems


def submitted(batch: dict, released: dict[str, dict]) -> dict[str, dict[str, dict]]:
    """``{student: {chapter: notebook}}`` of intake's ``{student: Submission}``, matched to the
    release as grading matches them (renamed files too); unreadable files are left out."""
    from .intake import plan_student, read_notebook

    out = {}
    for student, sub in batch.items():
        plan = plan_student(sub, released)
        nbs = {stem: read_notebook(data)[0] for stem, (_, data) in plan.use.items()}
        out[student] = {stem: nb for stem, nb in nbs.items() if nb is not None}
    return out


def for_batch(out: Path, batch: dict, course: Path, threshold: float | None = None) -> dict[str, list[str]]:
    """:func:`write_report` for intake's batch, with the release of the course built in ``course``
    (``OUT/course``: its ``release/lecture5/*.ipynb``); ``threshold`` None is the default.

    The report is for a person and comes after the grades: if it fails, the failure is printed
    and no student is flagged, and grades.csv is written all the same.
    """
    import sys
    import traceback

    from ..notebook import ASSIGNMENT, load

    try:
        released = {p.stem: load(p) for p in sorted((Path(course) / "release" / ASSIGNMENT).glob("*.ipynb"))}
        return write_report(out, submitted(batch, released), released,
                            DEFAULT_THRESHOLD if threshold is None else threshold)
    except Exception:  # noqa: BLE001 — never lose grades.csv over the report
        print("warning: the similarity report failed, no pair is flagged:\n" + traceback.format_exc(),
              file=sys.stderr)
        return {}


def parse_threshold(text: str) -> float:
    """``--similarity-threshold``: a score in (0, 1], or ``off`` (the report is written, nobody is
    named in problems: for test batches that hand in one answer many times on purpose)."""
    import argparse
    import math

    if text.strip().lower() == "off":
        return math.inf
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0 < value <= 1:
        raise argparse.ArgumentTypeError(f"a similarity threshold is a score in (0, 1] or off, got {text!r}")
    return value


def flag(records, problems: dict[str, list[str]]) -> None:
    """Add ``problems`` to the records (``StudentRecord``) they name; a ``graded`` record becomes
    ``graded-with-problems``. Scores are left as they are."""
    from .results import Status

    for rec in records:
        extra = problems.get(rec.student)
        if not extra:
            continue
        rec.problems = list(rec.problems) + extra
        if rec.status == Status.GRADED:
            rec.status = Status.PROBLEMS
