"""The feedback leak check (lecture5.grading.execute.leaked_lines) on pages as large as real ones.

Each page is the nbconvert HTML of a released chapter (what a feedback page is made of: the
inline stylesheet makes most of its 300 kB) with three of its master's hidden-test lines
quoted in it. Side by side in one run: leaked_lines, which tries a line's pattern only where
its first token stands, against the pattern searched over the whole page, as it was written
before. Both must find the same lines.
"""

from __future__ import annotations

import html
import random
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from nbconvert import HTMLExporter  # noqa: E402

from lecture5 import course  # noqa: E402
from lecture5.grading import execute as ex  # noqa: E402


def _before(page, master, released):
    secret = ex._secret_set(master, released)
    text = html.unescape(ex._TAG.sub("", page))
    return [s for s in secret if ex._quoted(s).search(text)]


def main() -> int:
    rnd, exporter = random.Random(0), HTMLExporter()
    pages = []
    for master in course.masters():
        released = course.NOTEBOOKS / master.name
        secret = ex._secret_set(master, released)
        page, _ = exporter.from_filename(str(released))
        quoted = "".join(f"<pre>{html.escape(s)}</pre>" for s in rnd.sample(secret, min(3, len(secret))))
        pages.append((page.replace("</body>", quoted + "</body>"), master, released))
    times = {"leaked_lines": [], "pattern over the whole page (before)": []}
    for page, master, released in pages:
        for name, fn in (("leaked_lines", ex.leaked_lines), ("pattern over the whole page (before)", _before)):
            t0 = time.process_time()
            found = fn(page, master, released)
            times[name].append(time.process_time() - t0)
            if name == "leaked_lines":
                ours = found
            elif found != ours:
                raise SystemExit(f"{master.stem}: the two searches differ: {ours} against {found}")
    size = sum(len(p) for p, _, _ in pages) / len(pages) / 1e3
    new, old = (sum(t) / len(t) * 1e3 for t in times.values())
    print(f"{len(pages)} feedback-sized pages (about {size:.0f} kB each), 3 quoted lines each; same lines found")
    print(f"leaked_lines: {new:.1f} ms a page; the pattern over the whole page: {old:.1f} ms; ratio {new / old:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
