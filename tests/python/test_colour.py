"""Colour and the other stage kinds from Python: the zncc, orientation,
mutual-information, colour and combined stage options as editable values,
colour renderers and frames, and the colour methods in a closed loop."""

import numpy as np
import pytest

import histvs


def test_every_stage_kind_has_its_options():
    sp = histvs.spellings()
    assert sp["stage_kind"] == ["histogram", "photometric", "zncc", "orientation", "mutual-information", "colour",
                                "combined"]
    assert sp["colour_space"] == ["rgb", "rg-chromaticity", "hue-saturation"]
    assert sp["feature_weighting"] == ["none", "residual-count", "desired-trace"]
    s = histvs.Stage("zncc")
    s.zncc.tiles_x = 4
    assert s.to_json()["tiles"] == [4, 6]
    s = histvs.Stage("orientation")
    s.orientation.bins = 16
    assert s.to_json()["bins"] == 16
    s = histvs.Stage("mutual-information")
    s.mutual_information.bins = 12
    s.mutual_information.hessian = "current"
    assert s.to_json()["bins"] == 12 and s.to_json()["hessian"] == "current"
    s = histvs.Stage("colour")
    assert s.colour.space == "rg-chromaticity" and s.colour.planes() == 2
    s.colour.space = "rgb"
    s.colour.bins = 8
    assert s.to_json()["space"] == "rgb" and s.to_json()["planes"] == 3 and s.to_json()["bins"] == 8
    with pytest.raises(ValueError, match="colour space.*rgb, rg-chromaticity, hue-saturation"):
        s.colour.space = "lab"
    c = histvs.Stage("combined")
    with pytest.raises(ValueError, match="two or more"):
        c.validate()
    c.combined.features = ["histogram", "orientation"]
    c.combined.weighting = "residual-count"
    assert c.name() == "combined histogram&orientation"
    assert [f["kind"] for f in c.to_json()["features"]] == ["histogram", "orientation"]
    for name in ("colour-photometric", "chromaticity-zncc", "hue-zncc", "histogram-orientation-photometric",
                 "chromaticity-orientation-zncc", "orientation-zncc", "normalized-zncc", "mi"):
        assert name in histvs.method_names()
    assert histvs.method("chromaticity-zncc").stage_names() == "colour+zncc"


def test_colour_renderers_and_frames():
    r = histvs.PlanarRenderer(None, 1.44, 1.032, histvs.Camera(386, 386, 160, 120), 320, 240, colour=True)
    pose = histvs.pose_from_vector([0, 0, 0.8, 0, 0, 0])
    rgb, depth = r.render_colour(pose)
    grey, _ = r.render(pose)
    assert rgb.shape == (240, 320, 3) and rgb.dtype == np.uint8 and depth.shape == (240, 320)
    luma = np.rint(rgb.astype(float) @ np.array([0.299, 0.587, 0.114]))
    assert np.abs(luma - grey).max() <= 1
    with pytest.raises(ValueError, match="scene is grey"):
        histvs.PlanarRenderer().render_colour(pose)

    planes = np.ascontiguousarray(rgb.transpose(2, 0, 1))
    f = histvs.make_feature(histvs.Stage("colour"), histvs.Camera(386, 386, 160, 120))
    f.set_desired(grey, z=0.8, colour=planes)
    ne = f.evaluate(grey, z=0.8, colour=planes)
    assert ne.feature_error < 1e-12 and ne.count == 2 * 25 * 16
    with pytest.raises(ValueError, match="the frame is grey"):
        f.evaluate(grey, z=0.8)
    with pytest.raises(ValueError, match="three uint8 arrays"):
        f.evaluate(grey, z=0.8, colour=[planes[0]])


def test_a_colour_method_converges_on_the_colour_scene():
    s = histvs.scenario("paper-4dof")
    s.scene.colour = True
    s.method = histvs.method("chromaticity-zncc")
    run = histvs.run_scenario(s)
    assert run.summary.success, run.summary.brief_report()
    assert run.summary.final_error.translation_m < 1e-3

    o = histvs.CompareOptions()
    o.colour = True
    assert o.to_json()["colour"] is True
