"""Ctrl-C during a run: a child python3 gets SIGINT while its run computes; the run stops with KeyboardInterrupt
(within seconds, not at the end of the run) and leaves no results folder, final or partial."""
import signal
import subprocess
import sys
import time

from conftest import CONFIGS, python_env

CHILD = r"""
import signal, sys, time
import drillsim
# A shell that starts a background job without job control leaves SIGINT ignored in it, and Python then installs
# no KeyboardInterrupt handler: restore it, so the test sees what a terminal user sees.
signal.signal(signal.SIGINT, signal.default_int_handler)
study = drillsim.Study.from_toml(sys.argv[1])
# ~20 s of work on two cores (200,000 steps per sample), little memory: only an interrupt ends it in time
study.set("solver.samples", 20000).set("solver.dt", 0.0001)
def progress(label, fraction):
    print("progress", flush=True)
start = time.monotonic()
try:
    study.run(threads=2, out=sys.argv[2], progress=progress, sample_block=8)  # small blocks: a prompt stop
except KeyboardInterrupt:
    print(f"KeyboardInterrupt after {time.monotonic() - start:.2f} s", flush=True)
    print(f"interrupt {time.monotonic():.6f}", flush=True)
    sys.exit(42)
print("finished without an interrupt", flush=True)
"""


def test_ctrl_c_raises_keyboard_interrupt_and_publishes_nothing(tmp_path):
    out = tmp_path / "results"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(CONFIGS / "quickstart.toml"), str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=python_env())
    assert child.stdout.readline().strip() == "progress"  # the run computes
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=60)
    assert child.returncode == 42, stdout + stderr
    assert "KeyboardInterrupt" in stdout
    raised = float(stdout.split("interrupt ")[-1])  # time.monotonic() is one clock for both processes
    # The run stops at its next block (8 samples), not at its end (~20 s of two free cores; the bound leaves room
    # for a loaded machine).
    assert raised - sent < 10.0, stdout
    assert list(tmp_path.iterdir()) == []  # neither results/ nor its .results.partial folder
