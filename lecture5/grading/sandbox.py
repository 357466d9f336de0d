"""The grading kernel's sandbox: bubblewrap + prlimit, wrapped into a Jupyter kernel spec.

nbgrader starts one kernel per notebook. :func:`install_kernel_spec` writes a kernel
spec named :data:`KERNEL_NAME` whose argv is a small launcher script. The launcher
runs the ordinary ipykernel under

* ``prlimit``: a cap on address space (memory), processes/threads, file size, no core dumps;
* ``bwrap`` (bubblewrap) with an **allowlist** of mounts (:func:`mount_plan`): the kernel's
  root is an empty, read-only tmpfs into which only these are mounted: the system folders
  a Python needs (``/usr`` and the ``/bin``, ``/lib*``, ``/sbin`` links or folders, a few
  files of ``/etc``: :func:`system_paths`), read-only; the interpreter, the venv and the
  ``lecture5`` package (:func:`interpreter_paths`), read-only; ``/dev``, ``/proc`` and a
  fresh ``/tmp``; the kernel's own scratch folder and its own runtime folder (connection
  file, ipc sockets), read-write. Nothing else of the host exists inside: not the grader's
  output folder, not the course, not the submissions, not other courses or ``/var/tmp``.
  No network (``--unshare-net``), its own PID, IPC and UTS namespaces, killed with its
  parent (``--die-with-parent``), a cleared environment;
* ``setpriv`` (only when the grader runs as root): an unprivileged uid of its own, so that
  root's capabilities, root-only files and other graders' kernels are out of reach and
  the process cap counts only this kernel's processes.

The launcher reads three variables of its environment (:data:`SCRATCH_VAR`, :data:`UID_VAR`,
:data:`STDERR_VAR`; :func:`set_kernel_env` sets them), and passes one through to the kernel, whose
environment it otherwise clears: :data:`STUDENT_VAR`, the id of the student being graded. :mod:`lecture5.grading.probe` starts
kernels of this spec from the host and checks their walls.

Every kernel gets a runtime folder of its own (:func:`prepare_runtime`, fresh, 0700, owned
by the sandbox uid); the launcher refuses to start a kernel whose runtime folder holds
anything besides its connection file, so no kernel sees what an earlier one left.

Pitfalls this handles (see docs/ta-guide.md): the TCP transport cannot cross
``--unshare-net``, so the kernel talks over ``ipc`` sockets in its runtime folder, which
is bound into the sandbox at the same path; ``JPY_PARENT_PID`` is dropped (under
``--unshare-pid`` the kernel would think its parent died); and the spec sets
``interrupt_mode: message``, so that a timeout interrupt reaches the kernel (a signal to
the PID of ``prlimit`` would not).
"""

from __future__ import annotations

import inspect
import json
import os
import shutil
import stat
import sys
from dataclasses import dataclass, field
from pathlib import Path

from .fontlist import build_font_list
from .settings import GradingSettings

__all__ = ["KERNEL_NAME", "KERNEL_MAIN", "SCRATCH_VAR", "UID_VAR", "STDERR_VAR", "STUDENT_VAR", "MPL_DIR",
           "SandboxSettings", "SandboxError", "install_kernel_spec", "sandbox_uid", "prepare_scratch",
           "prepare_runtime", "missing_tools", "interpreter_paths", "system_paths", "mount_plan", "bwrap_args",
           "set_kernel_env"]

KERNEL_NAME = "lecture5-sandbox"

# The launcher's environment protocol: what the grader sets for each kernel it starts.
#: The kernel's one writable folder (required).
SCRATCH_VAR = "L5_SANDBOX_SCRATCH"
#: The unprivileged uid the kernel runs as (only when the grader is root; else unset).
UID_VAR = "L5_SANDBOX_UID"
#: A file the kernel's stdout and stderr are appended to (optional).
STDERR_VAR = "L5_SANDBOX_STDERR"
#: The submitting student's id, passed through to the kernel (the launcher clears everything else):
#: the personal items (:mod:`lecture5.personal`) of the kernel print that student's numbers.
STUDENT_VAR = "LECTURE5_STUDENT"

