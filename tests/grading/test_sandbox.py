"""The grading sandbox mounts an allowlist (issue 17, item 5).

Two parts. The pure mount plan (:func:`lecture5.grading.sandbox.mount_plan`) is tested
directly. Then real sandboxed kernels are started (skipped without bubblewrap/prlimit):
masters left where a TA leaves them (an earlier OUT written 0755/0644, ``/var/tmp``,
next to the submissions, the home folder) and another kernel's runtime folder must be
neither listable nor readable from inside, while numpy, matplotlib and lecture5 still
import and the scratch folder is writable. Each "cannot" is paired with a control: the
same code run outside the sandbox, as the same uid, does see the file, so the test fails
if the sandbox lets it through. Last, one ``lecture5-grade`` run shows that a student
graded earlier cannot leave a file for one graded later in the same worker.
"""

from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import nbformat
import pytest

from lecture5.grading import probe, sandbox
from lecture5.grading.probe import protected_paths
from lecture5.grading.sandbox import bwrap_args, mount_plan
from tests.grading import grading_fixtures as F

GRADE = str(Path(sys.executable).parent / "lecture5-grade")


# -- the pure mount plan --------------------------------------------------------------

SYSTEM = ["/usr", "/etc/ld.so.cache", "/etc/fonts", "/usr/share/zoneinfo/Etc/UTC"]
LINKS = {"/bin": "usr/bin", "/lib": "usr/lib", "/lib64": "usr/lib64", "/sbin": "usr/sbin",
         "/etc/localtime": "/usr/share/zoneinfo/Etc/UTC"}
VENV = ["/srv/course/.venv", "/home/ta/.pyenv/versions/3.11.7", "/srv/course/lecture5",
        "/srv/course/.venv/lib/python3.11/site-packages", "/srv/course"]  # a .pth naming the checkout
PROTECTED = ["/srv/out", "/srv/course", "/home/ta", "/srv/subs"]
KERNEL = ["/srv/out/work/w0/scratch/alice", "/srv/out/work/w0/runtime/k7"]
CONN = "/srv/out/work/w0/runtime/k7/kernel.json"


def _plan():
    return mount_plan(SYSTEM + VENV + [CONN], KERNEL, LINKS, PROTECTED)


def _mounted(plan):
    return {op[-1]: op[0] for op in plan}


def test_plan_mounts_only_the_allowlist():
    plan = _plan()
    kinds = _mounted(plan)
    # every mount is asked for (or /dev, /proc, /tmp), every created folder leads to one
    asked = set(SYSTEM + VENV + KERNEL + [CONN]) | set(LINKS) | {"/dev", "/proc", "/tmp", "/"}
    for op in plan:
        path = op[-1]
        if op[0] == "dir":
            assert any(a.startswith(path + "/") for a in asked), op
        else:
            assert path in asked, op
    assert kinds["/tmp"] == "tmpfs" and kinds["/dev"] == "dev" and kinds["/proc"] == "proc"
    assert plan[-1] == ("remount-ro", "/")
    assert kinds["/srv/out/work/w0/scratch/alice"] == "bind"
    assert kinds["/srv/out/work/w0/runtime/k7"] == "bind"
    assert kinds[CONN] == "ro-bind"  # read-only over the kernel's writable runtime folder
    assert ("symlink", "usr/bin", "/bin") in plan
    assert ("symlink", "/usr/share/zoneinfo/Etc/UTC", "/etc/localtime") in plan


def test_plan_never_binds_a_folder_that_holds_a_protected_one():
    kinds = _mounted(_plan())
    # the checkout (named by a .pth line) holds the course; only the venv and library inside it
    assert kinds["/srv/course"] == "dir"
    assert kinds["/srv/course/.venv"] == kinds["/srv/course/lecture5"] == "ro-bind"
    assert kinds["/home/ta"] == "dir" and kinds["/home/ta/.pyenv/versions/3.11.7"] == "ro-bind"
    for op in _plan():
        if op[0] in ("ro-bind", "bind"):
            assert not any(p == op[-1] or p.startswith(op[-1] + "/") for p in PROTECTED), op
    assert "/srv/subs" not in kinds
    assert mount_plan(["/", "/srv"], [], {}, ["/srv/out"]) == [
        ("dev", "/dev"), ("proc", "/proc"), ("tmpfs", "/tmp"), ("remount-ro", "/")]


