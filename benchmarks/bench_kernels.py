"""Benchmark of a kernel's start, side by side: what the sandbox's font list and the tests' zygote save.

Each kernel runs the start of a course notebook (``%matplotlib inline``, pyplot, one figure drawn)
and reports its own CPU time (``getrusage`` of the kernel process: the launcher and nbclient are
not counted). Interleaved, on the same machine load:

* a sandboxed kernel of lecture5-grade (lecture5/grading/sandbox.py) with the font list the grader
  builds once (lecture5/grading/fontlist.py), and without it (matplotlib scans the fonts itself);
* a sandboxed kernel as shipped (``sandbox.KERNEL_MAIN``: no debugpy), and one started by
  ``python -m ipykernel_launcher``, which imports debugpy and pydevd;
* a kernel of the tests' nbgrader batches forked from the warm zygote (tests/zygote.py), and one
  started as usual (``python -m ipykernel_launcher``). A forked kernel's CPU leaves out what the
  zygote did once for all: that is the saving.

The sandboxed pair needs bwrap and prlimit (skipped without them). ``--repeats N`` (default 6).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # a script's sys.path holds benchmarks/, not the root: `tests.…` lives there

from _timing import line, side_by_side  # noqa: E402  (benchmarks/: this script's folder)

CODE = ("%matplotlib inline\nimport matplotlib.pyplot as plt\nfig = plt.figure(); plt.plot([1, 2]); fig.canvas.draw()\n"
        "import resource; r = resource.getrusage(resource.RUSAGE_SELF); print('CPU', r.ru_utime + r.ru_stime)")


def _cpu(text: str) -> float:
    return float(text.split("CPU", 1)[1].split()[0]) * 1e3


#: The two launchers each sandboxed pair compares: as shipped, and without one of its savings.
PAIRS = {"font list": ("with the font list", "without it"),
         "debugger": ("as shipped, no debugger", "with ipykernel_launcher and its debugger")}


def _sandboxed(base: Path, pair: str) -> dict:
    """``{name: fn(i) -> kernel CPU ms}`` for sandboxed kernels as shipped and without one saving."""
    from lecture5.grading import probe, sandbox

    out = base / "out"
    out.mkdir(parents=True)
    specs = {}
    for tag in PAIRS[pair]:
        data = out / f"k{len(specs)}"
        sandbox.install_kernel_spec(data, sandbox.SandboxSettings(readonly=sandbox.interpreter_paths(),
                                                                  protected=[str(out)]))
        if tag != PAIRS[pair][0]:   # the launcher as it was
            spec = data / "kernels" / sandbox.KERNEL_NAME
            settings = json.loads((spec / "sandbox.json").read_text())
            if pair == "font list":   # matplotlib builds its own list
                settings.pop("fontlist", None)
            script = sandbox._launcher_script(settings)
            if pair == "debugger":
                if '"-c", KERNEL_MAIN' not in script:   # else both sides would be the same launcher
                    raise SystemExit("bench_kernels: the launcher no longer runs KERNEL_MAIN; update the pair")
                script = script.replace('"-c", KERNEL_MAIN', '"-m", "ipykernel_launcher"', 1)
            (spec / "launch.py").write_text(script)
        specs[tag] = data

    def run(tag):
        def fn(i):
            with probe.SandboxKernel(specs[tag], out / "work" / f"{len(tag)}-{i}", sandbox.sandbox_uid(0),
                                     timeout=60) as k:
                status, text = k.run(CODE, timeout=60)
            if status != "ok":
                raise RuntimeError(text)
            return _cpu(text)
        return fn

    return {f"sandboxed kernel, {tag}": run(tag) for tag in specs}


def _tests_kernels(base: Path) -> dict:
    """``{name: fn}`` for a kernel forked from the zygote and one started as usual."""
    from nbclient import NotebookClient
    from nbformat.v4 import new_code_cell, new_notebook

    from tests import zygote

    def run(forked):
        def fn(i):
            nb = new_notebook(cells=[new_code_cell(CODE)],
                              metadata={"kernelspec": {"name": "python3", "display_name": "Python 3"}})
            client = zygote.notebook_client if forked else NotebookClient
            client(nb, timeout=60, kernel_name="python3", resources={"metadata": {"path": str(base)}}).execute()
            return _cpu("".join(o.get("text", "") for o in nb.cells[0].outputs))
        return fn

    return {"tests' kernel, forked from the zygote": run(True), "tests' kernel, started as usual": run(False)}


def _compare(fns: dict, repeats: int) -> None:
    """Interleave ``fns`` (:func:`_timing.side_by_side`), each of which returns its kernel's CPU ms;
    print the kernel CPU and wall lines and the ratio of the first variant to the second."""
    kernel_cpu = {name: [] for name in fns}
    wall = side_by_side({name: (lambda i, name=name, fn=fn: kernel_cpu[name].append(fn(i)))
                         for name, fn in fns.items()}, repeats)
    medians = [line(f"{name} (kernel CPU)", kernel_cpu[name]) for name in fns]
    for name in fns:
        line(f"{name} (wall)", wall[name][0])
    print(f"kernel CPU ratio {medians[0] / medians[1]:.2f} ({medians[1] - medians[0]:+.0f} ms a kernel)")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=6)
    args = parser.parse_args(argv)
    from lecture5.grading import sandbox

    base = Path(tempfile.mkdtemp(prefix="l5-bench-kernels-", dir="/var/tmp" if os.path.isdir("/var/tmp") else None))
    base.chmod(0o755)   # the sandbox uid walks through it to its kernel's folders
    try:
        if sandbox.missing_tools():
            print(f"sandboxed kernels: skipped (missing {', '.join(sandbox.missing_tools())})")
        else:
            for pair in PAIRS:
                _compare(_sandboxed(base / ("sandbox-" + pair.replace(" ", "-")), pair), args.repeats)
        _compare(_tests_kernels(base), args.repeats)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
