"""NumPy arrays in: read in place with their strides, copied only where the
library keeps them (the desired frame), and a ValueError with a sentence
for every array the library cannot read as it is."""

import numpy as np
import pytest

import histvs
from conftest import padded

W, H = 320, 240


@pytest.fixture()
def servo(views):
    s = histvs.Servo("kernel-photometric")
    s.set_desired(views["desired"], z=0.8)
    return s


def steps_equal(a, b):
    return (np.array_equal(a.velocity, b.velocity) and a.feature_error == b.feature_error and a.status == b.status
            and a.stage == b.stage)


def test_renders_are_new_arrays_and_plant_frames_are_views_of_its_buffers(paper6dof):
    r = histvs.make_renderer(paper6dof.scene)
    a, da = r.render(paper6dof.scene.desired_pose)
    b, db = r.render(paper6dof.scene.desired_pose)
    assert a.dtype == np.uint8 and da.dtype == np.float32 and a.shape == (H, W) == da.shape
    assert not np.shares_memory(a, b) and np.array_equal(a, b) and np.array_equal(da, db)
    plant = histvs.SimulatedPlant.from_scenario(paper6dof)
    first, depth, z = plant.observe()
    second = plant.observe()[0]
    assert np.shares_memory(first, second) and not first.flags.writeable and z == 0.8
    assert depth.dtype == np.float32


def test_the_desired_frame_is_copied(views):
    desired = views["desired"].copy()
    a, b = histvs.Servo(), histvs.Servo()
    a.set_desired(desired, z=0.8)
    b.set_desired(views["desired"], z=0.8)
    desired[:] = 0  # the servo kept its own copy
    for _ in range(3):
        assert steps_equal(a.step(views["current"], z=0.8), b.step(views["current"], z=0.8))


def test_a_strided_view_gives_what_its_contiguous_copy_gives(views):
    desired, current = views["desired"], views["current"]
    depth = views["current_depth"]
    a = histvs.Servo()
    b = histvs.Servo()
    a.set_desired(desired, z=0.8)
    b.set_desired(padded(desired), z=0.8)
    for _ in range(3):
        assert steps_equal(a.step(current, depth, 0.8), b.step(padded(current), padded(depth), 0.8))

    grid_a, grid_b = histvs.HistogramGrid(), histvs.HistogramGrid()
    grid_a.compute(current, depth=depth)
    grid_b.compute(padded(current), depth=padded(depth))
    assert np.array_equal(grid_a.histograms, grid_b.histograms)
    assert np.array_equal(grid_a.histogram_jacobian, grid_b.histogram_jacobian)

    p = histvs.Photometric()
    p.set_desired(padded(desired))
    ne_a, ne_b = p.normal_equations(current, 0.8), p.normal_equations(padded(current), 0.8)
    assert np.array_equal(ne_a.H, ne_b.H) and np.array_equal(ne_a.g, ne_b.g)


def test_read_only_arrays_are_read_in_place(views, servo):
    image = views["current"].copy()
    image.setflags(write=False)
    assert servo.step(image, z=0.8).status == "running"


def bad_images():
    good = np.zeros((H, W), np.uint8)
    wide = np.zeros((H, 2 * W), np.uint8)
    misaligned = np.frombuffer(bytes(H * W * 4 + 1), np.uint8)[1:].view(np.float32).reshape(H, W)
    odd_stride = np.ndarray((H, W), np.float32, buffer=bytearray(H * (W * 4 + 2)), strides=(W * 4 + 2, 4))
    return [
        ("image", [[0] * W] * H, "must be a NumPy array of uint8, got list"),
        ("image", good.astype(np.float64), "must be a NumPy array of uint8, got dtype float64"),
        ("image", good.astype(np.uint16), "must be a NumPy array of uint8, got dtype uint16"),
        ("image", np.zeros(W * H, np.uint8), r"2-dimensional array \(height, width\), got 1 dimensions"),
        ("image", np.zeros((H, W, 3), np.uint8), "convert a colour image to grey first"),
        ("image", np.zeros((120, 160), np.uint8), r"has shape \(120, 160\), expected \(240, 320\)"),
        ("image", np.zeros((W, H), np.uint8), r"has shape \(320, 240\), expected \(240, 320\)"),
        ("image", wide[:, ::2], "pixels in a row must be adjacent .column stride 1 byte., got a column stride of 2"),
        ("image", np.zeros((W, H), np.uint8).T, "got a column stride of 240 bytes"),
        ("image", good[::-1], "row stride must be a whole number of 1-byte elements and at least one row"),
        ("depth", good.astype(np.float64), "must be a NumPy array of float32, got dtype float64"),
        ("depth", good.astype(">f4"), "must be a NumPy array of float32, got dtype >f4"),
        ("depth", np.zeros((H, W - 1), np.float32), r"has shape \(240, 319\), expected \(240, 320\)"),
        ("depth", odd_stride, "row stride must be a whole number of 4-byte elements"),
        ("depth", misaligned, "must be aligned to 4 bytes"),
    ]


@pytest.mark.parametrize("which,array,message", bad_images())
def test_an_array_the_library_cannot_read_is_a_value_error(servo, views, which, array, message):
    image = array if which == "image" else views["current"]
    depth = array if which == "depth" else None
    with pytest.raises(ValueError, match=message):
        servo.step(image, depth, 0.8)
    with pytest.raises(ValueError, match=message):
        servo.set_desired(image, depth, 0.8)


def test_features_check_their_size_too(views):
    small = np.zeros((120, 160), np.uint8)
    with pytest.raises(ValueError, match=r"expected \(240, 320\)"):
        histvs.HistogramGrid().compute(small)
    with pytest.raises(ValueError, match=r"expected \(240, 320\)"):
        histvs.Photometric().set_desired(small)
    with pytest.raises(ValueError, match="float64"):
        histvs.HistogramGrid().compute_intensities(views["current"], 0.8)
    with pytest.raises(ValueError, match=r"expected \(240, 320\)"):
        histvs.make_feature(histvs.Stage("photometric")).evaluate(small)