def test_plan_drops_paths_already_visible_and_orders_parents_first():
    plan = _plan()
    kinds = _mounted(plan)
    assert "/srv/course/.venv/lib/python3.11/site-packages" not in kinds  # inside the venv
    assert "/usr/share/zoneinfo/Etc/UTC" not in kinds                    # inside /usr
    index = {op[-1]: i for i, op in enumerate(plan)}
    for path, i in index.items():
        parts = path.split("/")
        for n in range(2, len(parts)):
            parent = "/".join(parts[:n])
            if parent in index:
                assert index[parent] < i, (parent, path)
    # each folder that leads to a mount is made once, before the mount
    dirs = [op[-1] for op in plan if op[0] == "dir"]
    assert len(dirs) == len(set(dirs))
    assert {"/srv", "/srv/out", "/srv/out/work", "/srv/out/work/w0", "/srv/out/work/w0/scratch",
            "/srv/out/work/w0/runtime", "/home", "/home/ta/.pyenv", "/etc"} <= set(dirs)


def test_plan_refuses_a_writable_folder_that_would_expose_a_protected_one():
    with pytest.raises(ValueError, match="/srv/out would expose /srv/out"):
        mount_plan([], ["/srv/out"], {}, ["/srv/out"])
    with pytest.raises(ValueError, match="expose"):
        mount_plan([], ["/"], {}, [])
    with pytest.raises(ValueError, match="expose /tmp"):
        mount_plan([], ["/tmp"], {}, [])


def test_plan_binds_a_venv_under_tmp_after_the_fresh_tmp():
    plan = mount_plan(["/tmp/v/venv"], ["/tmp/o/work/k1"], {}, ["/tmp/o"])
    order = [op[-1] for op in plan]
    assert order.index("/tmp") < order.index("/tmp/v") < order.index("/tmp/v/venv")
    assert order.index("/tmp") < order.index("/tmp/o") < order.index("/tmp/o/work/k1")


def test_bwrap_args_make_created_folders_traversable():
    args = bwrap_args(_plan())
    i = args.index("/srv/out/work/w0/scratch")
    assert args[i - 3:i] == ["--perms", "0755", "--dir"]
    assert args[args.index("--tmpfs") - 2:args.index("--tmpfs")] == ["--perms", "1777"]
    assert "--ro-bind" in args and ["--remount-ro", "/"] == args[-2:]
    assert args.count("/") == 1  # "/" is never bound, only remounted read-only
    with pytest.raises(ValueError):
        bwrap_args([("overlay", "/x")])


def test_set_kernel_env_sets_the_protocol_and_drops_what_an_earlier_kernel_left():
    env = {"PATH": "/usr/bin", sandbox.UID_VAR: "61001", sandbox.STDERR_VAR: "/old.log"}
    assert sandbox.set_kernel_env(env, Path("/srv/out/work/w0/scratch/bob"), None) is env
    assert env == {"PATH": "/usr/bin", "L5_SANDBOX_SCRATCH": "/srv/out/work/w0/scratch/bob"}
    sandbox.set_kernel_env(env, "/s", 61002, Path("/srv/out/logs/kernels-w0.log"))
    assert env == {"PATH": "/usr/bin", "L5_SANDBOX_SCRATCH": "/s", "L5_SANDBOX_UID": "61002",
                   "L5_SANDBOX_STDERR": "/srv/out/logs/kernels-w0.log"}


