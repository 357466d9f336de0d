"""Kernels forked from a warm Python, for the tests' own nbgrader batches (tests/course_grading.py)
and the notebooks a test runs itself (:func:`notebook_client`).

A fresh ``python -m ipykernel_launcher`` spends about 2 CPU-seconds before a notebook's first line
of its own: importing IPython, ipykernel (its debugger too), numpy, matplotlib (pyplot and the inline
backend) and ipywidgets, and loading the fonts of its first figure. The grading-property batches start about
190 kernels, so the suite paid that some 190 times. Here one process per pytest worker, the
*zygote*, does it once; each kernel is a ``fork`` of it that then runs ipykernel's own launcher
with the argv, environment and folder nbgrader asked for.

What a forked kernel shares with the zygote: the modules of :data:`PRELOAD`, imported before any
notebook code, exactly as a notebook's own first cell would import them, and untouched since.
What it does not share: everything a kernel starts itself (its sockets, its IPython shell and
user namespace, its connection file, its ``sys.argv`` and environment) and the random state
(``random`` and numpy's global generator are reseeded from the OS, as in a new process). What
those modules read from the environment when they were imported, they read from the zygote's,
which is the test process's, as nbgrader's and so its kernels' is; ipykernel's one variable that
nbgrader's side sets per kernel (``JPY_PARENT_PID``) is passed on the kernel's command line.

Only the tests use this. lecture5-grade's kernels each start in a sandbox of their own
(lecture5/grading/sandbox.py), which a fork of one shared process could not be.

Use ``--Execute.kernel_manager_class=tests.zygote.ForkingKernelManager`` with :func:`environ`'s
variables set, or, for a notebook the test process runs itself, :func:`notebook_client`; a command
other than the standard ``python -m ipykernel_launcher`` (another kernel, another interpreter)
starts as usual.
"""

from __future__ import annotations

import atexit
import importlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import uuid
from pathlib import Path

from jupyter_client.manager import AsyncKernelManager
from jupyter_client.provisioning import LocalProvisioner

#: Where the zygote listens (a Unix socket path); set for the nbgrader processes that may use it.
SOCKET_VAR = "L5_TEST_ZYGOTE"
#: What a course kernel imports anyway, in the order a notebook's first cells do.
#: ``ipykernel.debugger`` (debugpy, pydevd: 145 modules) is what every kernel imports as it starts its
#: shell; preloaded, each forked kernel is about a quarter of a CPU-second cheaper (chapter 6's batch:
#: 40.1 -> 34.5 busy CPU-s for 23 kernels, two pairs side by side).
PRELOAD = ("IPython", "ipykernel.kernelapp", "ipykernel.ipkernel", "ipykernel.debugger", "numpy", "matplotlib",
           "matplotlib.pyplot", "matplotlib_inline.backend_inline", "ipywidgets")
_INLINE = "module://matplotlib_inline.backend_inline"   # what ipykernel sets MPLBACKEND to
_ROOT = Path(__file__).resolve().parent.parent


# -- the zygote ---------------------------------------------------------------------------------

def _warm() -> None:
    """Import :data:`PRELOAD` and draw one figure (it loads the fonts); leave no figure open."""
    os.environ.setdefault("MPLBACKEND", _INLINE)
    for name in PRELOAD:
        importlib.import_module(name)
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = plt.figure(figsize=(2, 2))
    fig.add_subplot().plot([0, 1], [0, 1], label="warm")
    fig.legend()
    FigureCanvasAgg(fig).draw()
    plt.close("all")


def _reap(signum, frame) -> None:
    while True:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return


def _kernel(request: dict, fds: list[int]) -> None:
    """In the forked child: become the kernel ``request`` asks for, its stdout and stderr on the
    asking process's (``fds``); never returns."""
    code = 1
    try:
        signal.signal(signal.SIGCHLD, signal.SIG_DFL)
        os.setsid()   # a process group of its own, as jupyter_client's launcher gives a kernel
        os.dup2(os.open(os.devnull, os.O_RDONLY), 0)
        for fd, target in zip(fds, (1, 2)):
            os.dup2(fd, target)
        os.environ.clear()
        os.environ.update(request["env"])
        os.chdir(request["cwd"])
        import random

        import numpy

        random.seed()
        numpy.random.seed()
        if sys.path and sys.path[0] == "":
            del sys.path[0]   # as ipykernel_launcher does: not the zygote's folder
        sys.argv = ["ipykernel_launcher", *request["argv"]]
        if os.environ.get("JPY_PARENT_PID"):
            # ipykernel read this variable when the zygote imported it, from the zygote's environment
            sys.argv.append(f"--IPKernelApp.parent_handle={int(os.environ['JPY_PARENT_PID'])}")
        from ipykernel import kernelapp

        kernelapp.launch_new_instance()
        code = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    except BaseException:  # noqa: BLE001 - a kernel that fails to start says why on stderr
        import traceback

        traceback.print_exc()
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)


