# Issue 30's "Done when": a drive file with tip relief and a grade-6 pitch error runs through every
# command that takes a drive file (cli/parser.py), with small settings: exit 0 and its outputs
# written. The loaded contact's own commands (ste, harris) use the sections; Drive.dynamics() is
# the loaded-contact train the API analyses take (tests/model/test_loaded_dynamics.py).
import os

import pytest

import gearcore
from gearcore.cli import main
from gearcore.config import load_drive

EXTRA = """
[mesh_relief]
pinion_tip = 4e-5
pinion_tip_start_roll_deg = 23.0

[mesh_errors]
pinion_grade = 6
seed = 3
"""

# (command, its small settings, a file it must write)
COMMANDS = [
    ("stiffness", ["--points", "60"], "mesh_stiffness.npz"),
    # simulate, bifurcation, lyapunov and floquet run the loaded-contact train, whose period is a
    # pinion revolution (23 mesh periods): their settings count revolutions, hence smaller.
    ("simulate", ["--rpm", "1500", "--transient", "2", "--periods", "1"], "response.npz"),
    ("bifurcation", ["--param", "rpm", "--from", "1400", "--to", "1500", "--points", "2", "--transient", "1",
                     "--samples", "32", "--lyapunov-periods", "1", "--no-progress"], "bifurcation.npz"),
    # kv, continue, attractors, basins and regime-map run the loaded-contact train as well, with
    # their checks in tests/cli/test_train_analyses_cli.py (run there, not again here).
    ("continue", ["--param", "rpm", "--from", "1000", "--to", "1050", "--max-steps", "1", "--no-progress"],
     "continuation.npz"),
    ("kv", ["--from", "1500", "--to", "2000", "--points", "2", "--transient", "1", "--periods", "1",
            "--no-progress"], "dynamic_factor.npz"),
    ("lyapunov", ["--rpm", "1500", "--transient", "2", "--periods", "2"], "lyapunov_result.npz"),
    ("floquet", ["--rpm", "1500", "--transient", "3"], "floquet_result.npz"),
    ("attractors", ["--rpm", "1500", "--starts", "2", "--transient", "2", "--samples", "32",
                    "--lyapunov-periods", "10"], "attractors_result.npz"),
    ("basins", ["--rpm", "1500", "--w3", "0", "2", "2", "--dw3", "-1", "1", "1", "--transient", "1",
                "--samples", "32", "--lyapunov-periods", "10"], "basins_result.npz"),
    ("regime-map", ["--x", "rpm", "1500", "1500", "1", "--y", "load1.power", "5e5", "7.5e5", "2", "--transient", "1",
                    "--samples", "32", "--lyapunov-periods", "10", "--no-progress"], "regime_map_result.npz"),
    ("modes", [], "modes.md"),
    # runup runs the train too: a revolution (0.06 s at 1000 rpm) at least.
    ("runup", ["--from", "1000", "--to", "1100", "--duration", "0.07", "--samples-per-period", "4"], "runup.npz"),
    ("report", ["--quick"], "report.md"),
    ("ste", ["--points", "16"], "ste.npz"),
    ("harris", ["--points", "16", "--loads", "3"], "harris.npz"),
]


@pytest.fixture(scope="module")
def drive_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("contact") / "relief.toml"
    path.write_text(gearcore.presets.paper_file().read_text() + EXTRA)
    return path


def test_the_file_has_its_sections(drive_file):
    drive = load_drive(drive_file)
    assert drive.has_contact_sections and drive.loaded_contact(points=16).cycles == 23


def test_every_drive_file_command_is_listed():
    """The list above covers each subcommand of cli/parser.py that takes a drive file."""
    from gearcore.cli.parser import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    takes = {name for name, p in sub.choices.items()
             if any(a.dest == "config" for a in p._actions) or any(a.dest == "drive" for a in p._actions)}
    assert takes - {"keys", "preset"} - {"paper"} == {c for c, _, _ in COMMANDS}


# kv, continue, attractors, basins and regime-map run on this file, with checks of their numbers, in
# tests/cli/test_train_analyses_cli.py.
_ELSEWHERE = {"kv", "continue", "attractors", "basins", "regime-map"}


@pytest.mark.parametrize("command,settings,written", COMMANDS, ids=[c[0] for c in COMMANDS])
def test_command_runs_on_the_file(drive_file, tmp_path, command, settings, written):
    if command in _ELSEWHERE and not os.environ.get("GEARCORE_SLOW"):
        pytest.skip("run on this file, with checks, in tests/cli/test_train_analyses_cli.py")
    out = tmp_path / command
    assert main([command, str(drive_file), *settings, "--out", str(out)]) == 0
    files = sorted(f.name for f in out.iterdir() if f.is_file() and f.stat().st_size > 0)
    assert written in files, files
