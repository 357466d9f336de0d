"""Is the sandbox up? Start a sandboxed kernel from the host and check its walls.

:func:`prepare` is what ``lecture5-grade`` does before it grades anyone: install the
sandbox kernel spec (:mod:`lecture5.grading.sandbox`) in ``OUT/kernels`` and :func:`probe`
it; a kernel that reaches the network, sees a folder of the grader (:func:`protected_paths`)
or writes outside its scratch folder refuses the run. :class:`SandboxKernel` is one such
kernel, for the probe and for tests.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import time
from pathlib import Path

import lecture5

from .build import remove_work
from .sandbox import (KERNEL_NAME, SandboxError, SandboxSettings, install_kernel_spec, interpreter_paths,
                      missing_tools, prepare_runtime, prepare_scratch, sandbox_uid, set_kernel_env)
from .settings import GradingSettings

__all__ = ["SandboxKernel", "probe", "judge", "protected_paths", "prepare"]


class SandboxKernel:
    """One sandboxed kernel of the spec in ``data_dir``, in ``folder`` (which must lie inside a
    protected folder): a fresh ``folder/scratch`` and ``folder/runtime``, its stderr in
    ``folder/kernel.log``. Scratch and runtime are removed when the kernel has stopped.

    ``with SandboxKernel(...) as k: k.run("print(1)")`` → ``("ok", "1\\n")``.
    """

    def __init__(self, data_dir: Path, folder: Path, uid: int | None, timeout: float = 30.0):
        self.data_dir, self.folder, self.uid, self.timeout = Path(data_dir), Path(folder), uid, timeout
        self.scratch, self.runtime = self.folder / "scratch", self.folder / "runtime"
        self.stderr_log = self.folder / "kernel.log"
        self.km = self.kc = None

    def __enter__(self) -> SandboxKernel:
        from jupyter_client.kernelspec import KernelSpecManager
        from jupyter_client.manager import KernelManager

        missing = missing_tools()
        if missing:
            raise SandboxError(f"missing tools: {', '.join(missing)} (Debian: apt-get install "
                               "bubblewrap util-linux)")
        self.folder.mkdir(parents=True, exist_ok=True)
        prepare_scratch(self.scratch, self.uid)
        prepare_runtime(self.runtime, self.uid)
        if self.stderr_log.exists():
            self.stderr_log.unlink()
        env = set_kernel_env(dict(os.environ), self.scratch, self.uid, self.stderr_log)
        ksm = KernelSpecManager(kernel_dirs=[str(self.data_dir / "kernels")])
        self.km = KernelManager(kernel_name=KERNEL_NAME, kernel_spec_manager=ksm, transport="ipc",
                                ip=str(self.runtime / "kernel"))
        self.km.connection_file = str(self.runtime / "kernel.json")
        try:
            try:
                self.km.start_kernel(env=env, cwd=str(self.scratch))
            except Exception as exc:  # noqa: BLE001 — any failure to start is a refusal
                raise SandboxError(f"the sandboxed kernel could not start: {exc}") from exc
            self.kc = self.km.client()
            self.kc.start_channels()
            _wait_ready(self.km, self.kc, self.stderr_log, self.timeout)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def run(self, code: str, timeout: float | None = None) -> tuple[str, str]:
        """Execute ``code``; ``(status, printed text)`` (an error's ``ename: evalue`` is appended)."""
        out = []

        def hook(msg):
            if msg["msg_type"] == "stream":
                out.append(msg["content"].get("text", ""))

        reply = self.kc.execute_interactive(code, timeout=timeout or self.timeout, output_hook=hook)
        content = reply["content"]
        if content["status"] != "ok":
            out.append(f"{content.get('ename', '')}: {content.get('evalue', '')}")
        return content["status"], "".join(out)

    def __exit__(self, *exc) -> None:
        try:
            if self.kc is not None:
                self.kc.stop_channels()
            if self.km is not None and self.km.has_kernel:
                self.km.shutdown_kernel(now=True)
        finally:
            for path in (self.scratch, self.runtime):
                shutil.rmtree(path, ignore_errors=True)



_PROBE = r"""
import json, os, socket
r = {"uid": os.getuid()}
try:
    socket.create_connection(("1.1.1.1", 53), timeout=1.0); r["network"] = True
except OSError:
    r["network"] = False
def _seen(top):
    # what of top the kernel sees besides its mounts and the empty folders that lead to them
    def mine(p):
        return any(p == a or p.startswith(a + "/") for a in ALLOWED)
    def leads(p):
        return any(a.startswith(p + "/") for a in ALLOWED)
    if not os.path.lexists(top):
        return []
    if mine(top):  # a sensitive folder inside a mount: the mount shows it
        return [top]
    seen = []
    for folder, dirs, files in os.walk(top):
        for name in files:
            p = os.path.join(folder, name)
            if not mine(p):
                seen.append(p)
        keep = []
        for name in dirs:
            p = os.path.join(folder, name)
            if leads(p) and not mine(p):
                keep.append(name)
            elif not mine(p):
                seen.append(p)
        dirs[:] = keep
    return seen
r["visible"] = {p: _seen(p)[:3] for p in SENSITIVE if _seen(p)}
def _can_write(path):
    try:
        with open(path, "w") as fh:
            fh.write("x")
        os.unlink(path)
        return True
    except OSError:
        return False
r["writable"] = [p for p in WRITE_TESTS if _can_write(p)]
r["scratch_writable"] = _can_write(os.path.join(os.getcwd(), "l5-probe-write-test"))
print("L5PROBE" + json.dumps(r))
"""


def probe(data_dir: Path, folder: Path, uid: int | None, sensitive: list[str], write_tests: list[str],
          timeout: float = 30.0) -> dict:
    """Start one sandboxed kernel in ``folder`` (inside a protected folder), check its walls, stop it.

    The kernel must not reach the network, must see nothing of the ``sensitive`` folders
    besides the mounts inside them (of the spec, ``sandbox.json``: the venv may live in
    the home folder; its own scratch and runtime folders) and the empty folders that
    lead there, must not be able to create any of
    the ``write_tests`` files, and must be able to write its scratch folder. Raises
    :class:`SandboxError` with a readable reason otherwise, or if the kernel does not start.
    """
    spec = json.loads((Path(data_dir) / "kernels" / KERNEL_NAME / "sandbox.json").read_text())
    with SandboxKernel(data_dir, folder, uid, timeout) as kernel:
        allowed = [str(p) for p in spec["readonly"] + [str(kernel.scratch), str(kernel.runtime)]]
        code = (f"ALLOWED = {allowed!r}\nSENSITIVE = {[str(p) for p in sensitive]!r}\n"
                f"WRITE_TESTS = {[str(p) for p in write_tests]!r}\n" + _PROBE)
        status, text = kernel.run(code, timeout)
        if status != "ok" or "L5PROBE" not in text:
            raise SandboxError(f"the sandbox probe failed: {text.strip()[-300:]}")
        result = json.loads(text.split("L5PROBE", 1)[1].splitlines()[0])
    judge(result, uid)
    return result


def _wait_ready(km, kc, stderr_log: Path, timeout: float) -> None:
    """Until the kernel answers; :class:`SandboxError` (with its last stderr lines) if it exits or hangs."""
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


def judge(result: dict, uid: int | None) -> None:
    """:class:`SandboxError` naming every wall the probe found open."""
    problems = []
    if result["network"]:
        problems.append("the kernel can reach the network")
    for folder, seen in result["visible"].items():
        problems.append(f"the kernel can see into {folder} ({', '.join(seen)})")
    if result["writable"]:
        problems.append(f"the kernel can write {', '.join(result['writable'])}")
    if not result["scratch_writable"]:
        problems.append("the kernel cannot write its scratch folder")
    if uid is not None and result["uid"] != uid:
        problems.append(f"the kernel runs as uid {result['uid']}, not {uid}")
    if problems:
        raise SandboxError("the sandbox leaks: " + "; ".join(problems))


def protected_paths(course: Path, out: Path, submissions: Path | None) -> list[str]:
    """The grader's folders: OUT, the course, the repository checkout, the submissions, home.

    The sandbox binds no read-only path that is or holds one of them (only the folders
    inside them the kernel's Python needs: a venv in the checkout, an interpreter in
    home), and the probe checks that the kernel sees nothing else of them
    (see :func:`~lecture5.grading.sandbox.mount_plan` and :func:`probe`).
    """
    pkg = Path(lecture5.__file__).resolve().parent
    protected = {out.resolve(), course.resolve()}
    repo = pkg.parent
    if (repo / ".git").exists() or (repo / "autograder").exists():
        protected.add(repo)
    if submissions is not None:
        s = submissions.resolve()
        protected.add(s if s.is_dir() else s.parent)
    protected.add(Path.home().resolve())
    protected.discard(Path("/"))
    return sorted(str(p) for p in protected)


def prepare(settings: GradingSettings, course: Path, submissions: Path | None) -> bool:
    """Install the sandbox kernel spec and probe its walls; False (and why, on stderr) if it fails."""
    out = settings.out
    protected = protected_paths(course, out, submissions)
    install_kernel_spec(settings.kernel_data_dir, SandboxSettings(
        memory_bytes=settings.memory_bytes, nproc=settings.nproc,
        readonly=interpreter_paths(), protected=protected))
    pkg = Path(lecture5.__file__).resolve().parent
    try:
        probe(settings.kernel_data_dir, out / "work" / "probe", sandbox_uid(99), sensitive=protected,
              write_tests=[str(Path(sys.prefix) / "l5-sandbox-write-test"),
                           str(pkg / "l5-sandbox-write-test"), str(out / "l5-sandbox-write-test"),
                           "/l5-sandbox-write-test"])
    except SandboxError as exc:
        print(f"lecture5-grade: refusing to grade: {exc}.\n"
              "Student code must run in the sandbox (bubblewrap + prlimit, see docs/ta-guide.md): "
              "install bubblewrap, check --memory/--nproc, or pass --no-sandbox only if you trust every "
              "submission.", file=sys.stderr)
        return False
    finally:
        remove_work(out, ["probe"])
    return True