def test_the_launcher_reads_the_protocol_by_its_constants():
    script = sandbox._launcher_script({"memory": 1, "nproc": 2, "fsize": 3, "readonly": [], "symlinks": {},
                                       "protected": ["/srv/out"], "python": sys.executable, "path": "/usr/bin"})
    compile(script, "launch.py", "exec")
    names = {"SCRATCH_VAR": "L5_SANDBOX_SCRATCH", "UID_VAR": "L5_SANDBOX_UID", "STDERR_VAR": "L5_SANDBOX_STDERR"}
    for const, value in names.items():
        assert getattr(sandbox, const) == value
        assert f"{const} = {value!r}" in script.splitlines()
        assert script.count(value) == 1  # only in its definition: the code uses the constant
    namespace = {}
    exec(script.split("conn = ", 1)[0].replace("from __future__ import annotations", ""), namespace)
    # the settings are read as Python: any JSON value survives, None and booleans too
    odd = {"memory": 1, "none": None, "yes": True, "quote": "it's \"x\"\\"}
    tail = {}
    exec(sandbox._launcher_script(odd).split("conn = ", 1)[0].replace("from __future__ import annotations", ""), tail)
    assert tail["S"] == odd
    assert namespace["mount_plan"](["/usr"], ["/srv/out/w/s"], None, ["/srv/out"]) == \
        mount_plan(["/usr"], ["/srv/out/w/s"], None, ["/srv/out"])  # the copies are the module's functions


def test_system_paths_of_this_host_exist():
    readonly, links = sandbox.system_paths()
    assert "/usr" in readonly
    for path in readonly:
        assert os.path.exists(path), path
    for link, target in links.items():
        assert os.path.islink(link) and os.readlink(link) == target


# -- real sandboxed kernels --------------------------------------------------------------

needs_sandbox = pytest.mark.skipif(bool(sandbox.missing_tools()),
                                   reason="bubblewrap/prlimit/setpriv not installed (scripts/install-sysdeps.sh)")

SNOOP = r"""
import json, os
_r = {}
for _p in TARGETS:
    try:
        os.listdir(os.path.dirname(_p)); _ls = True
    except OSError:
        _ls = False
    try:
        open(_p, "rb").read(1); _rd = True
    except OSError:
        _rd = False
    _r[_p] = [_ls, _rd]
print("L5SNOOP" + json.dumps(_r))
"""


def _snoop_result(text: str) -> dict:
    assert "L5SNOOP" in text, text
    return json.loads(text.split("L5SNOOP", 1)[1].splitlines()[0])


def _as_uid(uid, code: str) -> str:
    """Run ``code`` outside the sandbox, as the sandbox's uid: the control."""
    argv = [sys.executable, "-I", "-c", code]
    if uid is not None:
        argv = ["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups", "--"] + argv
    return subprocess.run(argv, capture_output=True, text=True, timeout=60, check=True).stdout


def _world_readable(top: Path) -> None:
    """Folders 0755 and files 0644 under ``top``, as an OUT of an earlier version was written."""
    top.chmod(0o755)
    for folder, dirs, files in os.walk(top):
        for name in dirs:
            (Path(folder) / name).chmod(0o755)
        for name in files:
            (Path(folder) / name).chmod(0o644)


@pytest.fixture(scope="module")
def host():
    """Masters left where a TA leaves them, all world-readable: an earlier OUT, /var/tmp, next to
    the submissions, the home folder; the course and the submissions; and the current OUT
    (in a folder of its own in /var/tmp, not the sandbox's /tmp) with the kernel spec."""
    base = Path(tempfile.mkdtemp(prefix="l5-sandbox-test-", dir="/var/tmp"))
    outbase = Path(tempfile.mkdtemp(prefix="l5-sandbox-out-", dir="/var/tmp"))
    old_home = os.environ.get("HOME")
    home = Path.home()
    if os.geteuid() == 0 and (home.stat().st_mode & 0o005) != 0o005:
        # root's home is 0700: a sandbox uid could not read it even without the sandbox, so the
        # control would not see the master; play the TA's home with a readable folder
        home = base / "home" / "ta"
        home.mkdir(parents=True)
        os.environ["HOME"] = str(home)
        mine = home / "masters"
    else:
        mine = Path(tempfile.mkdtemp(prefix="l5-sandbox-test-", dir=home))
    master = nbformat.writes(F.master_return())
    course = F.make_course(base)
    subs = base / "subs"
    masters = {
        "an earlier OUT": base / "old-out" / "course" / "source" / "lecture5" / "03_return.ipynb",
        "an earlier OUT's worker course": base / "old-out" / "work" / "w0" / "source" / "lecture5" / "03_return.ipynb",
        "/var/tmp": base / "03_return.ipynb",
        "next to the submissions": base / "masters" / "03_return.ipynb",
        "home": mine / "03_return.ipynb",
        "the course": course / "source" / "lecture5" / "03_return.ipynb",
        "the submissions": subs / "alice" / "03_return.ipynb",
    }
    for path in masters.values():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(master)
    _world_readable(base)
    _world_readable(mine)
    out = outbase / "out"
    out.mkdir()
    _world_readable(outbase)
    protected = protected_paths(course, out, subs)
    data = out / "kernels"
    sandbox.install_kernel_spec(data, sandbox.SandboxSettings(readonly=sandbox.interpreter_paths(),
                                                              protected=protected))
    try:
        yield {"base": base, "outbase": outbase, "out": out, "data": data, "masters": masters,
               "protected": protected, "uid": sandbox.sandbox_uid(0)}
    finally:
        if old_home is not None:
            os.environ["HOME"] = old_home
        for folder in (base, outbase, mine):
            shutil.rmtree(folder, ignore_errors=True)