#: The kernel's matplotlib folder (``MPLCONFIGDIR``), in its fresh ``/tmp``. The launcher puts a copy
#: of the font list (:func:`lecture5.grading.fontlist.build_font_list`) there, so that no kernel scans
#: the system's fonts again.
MPL_DIR = "/tmp/mpl"

#: What the sandboxed Python runs: ipykernel's own launcher (``python -m ipykernel_launcher``), except
#: that debugpy cannot be imported. Every kernel imports debugpy and pydevd (145 modules: 145 ms of a
#: sandboxed kernel's CPU, benchmarks/bench_kernels.py) as it starts its shell, for a debugger nobody
#: opens in a grading kernel.
KERNEL_MAIN = ("import sys\nsys.modules['debugpy'] = None\nif sys.path and sys.path[0] == '':\n    del sys.path[0]\n"
               "from ipykernel import kernelapp\nkernelapp.launch_new_instance()")

_TOOLS = ("bwrap", "prlimit")

#: The system folders a Python needs, where present (folders, or symlinks on merged-/usr systems).
SYSTEM_DIRS = ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32")

#: What of ``/etc`` Python, numpy and matplotlib use (found by trying): the loader's cache,
#: the time zone, fontconfig's configuration (matplotlib runs ``fc-list``), mimetypes,
#: ``localhost``. Not ``passwd``: the sandbox uid has no entry there anyway.
ETC_FILES = ("ld.so.cache", "ld.so.conf", "ld.so.conf.d", "localtime", "timezone", "fonts",
             "mime.types", "hosts", "nsswitch.conf")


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
    readonly : folders (or files) bound read-only: the venv, the interpreter, the library
        (:func:`interpreter_paths`); the system folders (:func:`system_paths`) are added
    protected : the grader's folders (its output, the course, the submissions, home): a
        read-only path that is or holds one of them is never bound, and a kernel's scratch
        and runtime folders must lie inside one of them
    """

    memory_bytes: int = GradingSettings.memory_bytes
    nproc: int = GradingSettings.nproc
    fsize_bytes: int = 64 * 1024**2
    readonly: list[str] = field(default_factory=list)
    protected: list[str] = field(default_factory=list)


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


def system_paths() -> tuple[list[str], dict[str, str]]:
    """``(readonly, symlinks)``: the system folders and ``/etc`` files of this host, as present.

    A folder or file is bound read-only; a symlink (``/bin -> usr/bin`` on merged-/usr
    Debian, ``/etc/localtime -> /usr/share/zoneinfo/…``) is made the same symlink inside,
    and what it points to is bound too (:func:`mount_plan` drops that when ``/usr`` holds it).
    """
    readonly, links = [], {}
    for path in SYSTEM_DIRS + tuple("/etc/" + name for name in ETC_FILES):
        if os.path.islink(path):
            target = os.path.realpath(path)
            if os.path.exists(target):
                links[path] = os.readlink(path)
                readonly.append(target)
        elif os.path.exists(path):
            readonly.append(path)
    return readonly, links


def _inside(path: str, folder: str) -> bool:
    """``path`` is ``folder`` or lies inside it."""
    return path == folder or folder == "/" or path.startswith(folder.rstrip("/") + "/")


def _clean(path: str) -> str:
    """``path`` without a trailing ``/`` (``/`` itself stays)."""
    return path.rstrip("/") or "/"


def _readonly_mounts(readonly, writable, protected, special) -> set[str]:
    """The read-only paths :func:`mount_plan` binds: never ``/``, a protected folder's parent,
    a special folder, nor a path already visible through another read-only one (with no
    writable folder in between)."""
    ro = {_clean(r) for r in readonly}
    ro = {r for r in ro if r != "/" and r not in writable
          and not any(_inside(p, r) for p in protected) and not any(_inside(s, r) for s in special)
          and not _inside(r, "/dev") and not _inside(r, "/proc")}
    return {r for r in ro if not any(o != r and _inside(r, o) and not any(
        _inside(r, w) and _inside(w, o) for w in writable) for o in ro)}


def mount_plan(readonly, writable=(), symlinks=None, protected=()) -> list[tuple[str, ...]]:
    """What bwrap mounts, in order, into an empty root: the sandbox's whole file system.

    ``readonly`` paths are bound read-only, ``writable`` ones read-write, each at its own
    path; ``symlinks`` (link → target) are created; ``/dev``, ``/proc`` and a fresh
    ``/tmp`` are always there, and nothing else. A folder comes before the paths inside
    it (a later mount wins), the folders that lead to a mount are created empty
    (``("dir", path)``, 0755), and the root is made read-only last. A read-only path
    inside another one is left out, and so is ``/`` and any read-only path that is or
    holds a ``protected`` folder (a ``.pth`` line naming the repository, say): the
    folders inside it that are needed are bound on their own. A writable path that is
    or holds a protected folder raises :class:`ValueError`.

    Examples
    --------
    >>> mount_plan(["/usr", "/usr/lib/python3", "/srv/course/.venv", "/srv/course"],
    ...            ["/srv/out/work/w0/scratch/alice"], {"/bin": "usr/bin"}, ["/srv/course", "/srv/out"])
    ... # doctest: +NORMALIZE_WHITESPACE
    [('dev', '/dev'), ('proc', '/proc'), ('tmpfs', '/tmp'), ('symlink', 'usr/bin', '/bin'),
     ('ro-bind', '/usr'), ('dir', '/srv'), ('dir', '/srv/course'), ('ro-bind', '/srv/course/.venv'),
     ('dir', '/srv/out'), ('dir', '/srv/out/work'), ('dir', '/srv/out/work/w0'),
     ('dir', '/srv/out/work/w0/scratch'), ('bind', '/srv/out/work/w0/scratch/alice'),
     ('remount-ro', '/')]
    >>> mount_plan(["/tmp/v/venv", "/tmp/v/venv/out/k1/kernel.json", "/"], ["/tmp/v/venv/out/k1"])
    ... # doctest: +NORMALIZE_WHITESPACE
    [('dev', '/dev'), ('proc', '/proc'), ('tmpfs', '/tmp'), ('dir', '/tmp/v'), ('ro-bind', '/tmp/v/venv'),
     ('bind', '/tmp/v/venv/out/k1'), ('ro-bind', '/tmp/v/venv/out/k1/kernel.json'), ('remount-ro', '/')]
    >>> mount_plan([], ["/srv/out"], protected=["/srv/out/work"])
    Traceback (most recent call last):
    ...
    ValueError: the writable folder /srv/out would expose /srv/out/work
    """
    special = ("/dev", "/proc", "/tmp")
    protected = sorted({_clean(p) for p in protected} - {"/"})
    writable = sorted({_clean(w) for w in writable})
    for w in writable:
        exposed = [p for p in protected if _inside(p, w)] + [s for s in special if _inside(s, w)]
        if exposed:
            raise ValueError(f"the writable folder {w} would expose {exposed[0]}")
    plan = [("dev", "/dev"), ("proc", "/proc"), ("tmpfs", "/tmp")]
    made, bound = {"/", *special}, []
    mounts = [("ro-bind", r) for r in _readonly_mounts(readonly, writable, protected, special)]
    mounts += [("bind", w) for w in writable]
    mounts += [("symlink", target, _clean(link)) for link, target in (symlinks or {}).items()]
    for op in sorted(mounts, key=lambda m: (m[-1].count("/"), m[-1])):
        folder = ""
        for part in op[-1].split("/")[1:-1]:
            folder += "/" + part
            if folder not in made and not any(_inside(folder, b) for b in bound):
                plan.append(("dir", folder))
                made.add(folder)
        plan.append(op)
        made.add(op[-1])
        if op[0] != "symlink":
            bound.append(op[-1])
    return plan + [("remount-ro", "/")]


def bwrap_args(plan) -> list[str]:
    """The bwrap options of a :func:`mount_plan`.

    Examples
    --------
    >>> bwrap_args([("symlink", "usr/bin", "/bin"), ("tmpfs", "/tmp"), ("dir", "/srv"),
    ...             ("ro-bind", "/srv/venv"), ("bind", "/srv/out"), ("remount-ro", "/")])
    ... # doctest: +NORMALIZE_WHITESPACE
    ['--symlink', 'usr/bin', '/bin', '--perms', '1777', '--tmpfs', '/tmp', '--perms', '0755', '--dir', '/srv',
     '--ro-bind', '/srv/venv', '/srv/venv', '--bind', '/srv/out', '/srv/out', '--remount-ro', '/']
    """
    args = []
    for op in plan:
        kind, path = op[0], op[-1]
        if kind in ("ro-bind", "bind"):
            args += ["--" + kind, path, path]
        elif kind == "symlink":
            args += ["--symlink", op[1], path]
        elif kind == "dir":  # bwrap would make it 0700: the sandbox uid could not pass through
            args += ["--perms", "0755", "--dir", path]
        elif kind == "tmpfs":
            args += ["--perms", "1777", "--tmpfs", path]
        elif kind in ("dev", "proc", "remount-ro"):
            args += ["--" + kind, path]
        else:
            raise ValueError(f"unknown mount {op!r}")
    return args


def set_kernel_env(env, scratch, uid: int | None, stderr=None, student: str | None = None):
    """Set the launcher's variables for one kernel in ``env`` (``os.environ`` or a copy); return it.

    ``student`` (the id being graded) becomes :data:`STUDENT_VAR`, which the launcher passes on.

    Examples
    --------
    >>> env = set_kernel_env({"PATH": "/usr/bin", UID_VAR: "61001"}, "/srv/out/work/w0/scratch/alice", None)
    >>> sorted(env.items())
    [('L5_SANDBOX_SCRATCH', '/srv/out/work/w0/scratch/alice'), ('PATH', '/usr/bin')]
    """
    for var in (SCRATCH_VAR, UID_VAR, STDERR_VAR) + ((STUDENT_VAR,) if student is not None else ()):
        env.pop(var, None)
    if student is not None:
        env[STUDENT_VAR] = str(student)
    env[SCRATCH_VAR] = str(scratch)
    if uid is not None:
        env[UID_VAR] = str(uid)
    if stderr is not None:
        env[STDERR_VAR] = str(stderr)
    return env


def sandbox_uid(worker: int) -> int | None:
    """An unprivileged uid for one worker's kernels (None when the grader is not root)."""
    if os.geteuid() != 0:
        return None
    return 61000 + (os.getpid() * 16 + worker) % 4000


