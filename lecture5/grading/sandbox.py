"""The grading kernel's sandbox: bubblewrap + prlimit, wrapped into a Jupyter kernel spec.

nbgrader starts one kernel per notebook. :func:`install_kernel_spec` writes a kernel
spec named :data:`KERNEL_NAME` whose argv is a small launcher script. The launcher
runs the ordinary ipykernel under

* ``prlimit``: a cap on address space (memory), processes/threads, file size, no core dumps;
* ``bwrap`` (bubblewrap): the whole file system read-only, ``/tmp`` a fresh tmpfs, the
  course, the grader's output folder and the submissions hidden behind empty tmpfs
  mounts, one writable scratch folder, no network (``--unshare-net``), its own PID
  namespace (``--unshare-pid``), killed with its parent (``--die-with-parent``), a
  cleared environment;
* ``setpriv`` (only when the grader runs as root): an unprivileged uid of its own, so that
  root's capabilities, root-only files and other graders' kernels are out of reach and
  the process cap counts only this kernel's processes.

Pitfalls this handles (see docs/ta-guide.md): the TCP transport cannot cross
``--unshare-net``, so the kernel talks over ``ipc`` sockets in a runtime folder that is
bound into the sandbox together with the connection file; ``JPY_PARENT_PID`` is
dropped (under ``--unshare-pid`` the kernel would think its parent died); and the spec
sets ``interrupt_mode: message``, so that a timeout interrupt reaches the kernel
(a signal to the PID of ``prlimit`` would not).
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import sys
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["KERNEL_NAME", "SandboxSettings", "SandboxError", "install_kernel_spec",
           "sandbox_uid", "prepare_scratch", "probe", "missing_tools", "interpreter_paths",
           "mount_plan"]

KERNEL_NAME = "lecture5-sandbox"

_TOOLS = ("bwrap", "prlimit")


class SandboxError(RuntimeError):
    """The sandbox cannot start on this machine."""


@dataclass
class SandboxSettings:
    """What the sandboxed kernel may use.

    Parameters
    ----------
    memory_bytes : address-space cap of the kernel (``prlimit --as``)
    nproc : process/thread cap (``prlimit --nproc``), counted per uid
    fsize_bytes : largest file the kernel may write
    hide : folders made invisible (an empty tmpfs is mounted over each)
    readonly_binds : folders bound back read-only inside hidden ones (the venv, the library)
    """

    memory_bytes: int = 2 * 1024**3
    nproc: int = 128
    fsize_bytes: int = 64 * 1024**2
    hide: list[str] = field(default_factory=list)
    readonly_binds: list[str] = field(default_factory=list)


def missing_tools() -> list[str]:
    """The command-line tools the sandbox needs that are not on PATH."""
    tools = list(_TOOLS) + (["setpriv"] if os.geteuid() == 0 else [])
    return [t for t in tools if shutil.which(t) is None]


def interpreter_paths() -> list[str]:
    """Every folder the kernel's Python needs, resolved: wherever the venv lives (``/tmp`` too).

    The venv (``sys.prefix``), the base interpreter (``sys.base_prefix`` and the folder of
    the file ``sys.executable`` links to), the import path a kernel of this interpreter
    gets (site-packages and what ``.pth`` files add; asked of ``python -I``, so neither the
    current folder nor ``PYTHONPATH`` is in it), and the ``lecture5`` package.
    """
    import subprocess

    import lecture5

    exe = Path(sys.executable).resolve()
    paths = [sys.prefix, sys.base_prefix, exe.parent.parent if exe.parent.name == "bin" else exe.parent,
             *lecture5.__path__]
    try:
        proc = subprocess.run([sys.executable, "-I", "-c", "import json, sys; print(json.dumps(sys.path))"],
                              capture_output=True, text=True, timeout=60, check=True)
        paths += json.loads(proc.stdout)
    except (OSError, subprocess.SubprocessError, ValueError):
        paths += sys.path[1:]  # sys.path[0] is the script's folder or the current one
    out = []
    for path in paths:
        real = Path(path).resolve() if path else None
        if real and real.is_dir() and str(real) not in out:
            out.append(str(real))
    return out


def _inside(path: str, folder: str) -> bool:
    return path == folder or path.startswith(folder.rstrip("/") + "/")


def mount_plan(hide: list[str], binds: list[str]) -> list[tuple[str, str]]:
    """The mounts after ``--ro-bind / /`` and ``--tmpfs /tmp``: ``("tmpfs" | "ro-bind", path)``.

    bwrap applies them in order and a later mount wins, so a folder comes before the
    folders inside it: a venv bound back inside a hidden folder (or inside the fresh
    ``/tmp``) is visible, a hidden folder inside a bound one stays hidden. A bind that
    is visible anyway (outside every hidden folder and ``/tmp``) or that is itself a
    hidden folder is left out, and so is one inside another bind with no hidden folder
    in between.

    Examples
    --------
    >>> mount_plan(["/home/ta", "/srv/out"], ["/tmp/v/venv", "/home/ta/py", "/usr", "/srv/out"])
    [('tmpfs', '/home/ta'), ('tmpfs', '/srv/out'), ('ro-bind', '/home/ta/py'), ('ro-bind', '/tmp/v/venv')]
    >>> mount_plan(["/tmp/x/venv/out"], ["/tmp/x/venv", "/tmp/x/venv/lib", "/tmp/x/venv/out/py"])
    [('ro-bind', '/tmp/x/venv'), ('tmpfs', '/tmp/x/venv/out'), ('ro-bind', '/tmp/x/venv/out/py')]
    """
    hide = sorted(set(hide))
    covered = hide + ["/tmp"]
    binds = {b for b in binds if b not in hide and any(_inside(b, h) for h in covered)}
    binds = sorted(b for b in binds if not any(
        a != b and _inside(b, a) and not any(_inside(h, a) and _inside(b, h) for h in hide)
        for a in binds))
    mounts = [("tmpfs", h) for h in hide] + [("ro-bind", b) for b in binds]
    # parents first; at the same depth a hidden folder last, so that it wins
    return sorted(mounts, key=lambda m: (m[1].rstrip("/").count("/"), m[0] == "tmpfs", m[1]))


def sandbox_uid(worker: int) -> int | None:
    """An unprivileged uid for one worker's kernels (None when the grader is not root)."""
    if os.geteuid() != 0:
        return None
    return 61000 + (os.getpid() * 16 + worker) % 4000


