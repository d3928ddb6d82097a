# Floquet shooting of the loaded-contact train (issue 30: a pinion revolution of 23 mesh periods,
# 368 stiffness pieces): the one-step integrator's Newton run stalls at its noise floor and must end
# there (loose) instead of spending a 30-halving line search per guess; its orbit and multipliers
# agree with the propagator's, which converges to rounding.
import numpy as np
import pytest

import gearcore

RELIEF = """
[mesh_relief]
pinion_tip = 4e-5
pinion_tip_start_roll_deg = 23.0

[mesh_errors]
pinion_grade = 6
seed = 3
"""


@pytest.fixture(scope="module")
def loaded_model(tmp_path_factory):
    path = tmp_path_factory.mktemp("loaded") / "relief.toml"
    path.write_text(gearcore.presets.paper_file().read_text() + RELIEF)
    return gearcore.load_drive(path).dynamics().model(1500.0)


def test_dop853_stall_ends_loose_and_agrees_with_the_propagator(loaded_model):
    d = gearcore.floquet(loaded_model, transient=3, method="dop853")
    p = gearcore.floquet(loaded_model, transient=3, method="propagator")
    assert p.converged and p.status == "ok" and p.residual < 1e-12
    assert d.converged and d.status in ("ok", "loose")
    # It had taken 10 Newton iterations over both guesses (and 60 line-search shots) to stop.
    assert d.iterations <= 5, d.message
    scale = np.abs(p.orbit).max()
    assert np.abs(d.orbit - p.orbit).max() < 1e-6 * scale
    assert abs(d.max_modulus - p.max_modulus) < 1e-6
    assert np.abs(np.sort_complex(d.multipliers) - np.sort_complex(p.multipliers)).max() < 1e-6
    # The orbit is a fixed point of the exact map.
    x, _ = gearcore.stroboscopic_map(loaded_model, p.orbit, method="propagator")
    assert np.abs(x - p.orbit).max() < 1e-12 * max(1.0, scale)