_LAUNCHER = r'''
# Generated by lecture5.grading.sandbox: starts one grading kernel in the sandbox.
# argv[1] is the connection file, alone in the kernel's own runtime folder; the environment
# names the writable folder (SCRATCH_VAR), the uid (UID_VAR) and the log (STDERR_VAR).
# The constants and functions are copies of lecture5.grading.sandbox's.
from __future__ import annotations
import os, sys
S = SETTINGS
CONSTANTS
FUNCTIONS
conn = os.path.realpath(sys.argv[1])
run = os.path.dirname(conn)
scratch = os.path.realpath(os.environ[SCRATCH_VAR])
uid = os.environ.get(UID_VAR, "")
for what, path in (("connection file", conn), ("scratch folder", scratch)):
    if not any(_inside(path, p) and path != p for p in S["protected"]):
        sys.exit("lecture5 sandbox: the %s %s is outside the grader's folders" % (what, path))
if sorted(os.listdir(run)) != [os.path.basename(conn)]:
    sys.exit("lecture5 sandbox: the runtime folder %s holds more than this kernel's connection file" % run)
try:
    plan = mount_plan(S["readonly"] + [conn], [scratch, run], S["symlinks"], S["protected"])
except ValueError as exc:
    sys.exit("lecture5 sandbox: %s" % exc)
if os.environ.get(STDERR_VAR):
    fd = os.open(os.environ[STDERR_VAR], os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o600)
    os.dup2(fd, 2)
    os.dup2(fd, 1)
args = ["prlimit", "--as=%d" % S["memory"], "--nproc=%d" % S["nproc"], "--fsize=%d" % S["fsize"],
        "--core=0", "--", "bwrap"] + bwrap_args(plan)
if S.get("fontlist"):
    # a copy in the kernel's own MPL_DIR (writable, as matplotlib wants it), not a bind of the file
    fd = os.open(S["fontlist"], os.O_RDONLY)
    os.set_inheritable(fd, True)
    args += ["--perms", "1777", "--dir", MPL_DIR, "--perms", "0644", "--file", str(fd),
             MPL_DIR + "/" + os.path.basename(S["fontlist"])]
args += ["--unshare-net", "--unshare-pid", "--unshare-ipc", "--unshare-uts", "--hostname", "lecture5",
         "--die-with-parent", "--new-session", "--clearenv"]
env = {"PATH": S["path"], "HOME": "/tmp", "MPLCONFIGDIR": MPL_DIR, "MPLBACKEND": "Agg",
       "LANG": "C.UTF-8", "PYTHONNOUSERSITE": "1", "PYTHONDONTWRITEBYTECODE": "1",
       "OPENBLAS_NUM_THREADS": "1", "MALLOC_ARENA_MAX": "2", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
       "NBGRADER_EXECUTION": os.environ.get("NBGRADER_EXECUTION", "autograde")}
if os.environ.get(STUDENT_VAR):
    env[STUDENT_VAR] = os.environ[STUDENT_VAR]
for key, value in env.items():
    args += ["--setenv", key, value]
args += ["--chdir", scratch]
if uid:
    os.chown(conn, int(uid), int(uid))
    args += ["setpriv", "--reuid=" + uid, "--regid=" + uid, "--clear-groups", "--inh-caps=-all",
             "--bounding-set=-all", "--no-new-privs", "--"]
args += [S["python"], "-c", KERNEL_MAIN, "-f", conn]
os.execvp(args[0], args)
'''