def serve(path: str) -> None:
    """Warm up, listen on the Unix socket ``path``, fork one kernel per request; stop when the
    process that started this one is gone."""
    parent = os.getppid()
    _warm()
    signal.signal(signal.SIGCHLD, _reap)
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    server.bind(path)
    server.listen(16)
    server.settimeout(1.0)
    print("ready", flush=True)
    os.dup2(os.open(os.devnull, os.O_WRONLY), 1)   # nobody reads that pipe any more
    while os.getppid() == parent:
        try:
            conn, _ = server.accept()
        except TimeoutError:
            continue
        with conn:
            conn.settimeout(None)
            data, fds, _, _ = socket.recv_fds(conn, 1 << 16, 2)
            while not data.endswith(b"\n"):
                data += conn.recv(1 << 16)
            pid = os.fork()
            if pid == 0:
                server.close()
                conn.close()
                _kernel(json.loads(data), fds)
            for fd in fds:
                os.close(fd)
            conn.sendall(json.dumps({"pid": pid}).encode() + b"\n")


# -- the test process's side --------------------------------------------------------------------

_STARTED: dict[str, str] = {}


#: Set (to anything) to start every kernel as usual, without a zygote: to compare, or to rule it out.
OFF_VAR = "L5_TEST_NO_ZYGOTE"


def environ() -> dict[str, str]:
    """``{SOCKET_VAR: path}`` of this process's zygote, started on first use (a few seconds); the
    zygote stops when this process does. ``{}`` when :data:`OFF_VAR` is set."""
    if os.environ.get(OFF_VAR):
        return {}
    if "path" not in _STARTED:
        folder = tempfile.mkdtemp(prefix="l5-zygote-")
        path = os.path.join(folder, "z")
        proc = subprocess.Popen([sys.executable, "-c", f"from tests.zygote import serve; serve({path!r})"],
                                cwd=_ROOT, stdout=subprocess.PIPE, stdin=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, text=True)
        line = proc.stdout.readline().strip()
        if line != "ready":
            proc.kill()
            raise RuntimeError(f"the kernel zygote did not start (it said {line!r})")
        atexit.register(_stop, proc, folder)
        _STARTED["path"] = path
    return {SOCKET_VAR: _STARTED["path"]}


def _stop(proc, folder) -> None:
    proc.terminate()
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        proc.kill()
    shutil.rmtree(folder, ignore_errors=True)


# -- nbgrader's side: a kernel manager that asks the zygote ----------------------------------------

class _Forked:
    """The part of :class:`subprocess.Popen` that jupyter_client uses, for a kernel the zygote forked
    (its child, which it reaps: here a kernel is running while its pid exists)."""

    stdin = stdout = stderr = None

    def __init__(self, pid: int):
        self.pid, self.returncode = pid, None

    def poll(self):
        if self.returncode is None:
            try:
                os.kill(self.pid, 0)
            except ProcessLookupError:
                self.returncode = 0   # its status went to the zygote
        return self.returncode

    def wait(self, timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() > deadline:
                raise subprocess.TimeoutExpired("forked kernel", timeout)
            time.sleep(0.01)
        return self.returncode

    def send_signal(self, signum):
        if self.poll() is None:
            os.kill(self.pid, signum)

    def terminate(self):
        self.send_signal(signal.SIGTERM)

    def kill(self):
        self.send_signal(signal.SIGKILL)


def forkable(cmd: list[str]) -> bool:
    """Whether ``cmd`` is the standard kernel of this very interpreter (what the zygote can fork)."""
    return (len(cmd) >= 3 and cmd[1:3] == ["-m", "ipykernel_launcher"]
            and os.path.realpath(cmd[0]) == os.path.realpath(sys.executable))


class ForkingProvisioner(LocalProvisioner):
    """jupyter_client's local provisioner, except that the kernel process is forked by the zygote."""

    async def launch_kernel(self, cmd, **kwargs):
        path = os.environ.get(SOCKET_VAR) or _STARTED.get("path")   # nbgrader's, or this process's own
        if not path or not forkable(cmd):
            return await super().launch_kernel(cmd, **kwargs)
        # JPY_PARENT_PID as jupyter_client's launcher sets it (the kernel then prints no banner, and
        # watches its own parent, the zygote)
        env = {**(kwargs.get("env") or os.environ), "JPY_PARENT_PID": str(os.getpid())}
        request = {"argv": list(cmd[3:]), "env": env, "cwd": str(kwargs.get("cwd") or os.getcwd())}
        with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as conn:
            conn.connect(path)
            socket.send_fds(conn, [json.dumps(request).encode() + b"\n"], [1, 2])   # as Popen would inherit them
            pid = json.loads(conn.makefile("rb").readline())["pid"]
        self.process = _Forked(pid)
        self.pid = self.pgid = pid
        self.cwd = request["cwd"]
        return self.connection_info


class ForkingKernelManager(AsyncKernelManager):
    """nbclient's kernel manager with :class:`ForkingProvisioner` in place of the kernelspec's."""

    async def _async_pre_start_kernel(self, **kw):
        if self.provisioner is None:
            self.kernel_id = self.kernel_id or kw.pop("kernel_id", None) or str(uuid.uuid4())
            self.provisioner = ForkingProvisioner(kernel_id=self.kernel_id, kernel_spec=self.kernel_spec,
                                                  parent=self)
        return await super()._async_pre_start_kernel(**kw)


def notebook_client(nb, **kwargs):
    """nbclient's ``NotebookClient(nb, **kwargs)``, whose kernel this process's zygote forks (started on
    first use); with :data:`OFF_VAR` set, a kernel started as usual. The environment a test passes to
    ``execute(env=...)`` is the kernel's, as with a started one."""
    from nbclient import NotebookClient

    if environ():
        kwargs.setdefault("kernel_manager_class", ForkingKernelManager)
    return NotebookClient(nb, **kwargs)