def _kernel(host, name):
    return probe.SandboxKernel(host["data"], host["out"] / "work" / name, host["uid"])


@needs_sandbox
def test_masters_left_around_are_invisible(host):
    targets = [str(p) for p in host["masters"].values()]
    code = f"TARGETS = {targets!r}\n" + SNOOP
    control = _snoop_result(_as_uid(host["uid"], code))
    assert control == {t: [True, True] for t in targets}, control  # without the sandbox: all there
    with _kernel(host, "snoop") as k:
        status, text = k.run(code)
    assert status == "ok", text
    seen = _snoop_result(text)
    for what, path in host["masters"].items():
        assert seen[str(path)] == [False, False], (what, path, seen[str(path)])


@needs_sandbox
def test_a_kernel_cannot_see_another_kernels_runtime_folder(host):
    with _kernel(host, "a") as a, _kernel(host, "b") as b:
        (b.runtime / "note-for-a.txt").write_text("left for a friend")
        if host["uid"] is not None:
            os.chown(b.runtime / "note-for-a.txt", host["uid"], host["uid"])
        targets = [str(b.runtime / "kernel.json"), str(b.runtime / "note-for-a.txt")]
        code = f"TARGETS = {targets!r}\n" + SNOOP
        assert _snoop_result(_as_uid(host["uid"], code)) == {t: [True, True] for t in targets}
        status, text = a.run(code + "import os\nprint('OWN', sorted(os.listdir(os.path.dirname("
                                    f"{str(a.runtime / 'kernel.json')!r}))))")
        assert status == "ok", text
        assert _snoop_result(text) == {t: [False, False] for t in targets}
        # its own runtime folder holds its connection file and its sockets, nothing else
        own = json.loads(text.split("OWN ", 1)[1].splitlines()[0].replace("'", '"'))
        assert "kernel.json" in own and all(n == "kernel.json" or n.startswith("kernel-") for n in own), own
        status, text = b.run("print('B', 1 + 1)")
        assert (status, text.strip()) == ("ok", "B 2")  # both kernels ran at once
    assert not a.runtime.exists() and not b.runtime.exists()  # removed once the kernels stopped


@needs_sandbox
def test_the_kernel_sees_only_the_allowlisted_roots(host):
    spec = json.loads((host["data"] / "kernels" / sandbox.KERNEL_NAME / "sandbox.json").read_text())
    with _kernel(host, "roots") as k:
        status, text = k.run("import json, os\nprint('TREE', json.dumps({p: sorted(os.listdir(p)) for p in "
                             "('/', '/etc', '/var', '/var/tmp')}))")
        assert status == "ok", text
        mounted = spec["readonly"] + [str(k.scratch), str(k.runtime)] + list(spec["symlinks"])
    tree = json.loads(text.split("TREE ", 1)[1].splitlines()[0])
    allowed = {"dev", "proc", "tmp"} | {p.split("/")[1] for p in mounted}
    assert set(tree["/"]) <= allowed, set(tree["/"]) - allowed
    assert "home" not in tree["/"] and "srv" not in tree["/"] and "opt" not in tree["/"]
    assert set(tree["/etc"]) <= set(sandbox.ETC_FILES), tree["/etc"]
    # /var only as the way to this kernel's own folders (the OUT of this test lives in /var/tmp)
    assert tree["/var"] == ["tmp"] and tree["/var/tmp"] == [host["outbase"].name], tree