def _launcher_settings(settings: SandboxSettings) -> dict:
    """What the launcher and the probe read: limits, the read-only paths, links and protected folders."""
    nproc = settings.nproc
    if os.geteuid() != 0:
        # Unprivileged: RLIMIT_NPROC counts all of the TA's processes, so leave room for them.
        nproc += sum(1 for p in Path("/proc").iterdir() if p.name.isdigit())
    system, links = system_paths()
    protected = sorted({str(Path(p).resolve()) for p in settings.protected} - {"/"})
    return {"memory": settings.memory_bytes, "nproc": nproc, "fsize": settings.fsize_bytes,
            "readonly": system + [str(Path(p).resolve()) for p in settings.readonly],
            "symlinks": links, "protected": protected,
            "python": sys.executable, "path": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}


def _launcher_script(s: dict) -> str:
    functions = "\n\n".join(inspect.getsource(f) for f in (_inside, _clean, _readonly_mounts, mount_plan,
                                                            bwrap_args))
    constants = "\n".join(f"{name} = {value!r}" for name, value in
                          (("SCRATCH_VAR", SCRATCH_VAR), ("UID_VAR", UID_VAR), ("STDERR_VAR", STDERR_VAR),
                           ("STUDENT_VAR", STUDENT_VAR), ("MPL_DIR", MPL_DIR), ("KERNEL_MAIN", KERNEL_MAIN)))
    # repr, not JSON: the settings become Python source, where JSON's null, true and false are no names
    return (_LAUNCHER.replace("SETTINGS", repr(s), 1).replace("CONSTANTS", constants, 1)
            .replace("FUNCTIONS", functions, 1))


