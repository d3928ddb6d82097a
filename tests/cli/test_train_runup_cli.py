# `gearcore runup` on trains: a drivetrain file and a one-pair drive file with contact sections (its
# loaded-contact train) run the train's run-up, whose arrays are the library's on the same train;
# bad input is one line and exit 2, with nothing written.
import numpy as np
import pytest

import gearcore
from gearcore.cli import main
from gearcore.config import load_drive

CONTACT = """
[mesh_relief]
pinion_tip = 4e-5
pinion_tip_start_roll_deg = 23.0

[mesh_errors]
pinion_grade = 6
seed = 3
"""


@pytest.fixture
def train_file(tmp_path):
    path = tmp_path / "loco.toml"
    path.write_text(gearcore.presets.drivetrain_file("locomotive").read_text())
    return path


def test_runup_of_a_drivetrain_file_is_the_librarys(train_file, tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["runup", str(train_file), "--from", "1000", "--to", "1500", "--duration", "0.1",
                 "--samples-per-period", "8", "--block", "8", "--load-step", "0.05", "0.5", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed.count("\n") == 1 and "gearcore runup: Locomotive" in printed and "mesh periods" in printed
    data = np.load(out / "runup.npz")
    r = gearcore.runup(gearcore.load_drivetrain(train_file), 1000.0, 1500.0, 0.1, samples_per_period=8,
                       load_steps=[(0.05, 0.5)])
    for key in ("t", "rpm", "te", "force", "contact", "period_start", "period_rpm", "deflections"):
        np.testing.assert_array_equal(data[key], getattr(r, key), err_msg=key)
    np.testing.assert_array_equal(data["waterfall_amplitude"], r.waterfall(8)[2])
    assert int(data["mesh_periods"]) == 1 and list(data["meshes"]) == r.meshes
    assert (out / "runup.png").stat().st_size > 1000


def test_runup_of_a_contact_drive_file_runs_its_loaded_contact(tmp_path):
    path = tmp_path / "relief.toml"
    path.write_text(gearcore.presets.paper_file().read_text() + CONTACT)
    out = tmp_path / "r"
    assert main(["runup", str(path), "--from", "1000", "--to", "1100", "--duration", "0.07",
                 "--samples-per-period", "4", "--out", str(out)]) == 0
    data = np.load(out / "runup.npz")
    r = gearcore.runup(load_drive(path).dynamics(), 1000.0, 1100.0, 0.07, samples_per_period=4)
    assert int(data["mesh_periods"]) == 23 and len(data["period_rpm"]) == 23
    np.testing.assert_array_equal(data["te"], r.te)
    np.testing.assert_array_equal(data["force"], r.force)


@pytest.mark.parametrize("argv, says", [
    (["--from", "1000", "--to", "1500", "--duration", "1e-5"], "duration = 1e-05 s is shorter than one period"),
    (["--from", "0", "--to", "1500", "--duration", "0.1"], "rpm_from"),
    (["--from", "1000", "--to", "1500", "--duration", "0.1", "--samples-per-period", "0"],
     "--samples-per-period must be >= 1"),
])
def test_bad_input_is_one_line(train_file, tmp_path, capsys, argv, says):
    out = tmp_path / "o"
    assert main(["runup", str(train_file), *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and says in err
    assert not out.exists()
