"""Calibration of K (eq 4.1) and sim-versus-camera fidelity (4.4)."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.simulation.params import OBJECT_TYPES
from evbots.vision.calibrate import calibrate, fit_k
from evbots.vision.camera import K_DESIGN, CameraNoise
from evbots.vision.fidelity import FidelityScene, error_report, fidelity, fidelity_figure


def test_fit_k_recovers_k_from_exact_pixel_counts():
    d = np.array([5.0, 10.0, 20.0, 40.0])
    assert fit_k(d, 190.0 * 0.94 / d, 0.94) == pytest.approx(190.0)


def test_calibration_recovers_the_design_k_within_three_percent():
    r = calibrate(16, seed=1)
    assert r["design_k"] == pytest.approx(K_DESIGN)
    assert abs(r["k"] / K_DESIGN - 1) < 0.03
    for name in OBJECT_TYPES:
        t = r["per_type"][name]
        assert t["columns"] > 50
        assert abs(t["k"] / K_DESIGN - 1) < 0.05, name
        assert t["rms_relative_residual"] < 0.1
    assert r["rms_residual_in"] < 4.0


def test_calibration_is_deterministic_in_its_seed():
    assert calibrate(2, seed=3) == calibrate(2, seed=3)
    assert calibrate(2, seed=3)["k"] != calibrate(2, seed=4)["k"]


def test_camera_noise_lowers_the_fitted_k():
    clean = calibrate(4, seed=2)["k"]
    noisy = calibrate(4, seed=2, noise=CameraNoise.from_level(1.0))["k"]
    assert noisy < clean


def _scene(sim: np.ndarray, cam: np.ndarray) -> FidelityScene:
    z = np.zeros(0)
    return FidelityScene(None, z, z, 0, z, sim, cam, np.ones(150), np.ones(150))


def test_only_rays_where_either_reading_is_below_max_range_count():
    sim = np.full((5, 160), 60.0)
    cam = np.full((5, 160), 60.0)
    sim[0, :10] = 20.0
    cam[0, :10] = 22.0  # 10 % off, 2/60 of the range
    cam[1, 50] = 30.0  # a robot the simulator does not see: |30 - 60| / 60
    r = error_report([_scene(sim, cam)])
    assert r["rays"] == 11
    assert r["per_type"]["wall"] == pytest.approx({"rays": 10, "relative_error": 0.1,
                                                   "max_range_error": 2 / 60})
    assert r["per_type"]["red_robot"]["relative_error"] == pytest.approx(0.5)
    assert r["per_type"]["green_goal"] == {"rays": 0, "relative_error": None,
                                           "max_range_error": None}
    assert r["relative_error"] == pytest.approx((10 * 0.1 + 0.5) / 11)
    assert r["max_range_error"] == pytest.approx((10 * 2 + 30) / 60 / 11)


def test_noiseless_fidelity_is_a_few_percent_and_noise_makes_it_worse():
    clean, _ = fidelity(12, 0.0, seed=0)
    noisy, _ = fidelity(12, 1.5, seed=0)
    assert set(clean) >= {"scenes", "relative_error", "max_range_error", "per_type"}
    assert clean["scenes"] == 12 and clean["rays"] > 500
    assert 0.005 < clean["relative_error"] < 0.08
    assert 0.002 < clean["max_range_error"] < 0.05
    assert "without_noise" not in clean
    assert noisy["without_noise"]["relative_error"] == pytest.approx(clean["relative_error"])
    assert noisy["relative_error"] > 2 * clean["relative_error"]
    assert noisy["max_range_error"] > 2 * clean["max_range_error"]
    assert set(noisy["per_type"]) == set(OBJECT_TYPES)


def test_fidelity_scenes_do_not_depend_on_the_noise_level():
    _, a = fidelity(3, 0.0, seed=9)
    _, b = fidelity(3, 1.0, seed=9)
    for sa, sb in zip(a, b, strict=True):
        assert np.array_equal(sa.robots, sb.robots) and sa.observer == sb.observer
        assert np.array_equal(sa.sim, sb.sim)


def test_fidelity_figure_is_written(tmp_path):
    _, scenes = fidelity(4, 0.5, seed=1)
    fidelity_figure(scenes, tmp_path / "fig.png", n_pairs=2)
    from PIL import Image

    with Image.open(tmp_path / "fig.png") as im:
        assert im.size[0] > 800 and im.size[1] > 500