_LAUNCHER = r'''
# Generated by lecture5.grading.sandbox: starts one grading kernel in the sandbox.
# argv[1] is the connection file; L5_SANDBOX_SCRATCH the writable folder, L5_SANDBOX_UID the uid.
import os, sys
S = SETTINGS
conn = os.path.abspath(sys.argv[1])
run = os.path.dirname(conn)
scratch = os.environ["L5_SANDBOX_SCRATCH"]
uid = os.environ.get("L5_SANDBOX_UID", "")
if not any(run.startswith(h.rstrip("/") + "/") for h in S["hide"]):
    sys.exit("lecture5 sandbox: the connection file %s is outside the grader's folders" % conn)
if os.environ.get("L5_SANDBOX_STDERR"):
    fd = os.open(os.environ["L5_SANDBOX_STDERR"], os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o600)
    os.dup2(fd, 2)
    os.dup2(fd, 1)
args = ["prlimit", "--as=%d" % S["memory"], "--nproc=%d" % S["nproc"], "--fsize=%d" % S["fsize"],
        "--core=0", "--", "bwrap", "--ro-bind", "/", "/", "--dev", "/dev", "--proc", "/proc",
        "--perms", "1777", "--tmpfs", "/tmp"]
def parents(path):
    """Folders between a hidden folder and path: create them traversable (bwrap makes them 0700)."""
    out = []
    for hidden in S["hide"] + ["/tmp"]:
        if path.startswith(hidden.rstrip("/") + "/"):
            acc = hidden.rstrip("/")
            for part in path[len(acc) + 1:].split("/")[:-1]:
                acc += "/" + part
                out += ["--perms", "0755", "--dir", acc]
            break
    return out
for kind, path in S["mounts"]:  # in order: a later mount wins (see sandbox.mount_plan)
    args += ["--tmpfs", path] if kind == "tmpfs" else parents(path) + ["--ro-bind", path, path]
for path in (scratch, run):
    args += parents(path)
args += ["--bind", scratch, scratch, "--bind", run, run, "--ro-bind", conn, conn,
         "--unshare-net", "--unshare-pid", "--unshare-ipc", "--unshare-uts", "--die-with-parent",
         "--new-session", "--clearenv"]
env = {"PATH": S["path"], "HOME": "/tmp", "MPLCONFIGDIR": "/tmp/mpl", "MPLBACKEND": "Agg",
       "LANG": "C.UTF-8", "PYTHONNOUSERSITE": "1", "PYTHONDONTWRITEBYTECODE": "1",
       "OPENBLAS_NUM_THREADS": "1", "MALLOC_ARENA_MAX": "2", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
       "NBGRADER_EXECUTION": os.environ.get("NBGRADER_EXECUTION", "autograde")}
for key, value in env.items():
    args += ["--setenv", key, value]
args += ["--chdir", scratch]
if uid:
    os.chown(conn, int(uid), int(uid))
    args += ["setpriv", "--reuid=" + uid, "--regid=" + uid, "--clear-groups", "--inh-caps=-all",
             "--bounding-set=-all", "--no-new-privs", "--"]
args += [S["python"], "-m", "ipykernel_launcher", "-f", conn]
os.execvp(args[0], args)
'''


