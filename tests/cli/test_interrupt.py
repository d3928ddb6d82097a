# Ctrl-C and SIGTERM in the long commands (issue 27 item 3, issue 28 item 7): each command is
# started in a subprocess with settings that run for many seconds, signalled once it is working,
# and must print one line "gearcore CMD: interrupted; ...", exit 130, and leave nothing on disk: no
# output folder (it made none that stays), no partial file, no half-written report folder.
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

LONG = {
    "simulate": ["simulate", "paper", "--rpm", "1500", "--transient", "100000000"],
    "bifurcation": ["bifurcation", "paper", "--param", "rpm", "--from", "1000", "--to", "3000", "--points", "200",
                    "--transient", "100000", "--no-progress", "--threads", "1"],
    "kv": ["kv", "paper", "--from", "1000", "--to", "3000", "--points", "200", "--transient", "100000",
           "--no-progress"],
    "continue": ["continue", "paper", "--param", "rpm", "--from", "1000", "--to", "3000", "--sweep-points", "200",
                 "--transient", "100000"],
    "paper": ["paper", "--no-progress", "--threads", "1"],
}


def _cpu_seconds(pid):
    fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _wait_until_working(p, cpu=2.0, timeout=60.0):
    """Until the child has used ``cpu`` seconds (its imports take about one): it is computing,
    however loaded the machine."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        assert p.poll() is None, p.communicate()
        if not os.path.exists(f"/proc/{p.pid}/stat"):
            time.sleep(3.0)
            return
        if _cpu_seconds(p.pid) >= cpu:
            return
        time.sleep(0.1)


def _env():
    # The gearcore under test: the one this interpreter imports (installed, or PYTHONPATH as set).
    return dict(os.environ)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("cmd", list(LONG))
def test_interrupt_is_one_line_exit_130_nothing_left(cmd, sig, tmp_path):
    out = tmp_path / "results" / cmd
    p = subprocess.Popen([sys.executable, "-m", "gearcore", *LONG[cmd], "--out", str(out)], env=_env(),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Past the imports and the drive's loading: the command is computing.
    _wait_until_working(p)
    assert p.poll() is None, p.communicate()
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=60)
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert p.returncode == 130, stderr
    assert len(lines) == 1 and lines[0].startswith(f"gearcore {cmd}: interrupted; nothing written"), stderr
    assert "Traceback" not in stderr
    # Nothing left: no output folder, no folder above it that the run made, no partial folder.
    assert not (tmp_path / "results").exists(), sorted(map(str, tmp_path.rglob("*")))
    assert sorted(tmp_path.iterdir()) == []


def test_a_killed_run_leaves_no_empty_folder(tmp_path):
    # SIGKILL runs no handler: the output folder is made only when the results are written.
    out = tmp_path / "results" / "simulate"
    p = subprocess.Popen([sys.executable, "-m", "gearcore", *LONG["simulate"], "--out", str(out)], env=_env(),
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _wait_until_working(p)
    p.kill()
    p.wait(timeout=30)
    assert sorted(tmp_path.iterdir()) == []


def test_interrupt_inside_one_long_smooth_period(tmp_path):
    """Errors on both gears: the loaded contact's excitation repeats once per hunting period (2760
    mesh cycles) and its stiffness is one smooth piece, so a period holds no stop. Ctrl-C is still
    polled every mesh period (it had been polled at stops only: the run could not be interrupted)."""
    import gearcore

    drive = tmp_path / "hunting.toml"
    drive.write_text(gearcore.presets.paper_file().read_text()
                     + "\n[mesh_errors]\npinion_grade = 6\ngear_grade = 6\nseed = 3\n")
    out = tmp_path / "results"
    p = subprocess.Popen([sys.executable, "-m", "gearcore", "simulate", str(drive), "--rpm", "1500", "--transient", "0",
                          "--periods", "1", "--out", str(out)], env=_env(), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    _wait_until_working(p, cpu=6.0)   # the contact over 120 pinion revolutions and its train first
    assert p.poll() is None, p.communicate()
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, stderr
    assert stderr.strip().startswith("gearcore simulate: interrupted; nothing written"), stderr
    assert not out.exists()
