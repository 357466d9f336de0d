"""Drive a real JupyterLab in headless chromium: the shared machinery of the browser tests and benchmark.

- :class:`LabServer` starts ``jupyter lab`` from a given environment (the Binder
  env built by ``scripts/build_binder_env.py``), on a free port with a token,
  serving a throwaway root folder, with every Jupyter/IPython config and data
  folder redirected to a temporary directory so that nothing of the user's
  setup leaks in and nothing is written outside it.
- :func:`launch_chromium` opens Debian's ``/usr/bin/chromium`` through
  Playwright's ``launch_persistent_context`` (never ``playwright install``).
- :class:`LabPage` is one JupyterLab tab; :class:`NotebookPage` one notebook open in it: run all
  cells from the menu, find cells, type into a CodeMirror editor, run one
  cell, read outputs, and snapshot what a widget shows.

The selectors were observed on JupyterLab 4.6 and ipywidgets 8.1.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import time
import urllib.request
from pathlib import Path

CHROMIUM = os.environ.get("L5_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-dev-shm-usage",
    "--disable-crash-reporter",
]
VIEWPORT = {"width": 1366, "height": 900}

# ---------------------------------------------------------------- selectors
SEL_CELL = ".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook .jp-Cell"
SEL_IDLE = ".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook-ExecutionIndicator[data-status='idle']"
SEL_STDERR = '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]'
SEL_DIALOG_ACCEPT = ".jp-Dialog .jp-Dialog-button.jp-mod-accept"
WIDGET_ERROR_TEXTS = ("Error displaying widget", "Failed to load model class", "Could not create a view",
                      "A Jupyter widget could not be displayed", "Loading widget...")


def chromium_missing_message() -> str:
    return (f"chromium not found at {CHROMIUM}: the browser tests need Debian's chromium; "
            "install it with `apt-get install -y chromium` (or `bash scripts/install-sysdeps.sh`)")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LabServer:
    """A JupyterLab server started from ``venv`` serving ``root_dir``.

    Parameters
    ----------
    venv : the environment whose ``bin/jupyter`` runs the server (and whose kernel runs the cells)
    root_dir : the folder shown in the file browser (a throwaway copy of the notebooks)
    workdir : scratch folder for config, runtime, settings and workspaces
    start_script : optional wrapper run as ``start_script jupyter lab ...`` (Binder's ``binder/start``)
    """

    def __init__(self, venv: Path, root_dir: Path, workdir: Path, start_script: Path | None = None):
        self.venv, self.root_dir, self.workdir = Path(venv), Path(root_dir), Path(workdir)
        self.start_script = start_script
        self.port = free_port()
        self.token = os.urandom(16).hex()
        self.proc: subprocess.Popen | None = None
        self.log_path = self.workdir / "jupyter-lab.log"
        self.started_at = self.ready_at = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def api(self, path: str, method: str = "GET"):
        req = urllib.request.Request(f"{self.url}/api/{path}", method=method,
                                     headers={"Authorization": f"token {self.token}"})
        with urllib.request.urlopen(req, timeout=10) as resp:
            body = resp.read()
        return json.loads(body) if body else None

    def environ(self) -> dict:
        env = {k: v for k, v in os.environ.items() if not k.startswith(("JUPYTER", "JPY_", "PYTHON", "VIRTUAL_ENV"))}
        env.pop("NBGRADER_EXECUTION", None)
        home = self.workdir / "home"
        for name in ("config", "data", "runtime", "ipython", "mpl"):
            (home / name).mkdir(parents=True, exist_ok=True)
        env.update({
            "PATH": f"{self.venv / 'bin'}{os.pathsep}{os.environ.get('PATH', '')}",
            "VIRTUAL_ENV": str(self.venv),
            "JUPYTER_CONFIG_DIR": str(home / "config"),
            "JUPYTER_DATA_DIR": str(home / "data"),
            "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
            "JUPYTER_PLATFORM_DIRS": "1",
            "IPYTHONDIR": str(home / "ipython"),
            "MPLCONFIGDIR": str(home / "mpl"),
        })
        return env

    def command(self) -> list[str]:
        cmd = [str(self.venv / "bin" / "jupyter"), "lab", "--no-browser", f"--port={self.port}",
               "--ip=127.0.0.1", f"--IdentityProvider.token={self.token}",
               f"--ServerApp.root_dir={self.root_dir}",
               f"--LabApp.user_settings_dir={self.workdir / 'user-settings'}",
               f"--LabApp.workspaces_dir={self.workdir / 'workspaces'}",
               "--ServerApp.port_retries=0",
               # window.jupyterapp, only to *wait* on the document and kernel state: every action is a real click/key
               "--LabApp.expose_app_in_browser=True"]
        if os.geteuid() == 0:
            cmd.append("--allow-root")
        if self.start_script:
            cmd.insert(0, str(self.start_script))
        return cmd

    def start(self, timeout: float = 90.0) -> "LabServer":
        self.workdir.mkdir(parents=True, exist_ok=True)
        log = open(self.log_path, "w")
        self.started_at = time.perf_counter()
        self.proc = subprocess.Popen(self.command(), env=self.environ(), cwd=self.root_dir,
                                     stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"jupyter lab exited with {self.proc.returncode}:\n{self.log_tail()}")
            try:
                self.api("status")
                self.ready_at = time.perf_counter()
                return self
            except OSError:
                time.sleep(0.1)
        self.stop()
        raise RuntimeError(f"jupyter lab did not answer /api/status within {timeout:.0f} s:\n{self.log_tail()}")

    def log_tail(self, n: int = 40) -> str:
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return ""

    def shutdown_kernels(self) -> None:
        """Shut every running kernel down (between notebooks, to spare the two cores)."""
        for kernel in self.api("kernels") or []:
            try:
                self.api(f"kernels/{kernel['id']}", method="DELETE")
            except OSError:
                pass

    def stop(self) -> None:
        if self.proc and self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()


def launch_chromium(playwright, user_data_dir: Path):
    """A persistent chromium context on a fresh profile, headless, with Debian's binary."""
    if Path(user_data_dir).exists():
        shutil.rmtree(user_data_dir)
    return playwright.chromium.launch_persistent_context(
        str(user_data_dir), executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS,
        viewport=VIEWPORT, device_scale_factor=1)


# ---------------------------------------------------------------- in-page JavaScript
#: What a widget output area "shows": every image source, plus the text of the
#: outputs once the controls' own labels and readouts are removed.
JS_SNAPSHOT = """(area) => {
  const imgs = Array.from(area.querySelectorAll('img')).map(i => i.getAttribute('src') || '');
  const clone = area.cloneNode(true);
  clone.querySelectorAll('.widget-readout, .widget-label, label, button, input, select, textarea, '
    + '.widget-slider, .widget-dropdown, .widget-toggle-buttons, .widget-checkbox').forEach(e => e.remove());
  return {imgs, text: clone.textContent.replace(/\\s+/g, ' ').trim()};
}"""


#: The current notebook is loaded and its kernel is connected and idle.
JS_READY = """(path) => {
  const app = window.jupyterapp; const w = app && app.shell.currentWidget;
  if (!w || !w.context || w.context.path !== path || !w.context.isReady || !w.sessionContext
      || !w.content || !w.content.widgets) return false;
  const k = w.sessionContext.session && w.sessionContext.session.kernel;
  return !!k && k.status === 'idle' && k.connectionStatus === 'connected' && w.content.widgets.length > 0;
}"""
#: The kernel is idle and no cell shows [*] (queued or running).
JS_SETTLED = """() => {
  const w = window.jupyterapp.shell.currentWidget;
  const k = w.sessionContext.session && w.sessionContext.session.kernel;
  if (!k || k.status !== 'idle') return false;
  return !w.content.widgets.some(c => c.model.type === 'code'
      && /\\*/.test((c.node.querySelector('.jp-InputPrompt') || {}).textContent || ''));
}"""
#: Every widget-view output has a rendered widget inside it.
JS_WIDGETS_RENDERED = """() => Array.from(document.querySelectorAll(
    '.jp-NotebookPanel:not(.lm-mod-hidden) .jp-OutputArea-output[data-mime-type="application/vnd.jupyter.widget-view+json"]'))
  .every(o => o.querySelector('.jupyter-widgets') || /Error|error/.test(o.textContent))"""


class LabPage:
    """One browser tab with JupyterLab loaded; notebooks are opened in it one after the other.

    Loading JupyterLab once and opening each notebook from the File menu is
    what a student does, and it saves reloading the whole application per
    notebook.
    """

    def __init__(self, context, server: LabServer, timeout_ms: int = 60_000):
        self.server = server
        self.page = context.new_page()
        self.page.set_default_timeout(timeout_ms)
        self.console: list[str] = []
        self.page.on("console", lambda m: self.console.append(f"{m.type}: {m.text}") if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.console.append(f"pageerror: {e}"))

    def load(self, path: str = "", timeout_ms: int = 90_000) -> "LabPage":
        """Load JupyterLab (on a fresh workspace, so no tab of an earlier session is restored)."""
        ws = "t" + os.urandom(4).hex()
        tree = f"/tree/{path}" if path else ""
        self.page.goto(f"{self.server.url}/lab/workspaces/{ws}{tree}?token={self.server.token}&reset",
                       timeout=timeout_ms)
        self.page.wait_for_function("() => window.jupyterapp && window.jupyterapp.shell", timeout=timeout_ms)
        self.page.wait_for_selector(".jp-DirListing-content", timeout=timeout_ms)
        return self

    def menu(self, top: str, item: str) -> None:
        self.page.locator(".lm-MenuBar-itemLabel", has_text=top).first.click()
        self.page.locator(".lm-Menu-itemLabel", has_text=item).first.click()

    def menubar_labels(self) -> list[str]:
        return [t.strip() for t in self.page.locator(".lm-MenuBar-itemLabel").all_inner_texts()]

    def accept_dialogs(self) -> None:
        """Accept a dialog (such as the kernel choice), if one shows."""
        dialog = self.page.locator(SEL_DIALOG_ACCEPT)
        if dialog.count():
            dialog.first.click()

    def open_notebook(self, path: str, timeout_ms: int = 90_000) -> "NotebookPage":
        """File → Open from Path…, type ``path``, Enter; wait until the notebook and its kernel are ready."""
        self.menu("File", "Open from Path")
        box = self.page.locator(".jp-Dialog input")
        box.fill(path)
        box.press("Enter")
        return NotebookPage(self, path).wait_ready(timeout_ms)

    def close(self) -> None:
        self.page.close()


class NotebookPage:
    """A notebook open in a :class:`LabPage`: cells, outputs, widgets."""

    def __init__(self, lab: LabPage, path: str):
        self.lab, self.server, self.path, self.page = lab, lab.server, path, lab.page
        self.console = lab.console
        self.menu = lab.menu

    def wait_ready(self, timeout_ms: int = 90_000) -> "NotebookPage":
        deadline = time.monotonic() + timeout_ms / 1000
        while not self.page.evaluate(JS_READY, self.path):
            self.lab.accept_dialogs()
            if time.monotonic() > deadline:
                raise TimeoutError(f"{self.path}: the notebook and its kernel were not ready in {timeout_ms} ms")
            time.sleep(0.1)
        self.page.wait_for_selector(SEL_CELL)
        return self

    def wait_idle(self, timeout_ms: int = 60_000, settle_ms: int = 300) -> None:
        """Wait until the kernel is idle and no cell is queued or running, twice ``settle_ms`` apart."""
        deadline = time.monotonic() + timeout_ms / 1000
        while True:
            self.page.wait_for_function(JS_SETTLED, timeout=max(1, int((deadline - time.monotonic()) * 1000)),
                                        polling=50)
            self.page.wait_for_timeout(settle_ms)
            if self.page.evaluate(JS_SETTLED):
                return

    def close(self) -> None:
        """File → Close and Shut Down Notebook (confirming), so one kernel at a time uses the cores."""
        try:
            self.menu("File", "Close and Shut Down Notebook")
            self.page.locator(SEL_DIALOG_ACCEPT).first.click(timeout=10_000)
            self.page.wait_for_function(
                "(p) => !window.jupyterapp.shell.widgets('main').some(w => w.context && w.context.path === p)",
                arg=self.path, timeout=15_000)
        except Exception:  # leave a clean tab for the next notebook whatever happened
            self.page.evaluate("(p) => { for (const w of Array.from(window.jupyterapp.shell.widgets('main')))"
                               " if (w.context && w.context.path === p) w.dispose(); }", self.path)

    # -- cells
    def cells(self):
        return self.page.locator(SEL_CELL)

    def code_cells(self):
        return self.page.locator(SEL_CELL + ".jp-CodeCell")

    def prompts(self) -> list[str]:
        return self.page.eval_on_selector_all(
            SEL_CELL + ".jp-CodeCell .jp-InputPrompt", "els => els.map(e => e.textContent.trim())")

    def run_all(self, timeout_ms: int = 120_000) -> None:
        """Run → Run All Cells, then wait until no cell is queued and the widgets have rendered."""
        self.menu("Run", "Run All Cells")
        self.wait_idle(timeout_ms)
        self.page.wait_for_function(JS_WIDGETS_RENDERED, timeout=30_000, polling=100)

    def cell_index_by_source(self, needle: str) -> int:
        """Index (among all cells) of the first cell whose source contains ``needle``.

        Read from the notebook's model: JupyterLab creates a cell's editor only once the cell has come
        into view, so a search of the editors' text missed the cells further down while a loaded machine
        was still rendering (found -1, and the last cell was run instead)."""
        index = self.page.evaluate(
            """([path, needle]) => {
                 const w = window.jupyterapp.shell.widgets('main').find(w => w.context && w.context.path === path);
                 return w ? w.content.widgets.findIndex(c => c.model.sharedModel.getSource().includes(needle)) : -2;
               }""", [self.path, needle])
        if index < 0:
            raise LookupError(f"{self.path}: " + ("the notebook is not open" if index == -2
                                                  else f"no cell holds {needle!r}"))
        return index

    def set_cell_source(self, index: int, source: str) -> None:
        """Click into the cell's CodeMirror 6 editor, select all, and type ``source`` in."""
        cell = self.cells().nth(index)
        cell.scroll_into_view_if_needed()
        editor = cell.locator(".cm-content")
        editor.click()
        self.page.keyboard.press("Control+a")
        self.page.keyboard.insert_text(source)

    def run_cell(self, index: int, timeout_ms: int = 60_000) -> None:
        """Select cell ``index``, run it in place (Ctrl+Enter) and wait for its new execution count."""
        cell = self.cells().nth(index)
        prompt = cell.locator(".jp-InputPrompt")
        before = prompt.text_content() or ""
        cell.scroll_into_view_if_needed()
        cell.locator(".cm-content").click()
        self.page.keyboard.press("Control+Enter")
        handle = cell.element_handle()
        self.page.wait_for_function(
            """([cell, before]) => {
                 const t = cell.querySelector('.jp-InputPrompt').textContent;
                 return /\\[\\d+\\]/.test(t) && t !== before;
               }""", arg=[handle, before], timeout=timeout_ms)

    def cell_output_text(self, index: int) -> str:
        return self.cells().nth(index).locator(".jp-Cell-outputArea").text_content()

    # -- errors
    def error_outputs(self) -> list[str]:
        """Texts of stderr/error outputs anywhere in the notebook (tracebacks included)."""
        return self.error_outputs_in(range(self.cells().count()))

    def error_outputs_in(self, indices) -> list[str]:
        """Texts of the stderr/error outputs of the cells at ``indices``."""
        return self.page.eval_on_selector_all(
            SEL_CELL, """(cells, idx) => idx.flatMap(i => !cells[i] ? [] :
                 Array.from(cells[i].querySelectorAll('.jp-OutputArea-output'))
                   .filter(o => o.matches('[data-mime-type="application/vnd.jupyter.stderr"]')
                                || /Traceback/.test(o.textContent))
                   .filter(o => !o.querySelector('.jp-OutputArea-output'))  // the innermost output only
                   .map(o => o.textContent.trim().slice(0, 2000)))""", list(indices))

    def widget_errors(self) -> list[str]:
        return self.page.eval_on_selector_all(
            SEL_CELL + " .jp-OutputArea-output",
            "(els, needles) => els.map(e => e.textContent).filter(t => needles.some(n => t.includes(n)))",
            list(WIDGET_ERROR_TEXTS))

    # -- widgets
    def widget_cells(self) -> list[int]:
        """Indices of the cells whose outputs hold at least one rendered widget."""
        return self.page.eval_on_selector_all(
            SEL_CELL, "cells => cells.map((c, i) => c.querySelector('.jp-OutputArea .jupyter-widgets') ? i : -1)"
                      ".filter(i => i >= 0)")

    def output_area(self, index: int):
        return self.cells().nth(index).locator(".jp-Cell-outputArea")

    def snapshot(self, index: int) -> dict:
        return self.output_area(index).evaluate(JS_SNAPSHOT)

    def wait_changed(self, index: int, before: dict, timeout_ms: int = 6_000, settle_ms: int = 250) -> bool:
        """Wait until the snapshot of cell ``index`` differs from ``before``, then until it settles.

        Returns False if nothing changed within ``timeout_ms``. Once something
        changed (often the text first, the figure a moment later), waits until
        the snapshot has stayed the same for ``settle_ms`` (at most 5 s more).
        """
        handle = self.output_area(index).element_handle()
        try:
            self.page.wait_for_function(
                f"([area, before]) => {{ const s = ({JS_SNAPSHOT})(area); "
                "return JSON.stringify(s) !== JSON.stringify(before); }",
                arg=[handle, before], timeout=timeout_ms, polling=50)
        except Exception as exc:  # playwright's TimeoutError
            if "Timeout" in type(exc).__name__ or "Timeout" in str(exc):
                return False
            raise
        last, deadline = self.snapshot(index), time.monotonic() + (5 if settle_ms > 0 else 0)
        while time.monotonic() < deadline:
            self.page.wait_for_timeout(settle_ms)
            now = self.snapshot(index)
            if now == last:
                break
            last = now
        return True