def _launcher_script(settings: SandboxSettings) -> str:
    nproc = settings.nproc
    if os.geteuid() != 0:
        # Unprivileged: RLIMIT_NPROC counts all of the TA's processes, so leave room for them.
        nproc += sum(1 for p in Path("/proc").iterdir() if p.name.isdigit())
    s = {"memory": settings.memory_bytes, "nproc": nproc, "fsize": settings.fsize_bytes,
         "hide": list(settings.hide), "mounts": mount_plan(settings.hide, settings.readonly_binds),
         "python": sys.executable, "path": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
    return _LAUNCHER.replace("SETTINGS", json.dumps(s), 1)


def install_kernel_spec(data_dir: Path, settings: SandboxSettings) -> Path:
    """Write the sandbox kernel spec under ``data_dir/kernels/``; return its folder.

    Put ``data_dir`` on ``JUPYTER_PATH`` so that jupyter_client finds it.
    """
    spec_dir = Path(data_dir) / "kernels" / KERNEL_NAME
    spec_dir.mkdir(parents=True, exist_ok=True)
    launcher = spec_dir / "launch.py"
    launcher.write_text(_launcher_script(settings), encoding="utf-8")
    spec = {
        "argv": [sys.executable, "-I", "-S", str(launcher), "{connection_file}"],
        "display_name": "Python 3 (lecture5 grading sandbox)",
        "language": "python",
        "interrupt_mode": "message",
        "metadata": {"debugger": False},
    }
    (spec_dir / "kernel.json").write_text(json.dumps(spec, indent=1), encoding="utf-8")
    return spec_dir


def prepare_scratch(path: Path, uid: int | None) -> Path:
    """Create an empty writable scratch folder for one kernel (owned by its sandbox uid)."""
    path = Path(path)
    if path.exists():
        shutil.rmtree(path)
    path.mkdir(parents=True)
    if uid is not None:
        os.chown(path, uid, uid)
    return path


def prepare_runtime(path: Path, uid: int | None) -> Path:
    """The folder for connection files and ipc sockets: the kernel must create sockets there."""
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    if uid is not None:
        os.chown(path, uid, uid)
    os.chmod(path, stat.S_IRWXU)
    return path


_PROBE = r"""
import json, os, socket
r = {"uid": os.getuid()}
try:
    socket.create_connection(("1.1.1.1", 53), timeout=1.0); r["network"] = True
except OSError:
    r["network"] = False
r["hidden_visible"] = [p for p in HIDDEN if os.path.exists(p) and os.listdir(p)]
try:
    open(WRITE_TEST, "w").close(); r["outside_writable"] = True
except OSError:
    r["outside_writable"] = False
print("L5PROBE" + json.dumps(r))
"""


def probe(data_dir: Path, runtime: Path, scratch: Path, uid: int | None,
          hidden: list[str], write_test: str, timeout: float = 30.0) -> dict:
    """Start one sandboxed kernel, check its walls, shut it down.

    Raises :class:`SandboxError` with a readable reason if the kernel does not start,
    or if it can reach the network, see a hidden folder or write outside its scratch.
    """
    from jupyter_client.manager import KernelManager

    missing = missing_tools()
    if missing:
        raise SandboxError(f"missing tools: {', '.join(missing)} (Debian: apt-get install "
                           "bubblewrap util-linux)")
    os.environ["JUPYTER_PATH"] = str(data_dir) + os.pathsep + os.environ.get("JUPYTER_PATH", "")
    stderr_log = Path(runtime) / "probe-kernel.log"
    if stderr_log.exists():
        stderr_log.unlink()
    env = dict(os.environ, L5_SANDBOX_SCRATCH=str(scratch), L5_SANDBOX_STDERR=str(stderr_log))
    if uid is not None:
        env["L5_SANDBOX_UID"] = str(uid)
    km = KernelManager(kernel_name=KERNEL_NAME, transport="ipc", ip=str(Path(runtime) / "probe"))
    km.connection_file = str(Path(runtime) / "probe-kernel.json")
    try:
        km.start_kernel(env=env, cwd=str(scratch))
    except Exception as exc:  # noqa: BLE001 — any failure to start is a refusal
        raise SandboxError(f"the sandboxed kernel could not start: {exc}") from exc
    kc = km.client()
    try:
        kc.start_channels()
        _wait_ready(km, kc, stderr_log, timeout)
        code = f"HIDDEN = {hidden!r}\nWRITE_TEST = {write_test!r}\n" + _PROBE
        out = []
        reply = kc.execute_interactive(
            code, timeout=timeout,
            output_hook=lambda m: out.append(m["content"].get("text", "")) if m["msg_type"] == "stream" else None)
        text = "".join(out)
        if reply["content"]["status"] != "ok" or "L5PROBE" not in text:
            raise SandboxError(f"the sandbox probe failed: {reply['content'].get('evalue', text)}")
        result = json.loads(text.split("L5PROBE", 1)[1].splitlines()[0])
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)
    _judge(result, uid, write_test)
    return result