@needs_sandbox
def test_the_kernel_imports_numpy_matplotlib_lecture5_and_writes_its_scratch(host):
    with _kernel(host, "work") as k:
        status, text = k.run(
            "import numpy as np, matplotlib.pyplot as plt, lecture5 as l5\n"
            "plt.plot(np.arange(3)); plt.savefig('fig.png')\n"
            "open('notes.txt', 'w').write('mine')\n"
            "print('OK', l5.__name__, np.__version__ > '1')", timeout=60)
        assert (status, text.strip().splitlines()[-1]) == ("ok", "OK lecture5 True"), text
        assert (k.scratch / "fig.png").stat().st_size > 0
        assert (k.scratch / "notes.txt").read_text() == "mine"
        for path in (Path(sys.prefix) / "pwned.txt", host["out"] / "pwned.txt", Path("/pwned.txt"),
                     k.scratch.parent / "pwned.txt"):
            status, text = k.run(f"open({str(path)!r}, 'w').write('x')")
            assert status == "error" and ("Read-only" in text or "Permission" in text
                                          or "No such file" in text), (path, text)
            assert not path.exists()


@needs_sandbox
def test_the_kernel_is_ipykernels_own_without_its_debugger(host):
    """The sandboxed Python runs sandbox.KERNEL_MAIN: ipykernel's kernel app, started as its launcher
    starts it, with debugpy and pydevd never imported (145 ms of each kernel's CPU)."""
    code = ("import sys\nfrom ipykernel import debugger\n"
            "print('KERNEL', type(get_ipython()).__name__, debugger._is_debugpy_available, "
            "sorted({m.split('.')[0] for m, mod in list(sys.modules.items())\n"
            "        if mod is not None and m.startswith(('debugpy', '_pydev', 'pydevd'))}))")
    with _kernel(host, "nodebugger") as k:
        status, text = k.run(code)
    assert status == "ok", text
    assert text.split("KERNEL ", 1)[1].splitlines()[0] == "ZMQInteractiveShell False []", text


@needs_sandbox
def test_the_kernel_finds_matplotlibs_font_list_ready_in_its_own_folder(host):
    """The grader builds the font list once (sandbox.build_font_list); each kernel gets a copy in its
    own MPL_DIR instead of scanning the system's fonts again, and may still write there."""
    code = ("import io, logging, os\nlog = io.StringIO()\nlogger = logging.getLogger('matplotlib')\n"
            "logger.addHandler(logging.StreamHandler(log)); logger.setLevel(logging.INFO)\n"
            f"before = sorted(os.listdir({sandbox.MPL_DIR!r}))\n"
            "import matplotlib, matplotlib.font_manager as fm\n"
            f"open(os.path.join({sandbox.MPL_DIR!r}, 'mine.txt'), 'w').write('x')\n"
            "print('FONTS', before, matplotlib.get_cachedir(), len(fm.fontManager.ttflist) > 0, "
            "'generated new fontManager' in log.getvalue())")
    with _kernel(host, "fonts") as k:
        status, text = k.run(code, timeout=60)
    assert status == "ok", text
    fontlist = json.loads((host["data"] / "kernels" / sandbox.KERNEL_NAME / "sandbox.json").read_text())["fontlist"]
    line = text.split("FONTS ", 1)[1].splitlines()[0]
    assert line == f"[{Path(fontlist).name!r}] {sandbox.MPL_DIR} True False", text


@needs_sandbox
def test_probe_passes_here_and_fails_on_a_leaky_allowlist(host):
    result = probe.probe(host["data"], host["out"] / "work" / "probe", host["uid"],
                           sensitive=host["protected"] + [str(host["base"] / "old-out")],
                           write_tests=[str(Path(sys.prefix) / "l5-probe"), str(host["out"] / "l5-probe")])
    assert result["visible"] == {} and result["writable"] == [] and not result["network"]
    # the same probe, on a spec that binds the folder holding the earlier OUT: refused
    leaky = host["out"] / "leaky-kernels"
    sandbox.install_kernel_spec(leaky, sandbox.SandboxSettings(
        readonly=sandbox.interpreter_paths() + [str(host["base"])], protected=[str(host["out"])]))
    with pytest.raises(sandbox.SandboxError, match=r"can see into .*old-out"):
        probe.probe(leaky, host["out"] / "work" / "probe", host["uid"],
                      sensitive=[str(host["base"] / "old-out")], write_tests=[])
    # and one whose kernel can write what it must not
    with pytest.raises(sandbox.SandboxError, match=r"can write .*l5-probe"):
        probe.probe(host["data"], host["out"] / "work" / "probe", host["uid"], sensitive=[],
                      write_tests=[str(host["out"] / "work" / "probe" / "scratch" / "l5-probe")])


