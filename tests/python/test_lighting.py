"""The light the renderers compute (docs/lighting.md) from Python: the
conditions' illumination, editable values, and a lit desired view."""

import numpy as np
import pytest

import histvs


def test_conditions_set_the_illumination_and_the_blur():
    s = histvs.scenario("paper-6dof")
    histvs.apply_condition(s, "noise+specular")
    il = s.perturb.illumination
    assert il.light is not None and il.light.attached == "camera"
    assert il.material is not None and il.material.ks == pytest.approx(0.2)
    assert il.shadow is None and s.perturb.noise.sigma == 4
    histvs.apply_condition(s, "blur")
    assert not s.perturb.illumination.any()
    assert s.perturb.blur.exposure_s == pytest.approx(0.5 * s.loop.dt)
    assert "ring-light+specular" not in histvs.condition_pairs()
    with pytest.raises(ValueError, match="both set the light"):
        histvs.apply_condition(s, "ring-light+shadow")


def test_values_validate_and_name_the_bad_one():
    light = histvs.PointLight()
    light.attached = "world"
    light.position = np.array([0.1, 0.0, -0.3])
    assert light.position[0] == pytest.approx(0.1)
    with pytest.raises(ValueError, match="'sky'"):
        light.attached = "sky"
    with pytest.raises(ValueError, match="got -2"):
        histvs.Material(0.3, -2).validate()
    blur = histvs.MotionBlur()
    blur.exposure_s = -0.5
    with pytest.raises(ValueError, match="got -0.5"):
        blur.validate()


def test_a_ring_light_keeps_the_desired_centre_and_darkens_the_edges():
    s = histvs.scenario("paper-6dof")
    desired = np.eye(4)
    desired[2, 3] = s.scene.distance_m
    unlit = histvs.SimulatedPlant.from_scenario(s)
    histvs.apply_condition(s, "ring-light")
    lit = histvs.SimulatedPlant.from_scenario(s)
    lit.set_perturbations(s.perturb)
    a, _ = lit.render_at(desired)
    b, _ = unlit.render_at(desired)
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert abs(a[120, 160] - b[120, 160]) <= 1
    assert 0.8 * b.mean() < a.mean() < b.mean()