def _wait_ready(km, kc, stderr_log: Path, timeout: float) -> None:
    """Until the kernel answers; :class:`SandboxError` (with its last stderr lines) if it exits or hangs."""
    import time

    deadline = time.monotonic() + timeout
    while True:
        try:
            kc.wait_for_ready(timeout=2)
            return
        except Exception as exc:  # noqa: BLE001
            if not km.is_alive():
                tail = stderr_log.read_text(errors="replace").strip().splitlines()[-3:] \
                    if stderr_log.exists() else []
                raise SandboxError("the sandboxed kernel exited at once: "
                                   + (" / ".join(tail) or "no error output")) from exc
            if time.monotonic() > deadline:
                raise SandboxError(f"the sandboxed kernel did not answer within {timeout:.0f} s") from exc


def _judge(result: dict, uid: int | None, write_test: str) -> None:
    """:class:`SandboxError` naming every wall the probe found open."""
    problems = []
    if result["network"]:
        problems.append("the kernel can reach the network")
    if result["hidden_visible"]:
        problems.append(f"the kernel can see {result['hidden_visible']}")
    if result["outside_writable"]:
        problems.append(f"the kernel can write {write_test}")
    if uid is not None and result["uid"] != uid:
        problems.append(f"the kernel runs as uid {result['uid']}, not {uid}")
    if problems:
        raise SandboxError("the sandbox leaks: " + "; ".join(problems))
