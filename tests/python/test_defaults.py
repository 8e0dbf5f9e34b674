"""Defaults that do not surprise (issue 32): each test here fails without
its mend."""

import numpy as np
import pytest

import histvs


def test_a_scene_is_the_default_scenarios_and_its_depth_follows_its_distance():
    scene = histvs.Scene()
    default = histvs.scenario("paper-6dof").scene
    assert (scene.distance_m, scene.constant_z) == (default.distance_m, default.constant_z) == (0.8, 0.8)
    assert (scene.plane_width_m, scene.plane_height_m) == (1.44, 1.032)
    scene.distance_m = 0.5
    assert scene.constant_z == 0.5
    scene.constant_z = 0.45  # set apart: it stays
    scene.distance_m = 0.6
    assert scene.constant_z == 0.45


def test_step_takes_the_depth_the_desired_frame_was_set_with(views):
    servo = histvs.Servo("photometric")
    servo.set_desired(views["desired"], z=0.8)
    implicit = servo.step(views["current"])
    servo.set_desired(views["desired"], z=0.8)
    explicit = servo.step(views["current"], z=0.8)
    assert np.array_equal(implicit.velocity, explicit.velocity)
    servo.set_desired(views["desired"], z=0.8)
    assert not np.array_equal(servo.step(views["current"], z=1.0).velocity, explicit.velocity)


def test_messages_name_the_python_functions():
    servo = histvs.Servo()
    with pytest.raises(ValueError, match="set_desired") as e:
        servo.step(np.zeros((240, 320), np.uint8))
    assert "setDesired" not in str(e.value)


def test_a_bad_depth_pixel_is_named_as_numpy_indexes_it(views):
    grid = histvs.HistogramGrid(histvs.HistogramGridOptions(), histvs.Camera(), 320, 240)
    depth = np.full((240, 320), 0.8, np.float32)
    depth[5, 7] = -1  # row 5, column 7
    with pytest.raises(ValueError, match=r"\[5, 7\] \(row 5, column 7\)"):
        grid.compute(views["current"], depth=depth)


def test_a_stride_of_one_byte_is_singular():
    with pytest.raises(ValueError, match="column stride of 2 bytes") as e:
        histvs.Servo().set_desired(np.zeros((240, 640), np.uint8)[:, ::2])
    assert "(column stride 1 byte)" in str(e.value)


def test_a_raw_depth_map_is_prepared_as_the_depth_modes_prepare_it(views):
    # A band of pixels that measured nothing (0), as a sensor's holes: the
    # grids prepare the maps as the exact mode does, so their bin residuals
    # give the exact-mode feature's normal equations. Without the
    # preparation the grid refuses the zeros (or, had a user put that band
    # 100 m away, reads a different map).
    current, desired = views["current_depth"].copy(), views["desired_depth"].copy()
    current[:, :40] = 0
    desired[:, :40] = 0
    options, camera = histvs.HistogramGridOptions(), histvs.Camera()
    grid_c, grid_d = histvs.HistogramGrid(options, camera), histvs.HistogramGrid(options, camera)
    grid_c.compute(views["current"], depth=current)
    grid_d.compute(views["desired"], depth=desired)
    e, J = histvs.bin_residuals(grid_c, grid_d)
    stage = histvs.Stage("histogram")
    stage.histogram.depth = "exact"
    feature = histvs.make_feature(stage, camera)
    feature.set_desired(views["desired"], desired, 0.8)
    ne = feature.evaluate(views["current"], current, 0.8)
    assert np.allclose(ne.H, J.T @ J, rtol=1e-12, atol=0)
    assert np.allclose(ne.g, J.T @ e, rtol=1e-12, atol=0)
    far = current.copy()
    far[:, :40] = 100.0
    grid_far = histvs.HistogramGrid(options, camera)
    grid_far.compute(views["current"], depth=far)
    assert not np.allclose(grid_far.histogram_jacobian, grid_c.histogram_jacobian)


def test_a_study_with_no_methods_runs_those_that_fit_the_camera(tmp_path):
    grey = histvs.default_methods()
    assert "kernel-photometric" in grey and not any(m.startswith(("colour", "chromaticity", "hue")) for m in grey)
    assert set(histvs.default_methods(colour=True)) == set(histvs.method_names())
    o = histvs.CompareOptions()
    o.scenario = "paper-4dof"
    o.draws = 1
    o.max_iterations = 2
    result = histvs.run_compare(o, str(tmp_path / "grey"), threads=2)
    assert sorted({r["method"] for r in result.rows}) == sorted(grey)
    o.methods = ["chromaticity-zncc"]
    with pytest.raises(ValueError, match="add --colour"):
        o.validate()
