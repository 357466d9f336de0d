"""Speed of the course as a student feels it, in a real JupyterLab in headless chromium.

1. From the moment ``jupyter lab`` is launched (from the Binder env, through
   ``binder/start``) until the server answers, and until the first notebook
   (the Binder landing page, ``notebooks/00_hallway.ipynb``) is open with an
   idle kernel: interactive.
2. For every master that has a slider: the time from a key press on the
   slider's handle until the figure is updated, measured inside the browser
   (the ``keydown`` event's timestamp, then a MutationObserver on the ``<img>``
   ``src`` and the new image's ``load`` event, on the page's own clock).
   Median over several moves, alternating right and left (the first move
   warms up and is not counted).
3. Side by side, for scale: Ctrl+Enter on a trivial cell until its prompt
   shows the new count, timed the same way. The ratio says how much of a
   slider move is the simulation's own work (callback + PNG + transfer)
   rather than the kernel round trip every interaction pays.

Usage: python benchmarks/bench_browser.py [--moves N] [NAME_SUBSTRING ...]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # a script's sys.path holds benchmarks/, not the root

from lecture5.personal import LOGIN_FILE  # noqa: E402
from scripts import build_binder_env, lab_harness  # noqa: E402

LANDING = "notebooks/00_hallway.ipynb"

JS_ARM = """(area) => {
  const st = window.__l5bench = {t0: null, t1: null, t2: null};
  if (!window.__l5keys) {
    window.__l5keys = true;
    document.addEventListener('keydown', e => { if (window.__l5bench) window.__l5bench.t0 = e.timeStamp; }, true);
  }
  if (window.__l5obs) window.__l5obs.disconnect();
  const obs = window.__l5obs = new MutationObserver(() => { if (st.t1 === null) st.t1 = performance.now(); });
  area.querySelectorAll('img').forEach(img => {
    obs.observe(img, {attributes: true, attributeFilter: ['src']});
    img.addEventListener('load', () => { if (st.t1 !== null && st.t2 === null) st.t2 = performance.now(); },
                         {once: false});
  });
}"""


def median_ms(xs):
    return statistics.median(xs) if xs else float("nan")


def slider_latency(lab, path: str, moves: int):
    """(notebook, slider label, [src-change ms], [image-loaded ms]) for the first slider of ``path``."""
    nb = lab.open_notebook(path)
    try:
        nb.run_all()
        for cell in nb.widget_cells():
            area = nb.output_area(cell)
            sliders = area.locator(".widget-slider")
            if not sliders.count() or not area.locator("img").count():
                continue
            slider = sliders.first
            label = slider.evaluate("s => (s.querySelector('.widget-label') || {}).textContent || ''").strip()
            handle = slider.locator("[role=slider]").first
            at_max = handle.evaluate("h => Number(h.getAttribute('aria-valuenow')) >= "
                                     "Number(h.getAttribute('aria-valuemax'))")
            src_ms, load_ms = [], []
            for k in range(moves + 1):  # the first move warms up and is not counted
                key = ["ArrowRight", "ArrowLeft"][(k + at_max) % 2]
                area.evaluate(JS_ARM)
                handle.focus()
                lab.page.keyboard.press(key)
                try:
                    lab.page.wait_for_function("() => window.__l5bench.t2 !== null", timeout=15_000, polling=10)
                except Exception:
                    continue  # this move changed no figure (e.g. an unchanged rounding): not counted
                st = lab.page.evaluate("() => window.__l5bench")
                if k and st["t0"] is not None:
                    src_ms.append(st["t1"] - st["t0"])
                    load_ms.append(st["t2"] - st["t0"])
                lab.page.wait_for_timeout(150)
            return path, label, src_ms, load_ms
        return path, None, [], []
    finally:
        nb.close()
        lab.server.shutdown_kernels()


def cell_round_trip(lab, root: Path, runs: int = 5) -> list[float]:
    """Ms from Ctrl+Enter on a trivial cell (``1+1``) until its output shows, in the browser."""
    (root / "scratch").mkdir(exist_ok=True)
    (root / "scratch" / "rt.ipynb").write_text(
        '{"cells": [{"cell_type": "code", "execution_count": null, "id": "rt", "metadata": {}, "outputs": [],'
        ' "source": "1+1"}], "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3",'
        ' "language": "python"}}, "nbformat": 4, "nbformat_minor": 5}')
    nb = lab.open_notebook("scratch/rt.ipynb")
    out = []
    try:
        for k in range(runs + 1):
            prompt = nb.cells().nth(0).locator(".jp-InputPrompt").text_content()
            nb.cells().nth(0).locator(".cm-content").click()
            # the key press comes from Playwright; time it from the page's own keydown event
            lab.page.evaluate("""(before) => {
                const st = window.__l5rt = {t0: null, t1: null};
                const cell = document.querySelector('.jp-NotebookPanel:not(.lm-mod-hidden) .jp-Cell');
                document.addEventListener('keydown', e => { if (st.t0 === null) st.t0 = e.timeStamp; },
                                          {capture: true, once: true});
                const obs = new MutationObserver(() => {
                  const p = cell.querySelector('.jp-InputPrompt').textContent;
                  if (/\\[\\d+\\]/.test(p) && p !== before) { st.t1 = performance.now(); obs.disconnect(); }
                });
                obs.observe(cell, {subtree: true, childList: true, characterData: true});
              }""", prompt)
            lab.page.keyboard.press("Control+Enter")
            lab.page.wait_for_function("() => window.__l5rt.t1 !== null", timeout=15_000, polling=10)
            st = lab.page.evaluate("() => window.__l5rt")
            if k and st["t0"] is not None:
                out.append(st["t1"] - st["t0"])
    finally:
        nb.close()
        lab.server.shutdown_kernels()
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--moves", type=int, default=7)
    parser.add_argument("names", nargs="*", help="only masters whose file name contains one of these")
    args = parser.parse_args(argv)

    if not Path(lab_harness.CHROMIUM).exists():
        print(f"browser: not measured: {lab_harness.chromium_missing_message()}")
        return 1
    from playwright.sync_api import sync_playwright

    t = time.perf_counter()
    env = build_binder_env.ensure_env(verbose=True)
    print(f"browser: Binder env ready (built or reused) in {time.perf_counter() - t:.1f} s")
    masters = sorted((ROOT / "autograder" / "source" / "lecture5").glob("*.ipynb"))
    if args.names:
        masters = [m for m in masters if any(n in m.name for n in args.names)]

    with tempfile.TemporaryDirectory(prefix="l5-bench-browser-") as tmp:
        tmp = Path(tmp)
        root = tmp / "root"
        shutil.copytree(ROOT / "notebooks", root / "notebooks")
        shutil.copytree(ROOT / "autograder" / "source" / "lecture5", root / "masters")
        for folder in ("notebooks", "masters"):   # logged in, as chapter 0's form leaves a student:
            (root / folder / LOGIN_FILE).write_text("bench-student\n")   # the personal items then run
        server = lab_harness.LabServer(env / "venv", root, tmp / "work", start_script=env / "repo" / "binder" / "start")
        with sync_playwright() as p:
            context = lab_harness.launch_chromium(p, tmp / "profile")
            try:
                server.start()
                t_api = server.ready_at - server.started_at
                lab = lab_harness.LabPage(context, server).load(LANDING)
                lab_harness.NotebookPage(lab, LANDING).wait_ready()
                t_ready = time.perf_counter() - server.started_at
                print(f"browser: server start -> /api/status answers: {t_api:.2f} s")
                print(f"browser: server start -> {LANDING} open with an idle kernel (interactive): {t_ready:.2f} s")
                lab.page.close()
                server.shutdown_kernels()

                lab = lab_harness.LabPage(context, server).load()
                rt = cell_round_trip(lab, root)
                print(f"browser: Ctrl+Enter on `1+1` -> its output shown (kernel round trip, for scale): "
                      f"median {median_ms(rt):.0f} ms over {len(rt)}")
                for master in masters:
                    path, label, src_ms, load_ms = slider_latency(lab, f"masters/{master.name}", args.moves)
                    if label is None:   # said, not skipped in silence: a lost slider is seen
                        print(f"browser: {master.stem}: no slider next to a figure after Run All: not measured")
                        continue
                    print(f"browser: {master.stem} slider '{label}': key press -> figure src changed: "
                          f"median {median_ms(src_ms):.0f} ms, -> new figure loaded: median {median_ms(load_ms):.0f} ms "
                          f"(max {max(load_ms, default=float('nan')):.0f} ms, {len(load_ms)} moves); "
                          f"{median_ms(load_ms) / median_ms(rt):.1f}x the kernel round trip")
            finally:
                context.close()
                server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