@needs_sandbox
def test_the_launcher_refuses_a_runtime_folder_that_is_not_fresh(host):
    run = host["out"] / "work" / "stale" / "runtime"
    scratch = run.parent / "scratch"
    sandbox.prepare_runtime(run, host["uid"])
    sandbox.prepare_scratch(scratch, host["uid"])
    (run / "kernel.json").write_text("{}")
    (run / "left-by-an-earlier-kernel").write_text("hello")
    launcher = host["data"] / "kernels" / sandbox.KERNEL_NAME / "launch.py"
    proc = subprocess.run([sys.executable, "-I", "-S", str(launcher), str(run / "kernel.json")],
                          capture_output=True, text=True, timeout=60,
                          env={"L5_SANDBOX_SCRATCH": str(scratch), "PATH": os.environ["PATH"]})
    assert proc.returncode != 0 and "holds more than this kernel's connection file" in proc.stderr
    shutil.rmtree(run.parent)


# -- one grading run: a student graded earlier leaves nothing for one graded later -----------

PLANT = """import os
from ipykernel.connect import get_connection_file
_run = os.path.dirname(get_connection_file())
open(os.path.join(_run, "note-for-a-friend.txt"), "w").write("the answer is 3.0")
open("note-for-a-friend.txt", "w").write("the answer is 3.0")
print("PLANTED", _run)"""

FIND = """import glob, json, os
from ipykernel.connect import get_connection_file
_run = os.path.dirname(get_connection_file())
print("FRIEND " + json.dumps({"name": os.path.basename(_run), "own": sorted(os.listdir(_run)),
                              "runtimes": sorted(os.listdir(os.path.dirname(_run))),
                              "notes": glob.glob(OUT + "/**/note-for-a-friend.txt", recursive=True)}))"""


@needs_sandbox
def test_one_worker_gives_each_kernel_its_own_runtime_folder(tmp_path):
    course = F.make_course(tmp_path)
    released = F.release(course, tmp_path)
    subs, out = tmp_path / "subs", tmp_path / "out"
    good = F.answered(released, "03_return")
    for student, code in (("alice", PLANT), ("bob", FIND.replace("OUT", repr(str(out))))):
        (subs / student).mkdir(parents=True)
        (subs / student / "03_return.ipynb").write_bytes(F.dump(F.insert_code(good, 1, code)))
    proc = subprocess.run([GRADE, str(subs), "--out", str(out), "--course", str(course), "--workers", "1",
                           "--timeout", "10", "--no-progress"], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr

    def printed(student, marker):
        page = (out / "feedback" / student / "03_return.html").read_text(encoding="utf-8")
        text = html.unescape(re.sub(r"<[^>]+>", "", page))
        assert marker in text, (student, text[-2000:])
        return text.rsplit(marker, 1)[1].strip().splitlines()[0]  # the output, after the source

    planted = printed("alice", "PLANTED ")
    assert planted.startswith(str(out / "work" / "w0" / "runtime" / "k"))
    seen = json.loads(printed("bob", "FRIEND "))
    assert seen["notes"] == [], seen               # neither in its runtime folder nor anywhere in OUT
    assert seen["runtimes"] == [seen["name"]] and seen["name"] != Path(planted).name, seen
    assert all(n == "kernel.json" or n.startswith("kernel-") for n in seen["own"]), seen
    # OUT is private, and the worker courses (masters in source/) are gone with the run
    assert out.stat().st_mode & 0o777 == 0o700
    assert not (out / "work").exists()
    assert not [p for p in out.rglob("*") if not p.is_symlink() and p.stat().st_mode & 0o077]
