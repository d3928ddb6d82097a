# `gearcore ste` and `gearcore harris`: a drive file with tip relief and grade-6 pitch errors runs
# through both, the outputs agree with the library, and bad sections exit 2 with one line.
import json

import numpy as np
import pytest

import gearcore
from gearcore.cli import main
from gearcore.config import load_drive
from gearcore.io.drive_checks import contact_options
from gearcore.mesh import loaded_contact

EXTRA = """
[mesh_relief]
pinion_tip = 4e-5
pinion_tip_start_roll_deg = 23.0
gear_tip = 4e-5
gear_tip_start_diameter = 0.9546
gear_tip_shape = "parabolic"

[mesh_errors]
pinion_grade = 6
seed = 3
"""


@pytest.fixture
def drive_file(tmp_path):
    path = tmp_path / "relief.toml"
    path.write_text(gearcore.presets.paper_file().read_text() + EXTRA)
    return path


def test_drive_file_sections_build_the_contact_options(drive_file):
    drive = load_drive(drive_file)
    opts = contact_options(drive.data, drive.pair)
    assert [r.kind for r in opts["pinion_relief"]] == ["tip"]
    assert opts["gear_relief"][0].shape == "parabolic"
    assert opts["pinion_errors"].teeth == 23 and "gear_errors" not in opts
    # The drive round-trips through its TOML with the new sections.
    again = gearcore.config.drive_from_dict(gearcore.config.tomllib.loads(drive.to_toml()))
    assert again.data["mesh_relief"] == drive.data["mesh_relief"]


def test_ste_command(drive_file, tmp_path, capsys):
    out = tmp_path / "ste"
    assert main(["ste", str(drive_file), "--points", "32", "--out", str(out)]) == 0
    data = np.load(out / "ste.npz")
    assert int(data["cycles"]) == 23 and data["te"].shape == (23 * 32,)
    drive = load_drive(drive_file)
    ref = loaded_contact(drive.pair, drive.pair.nominal_load, 32, **contact_options(drive.data, drive.pair))
    np.testing.assert_allclose(data["te"], ref.te, rtol=1e-12)
    ind = json.loads(str(data["indicators"]))
    assert ind["rms"] == pytest.approx(np.sqrt(np.mean(ref.te ** 2)), rel=1e-12)
    assert (out / "ste.png").stat().st_size > 10_000
    assert (out / "ste.csv").read_text().startswith("phase_rad,mesh_cycles,te_um")
    assert "peak-to-peak" in capsys.readouterr().out


def test_harris_command(drive_file, tmp_path, capsys):
    out = tmp_path / "harris"
    assert main(["harris", str(drive_file), "--points", "24", "--loads", "5", "--out", str(out)]) == 0
    data = np.load(out / "harris.npz")
    assert data["load_N"].shape == (5,)
    assert data["load_N"].min() <= float(data["design_load"]) <= data["load_N"].max()
    assert (out / "harris.png").stat().st_size > 10_000
    assert (out / "harris.csv").read_text().startswith("load_N,te_peak_to_peak_um")


@pytest.mark.parametrize("extra,needle", [
    ("[mesh_relief]\npinion_tip = 1e-5\n", "[mesh_relief] pinion_tip: start_roll_angle, start_diameter"),
    ("[mesh_relief]\ngear_root = 1e-5\ngear_root_start_diameter = 0.1\n", "[mesh_relief] gear_root"),
    ("[mesh_errors]\npinion_grade = 14\n", "[mesh_errors] pinion_grade"),
    ("[mesh_fault]\ncrack_depth = 0.05\n", "[mesh_fault] crack_depth"),
    ("[mesh_fault]\nspall_width = 0.01\n", "[mesh_fault] spall_position"),
    ("[mesh_fault]\ncolour = 1\n", "[mesh_fault] colour: unknown key"),
])
def test_bad_sections_exit_2_with_one_line(tmp_path, capsys, extra, needle):
    path = tmp_path / "bad.toml"
    path.write_text(gearcore.presets.paper_file().read_text() + "\n" + extra)
    assert main(["ste", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and "\n" not in err
    assert not (tmp_path / "o").exists()


def test_bad_options_exit_2(tmp_path, capsys):
    assert main(["ste", "paper", "--load", "-5", "--out", str(tmp_path / "o")]) == 2
    assert main(["harris", "paper", "--min-load", "5e4", "--max-load", "1e4", "--out", str(tmp_path / "o")]) == 2
    assert main(["ste", "paper", "--points", "4", "--out", str(tmp_path / "o")]) == 2
    assert not (tmp_path / "o").exists()