def install_kernel_spec(data_dir: Path, settings: SandboxSettings) -> Path:
    """Write the sandbox kernel spec under ``data_dir/kernels/``; return its folder.

    Put ``data_dir`` on ``JUPYTER_PATH`` so that jupyter_client finds it. The folder also
    holds ``sandbox.json``, the launcher's settings (the probe reads what is bound from it).
    """
    spec_dir = Path(data_dir) / "kernels" / KERNEL_NAME
    spec_dir.mkdir(parents=True, exist_ok=True)
    s = _launcher_settings(settings)
    fontlist = build_font_list(spec_dir / "mpl", s["path"])
    if fontlist is not None:
        s["fontlist"] = str(fontlist)
    launcher = spec_dir / "launch.py"
    launcher.write_text(_launcher_script(s), encoding="utf-8")
    (spec_dir / "sandbox.json").write_text(json.dumps(s, indent=1), encoding="utf-8")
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
    """A fresh runtime folder for one kernel (its connection file and ipc sockets): empty,
    0700, owned by the sandbox uid, since the kernel creates its sockets there. Remove it
    once the kernel has stopped; the launcher refuses a runtime folder that holds anything
    but the kernel's connection file."""
    path = Path(path)
    if path.exists():
        shutil.rmtree(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.mkdir(mode=stat.S_IRWXU)
    if uid is not None:
        os.chown(path, uid, uid)
    os.chmod(path, stat.S_IRWXU)
    return path
