"""The forked kernels of tests/zygote.py: forked indeed, fresh where a new process is, and managed
as jupyter_client manages a kernel it started (interrupts, the environment and folder asked for)."""

from __future__ import annotations

import os
import sys

import pytest
from nbclient import NotebookClient
from nbformat.v4 import new_code_cell, new_notebook

from tests import zygote

pytestmark = pytest.mark.skipif(os.name != "posix", reason="fork and Unix sockets are POSIX only")

KERNEL = {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}}


def _run(tmp_path, sources, monkeypatch, timeout=30, env=None):
    monkeypatch.setenv(zygote.SOCKET_VAR, zygote.environ()[zygote.SOCKET_VAR])
    nb = new_notebook(cells=[new_code_cell(s) for s in sources], metadata=KERNEL)
    NotebookClient(nb, timeout=timeout, interrupt_on_timeout=True, allow_errors=True, kernel_name="python3",
                   kernel_manager_class=zygote.ForkingKernelManager,
                   resources={"metadata": {"path": str(tmp_path)}}).execute(**({"env": env} if env else {}))
    return [("".join(o.get("text", "") for o in c.outputs if o.get("name") == "stdout").strip(),
             [o.get("ename") for o in c.outputs if o.get("output_type") == "error"]) for c in nb.cells]




def test_the_kernel_is_a_fork_of_the_warm_zygote(tmp_path, monkeypatch):
    (out, errors), = _run(tmp_path, ["import sys, os\nfrom ipykernel.kernelapp import IPKernelApp\n"
                                     "print('matplotlib.pyplot' in sys.modules, os.getppid() != "
                                     f"{os.getpid()}, os.getcwd(), IPKernelApp.instance().parent_handle)"],
                          monkeypatch)
    # the zygote's child, which took pyplot along; in the folder asked for; it knows who started it
    assert errors == [] and out == f"True True {tmp_path} {os.getpid()}"


def test_each_kernel_has_fresh_random_state_and_the_environment_asked_for(tmp_path, monkeypatch):
    code = "import os, random, numpy\nprint(random.random(), numpy.random.random(), os.environ.get('L5_ASKED'))"
    env = {**os.environ, "L5_ASKED": "yes"}
    first = _run(tmp_path, [code], monkeypatch, env=env)[0][0].split()
    second = _run(tmp_path, [code], monkeypatch, env=env)[0][0].split()
    assert first[2] == second[2] == "yes"
    assert first[0] != second[0] and first[1] != second[1]


def test_a_timeout_interrupts_the_cell_and_the_next_one_runs(tmp_path, monkeypatch):
    cells = _run(tmp_path, ["while True:\n    pass", "print('after')"], monkeypatch, timeout=2)
    assert cells == [("", ["KeyboardInterrupt"]), ("after", [])]


def test_only_this_interpreters_standard_kernel_is_forked():
    assert zygote.forkable([sys.executable, "-m", "ipykernel_launcher", "-f", "k.json"])
    assert not zygote.forkable(["/usr/bin/python3-other", "-m", "ipykernel_launcher", "-f", "k.json"])
    assert not zygote.forkable([sys.executable, "-m", "other_kernel", "-f", "k.json"])


@pytest.mark.parametrize("off", [False, True], ids=["forked", "started-with-the-zygote-off"])
def test_notebook_client_forks_for_the_test_process_itself(tmp_path, monkeypatch, off):
    """A notebook the test process runs itself (tests/notebooks/released.py, the personal-grading
    hand-ins) gets a forked kernel without the socket variable in the environment; a started one when
    the zygote is switched off. Either way the kernel has the environment and folder asked for."""
    monkeypatch.delenv(zygote.SOCKET_VAR, raising=False)
    if off:
        monkeypatch.setenv(zygote.OFF_VAR, "1")
    nb = new_notebook(cells=[new_code_cell("import os\nprint(os.getppid(), os.environ.get('L5_ASKED'), os.getcwd())")],
                      metadata=KERNEL)
    zygote.notebook_client(nb, timeout=30, kernel_name="python3",
                           resources={"metadata": {"path": str(tmp_path)}}).execute(env={**os.environ, "L5_ASKED": "yes"})
    ppid, asked, cwd = nb.cells[0].outputs[0]["text"].split()
    assert (int(ppid) == os.getpid()) is off and (asked, cwd) == ("yes", str(tmp_path))
    assert zygote.SOCKET_VAR not in os.environ
