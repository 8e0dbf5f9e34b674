"""The rest of the API: methods as editable values, the library's
spellings, features, laws, poses, renderers and scenes, and errors that
carry the library's sentence."""

import copy

import numpy as np
import pytest

import histvs
from conftest import ROOT


def test_methods_by_name_are_editable_values():
    names = histvs.method_names()
    assert "kernel-photometric" in names and "paper" in names
    assert all(histvs.method_description(n) for n in names)
    assert "kernel-photometric" in histvs.describe_methods()
    m = histvs.method("kernel-photometric")
    assert m.stage_names() == "histogram+photometric" and len(m.stages) == 2
    m.stages[0].histogram.bins = 8
    m.stages[0].histogram.window = "gaussian"
    m.control.law = "gauss-newton"
    assert m.stages[0].histogram.bins == 8 and m.to_json()["stages"][0]["bins"] == 8
    assert histvs.method("kernel-photometric").stages[0].histogram.bins == 16  # a new value each time
    c = copy.deepcopy(m)
    c.stages[0].histogram.bins = 4
    assert m.stages[0].histogram.bins == 8
    m.stages.append(histvs.Stage("photometric"))
    assert m.stage_names() == "histogram+photometric+photometric"
    histvs.set_depth_mode(m, "exact")
    assert all(s.histogram.depth == "exact" if s.kind == "histogram" else s.photometric.depth == "exact"
               for s in m.stages)
    servo = histvs.Servo(m)
    assert servo.stage_count == 3 and servo.method.stages[0].histogram.bins == 8
    assert servo.to_json()["method"]["name"] == "kernel-photometric"


def test_enums_are_the_library_spellings():
    sp = histvs.spellings()
    assert sp["status"] == ["running", "stage-switched", "gain-lowered", "converged", "stalled", "scene-lost",
                            "iteration-limit", "failed", "oscillating", "workspace-limit", "rolling"]
    assert sp["control_law"] == ["gauss-newton", "levenberg-marquardt"]
    o = histvs.HistogramGridOptions()
    for w in sp["window"]:
        o.window = w
        assert o.window == w
    with pytest.raises(ValueError, match="window shape.*cell, gaussian, cos2"):
        o.window = "square"
    assert histvs.is_final("converged") and not histvs.is_final("stage-switched")


def test_bad_input_is_a_value_error_with_the_library_sentence(views):
    with pytest.raises(ValueError, match="Unknown method 'fast'"):
        histvs.Servo("fast")
    with pytest.raises(ValueError, match="method must be a method name"):
        histvs.Servo(42)
    with pytest.raises(ValueError, match="call set_desired first"):
        histvs.Servo().step(views["current"], z=0.8)
    with pytest.raises(ValueError, match="Unknown scenario"):
        histvs.scenario("paper-7dof")
    with pytest.raises(ValueError, match="4 x 4 homogeneous matrix"):
        histvs.vector_from_pose(np.eye(3))
    with pytest.raises(ValueError, match=r"last row must be \(0, 0, 0, 1\)"):
        histvs.vector_from_pose(np.ones((4, 4)))
    with pytest.raises(ValueError, match="orthonormal"):
        histvs.vector_from_pose(np.diag([2.0, 1, 1, 1]))
    bad = histvs.StopRules()
    bad.max_iterations = 0
    with pytest.raises(ValueError, match="max_iterations must be at least 1"):
        histvs.Servo(stop=bad)
    with pytest.raises(ValueError, match="stages 0..1"):
        histvs.Servo().stage_name(5)
    with pytest.raises(ValueError):
        histvs.load_scene(str(ROOT / "no-such-scene.yaml"))


def test_a_finished_servo_refuses_to_step_until_set_desired(views):
    stop = histvs.StopRules()
    stop.max_iterations = 2
    servo = histvs.Servo(stop=stop)
    servo.set_desired(views["desired"], z=0.8)
    first = servo.step(views["current"], z=0.8)
    assert first.status == "running" and first.message == "" and first.iteration == 0
    last = servo.step(views["current"], z=0.8)
    assert last.status == "iteration-limit" and last.finished and servo.finished
    assert not last.velocity.any() and "iteration limit" in last.message
    with pytest.raises(ValueError, match="has stopped"):
        servo.step(views["current"], z=0.8)
    servo.set_desired(views["desired"], z=0.8)
    assert servo.step(views["current"], z=0.8).iteration == 0


def test_a_workspace_radius_holds_the_servo_inside_it_then_stops_it(views):
    stop = histvs.StopRules()
    stop.workspace_radius = 1e-4  # the first step of any offset leaves it
    servo = histvs.Servo(stop=stop)
    servo.set_desired(views["desired"], z=0.8)
    s = servo.step(views["current"], z=0.8)
    # Held: sent, but cut to end on the sphere (0.04 s periods; the
    # rotation sent with it bends the centre's path by a few percent).
    assert s.status == "running" and not s.finished
    assert np.linalg.norm(s.velocity[:3]) * 0.04 == pytest.approx(1e-4, rel=0.05)
    assert np.linalg.norm(s.requested[:3]) * 0.04 > 1e-3
    # The views never change, so the law asks to leave at every step: each
    # stage is held for the stall rule's 60 steps, the last then ends.
    for _ in range(400):
        if s.finished:
            break
        s = servo.step(views["current"], z=0.8)
    assert s.status == "workspace-limit" and s.finished and not s.velocity.any()
    assert "workspace radius (0.0001 m from where it started)" in s.message
    assert stop.to_json()["workspace_radius_m"] == 1e-4
    stop.workspace_radius = -1
    with pytest.raises(ValueError, match="workspace_radius must be finite and non-negative"):
        histvs.Servo(stop=stop)


def test_a_stall_of_a_rolled_view_turns_the_camera_about_its_optical_axis(paper6dof, views):
    # The camera rolled by 90 deg at the desired pose, and never moved: the
    # servo stalls, the roll search finds the turn (derivation.md
    # [roll-search]) and sends w_z alone until it has turned back by 90 deg.
    s = paper6dof
    rolled = histvs.compose(histvs.inverse(histvs.pose_from_vector([0, 0, 0, 0, 0, np.radians(90)])), s.scene.desired_pose)
    current, _ = histvs.make_renderer(s.scene).render(rolled)
    stop = histvs.StopRules()
    stop.stall_iterations = 5
    assert stop.to_json()["roll_search"] == {"tries": 3, "step_deg": 15.0, "ratio": 0.95, "sharpness": 2.0, "half_turn_progress": 0.8}
    servo = histvs.Servo(stop=stop)
    servo.set_desired(views["desired"], z=0.8)
    steps = [servo.step(current, z=0.8) for _ in range(60)]
    statuses = [t.status for t in steps]
    first = statuses.index("rolling")
    assert "turns by -90 deg about its optical axis" in steps[first].message
    end = next(k for k in range(first, len(steps)) if steps[k].status != "rolling")
    turn = [t.velocity for t in steps[first:end]]
    assert all(not v[:5].any() for v in turn)
    assert np.degrees(sum(v[5] for v in turn) * 0.04) == pytest.approx(-90, abs=1e-6)
    # Then the stages start again, from stage 1.
    assert steps[end].stage == 0 and steps[first - 1].stage == 1
    stop.roll_search.tries = -1
    with pytest.raises(ValueError, match="tries must be in 0..16"):
        histvs.Servo(stop=stop)


def test_poses_round_trip_in_metres_and_radians():
    r = np.array([0.01, -0.02, 0.8, 0.1, -0.05, 0.2])
    M = histvs.pose_from_vector(r)
    assert M.shape == (4, 4) and M.dtype == np.float64
    assert np.allclose(histvs.vector_from_pose(M), r)
    assert np.allclose(histvs.compose(M, histvs.inverse(M)), np.eye(4))
    assert np.allclose(histvs.log_se3(histvs.exp_se3(r)), r)
    assert np.allclose(histvs.rotation_from_theta_u(r[3:]), M[:3, :3])
    e = histvs.pose_error(histvs.pose_from_vector([0.003, 0.004, 0, 0, 0, np.radians(2)]))
    assert e.translation_m == pytest.approx(0.005) and e.rotation_deg == pytest.approx(2)


def test_histogram_features_and_the_laws(views):
    cur, des = histvs.HistogramGrid(), histvs.HistogramGrid()
    cur.compute(views["current"], 0.8)
    des.compute(views["desired"], 0.8)
    assert cur.window_count == 25 and cur.histograms.shape == (25, 16)
    assert np.allclose(cur.histograms.sum(axis=1), 1)
    assert cur.histogram_jacobian.shape == (25 * 16, 6) and cur.weight_sums.shape == (25,)
    assert len(cur.windows) == 25
    rho, L = histvs.matusita(cur, des)
    assert rho.shape == (25,) and L.shape == (25, 6) and (rho > 0).all()
    e, J = histvs.bin_residuals(cur, des)
    assert e.shape == (400,) and J.shape == (400, 6)
    assert np.isclose((e ** 2).reshape(25, 16).sum(axis=1), rho).all()
    _, J_goal = histvs.bin_residuals(cur, des, jacobian_from=des)
    assert not np.array_equal(J, J_goal)

    ne = histvs.NormalEquations()
    ne.H = J.T @ J
    ne.g = J.T @ e
    v = histvs.velocity(ne.H, ne.g, "gauss-newton", 1.0)
    assert np.allclose(v, -np.linalg.solve(ne.H, ne.g))
    assert np.array_equal(histvs.velocity(ne, histvs.ControlOptions()), histvs.velocity(ne.H, ne.g))
    law = histvs.VelocityLaw()
    assert np.array_equal(law.step(ne, 0), histvs.velocity(ne)) and law.mu == 1e-3
    with pytest.raises(ValueError, match="finite"):
        histvs.velocity(np.full((6, 6), np.nan), np.zeros(6))


def test_the_photometric_feature_and_a_stage_feature(views):
    p = histvs.Photometric()
    assert not p.has_desired
    p.set_desired(views["desired"])
    ne = p.normal_equations(views["current"], 0.8)
    L, e = p.interaction(views["current"], 0.8)
    assert L.shape[1] == 6 and L.shape[0] == e.shape[0] == ne.count
    assert np.allclose(L.T @ L, ne.H) and np.allclose(L.T @ e, ne.g)
    ne_depth = p.normal_equations(views["current"], depth=views["current_depth"])
    assert not np.array_equal(ne_depth.H, ne.H)

    f = histvs.make_feature(histvs.method("kernel-photometric").stages[0])
    f.set_desired(views["desired"], z=0.8)
    assert f.name == "histogram" and f.evaluate(views["current"], z=0.8).feature_error > 0
    assert 0 <= histvs.untextured_fraction(views["current"]) < 0.1


def test_renderers_and_scene_files():
    r = histvs.PlanarRenderer(histvs.procedural_texture(), 0.36, 0.258, supersampling=2)
    image, depth = r.render(histvs.pose_from_vector([0, 0, 0.2, 0, 0, 0]))
    assert r.uncovered == 0 and np.allclose(depth, 0.2, atol=1e-6) and image.std() > 10
    _, far = r.render(histvs.pose_from_vector([0, 0, 2.0, 0, 0, 0]))
    assert r.uncovered > 0 and (far == 0).any()

    scene = histvs.load_scene(str(ROOT / "sim" / "scenes" / "plane-with-objects.yaml"))
    assert len(scene.surfaces) >= 2 and scene.surfaces[0].kind == "plane"
    rc = histvs.RaycastRenderer(histvs.RaycastScene(scene), threads=1)
    image, depth, ids = rc.render_with_ids(histvs.pose_from_vector([0, 0, 0.7, 0, 0, 0]))
    assert ids.dtype == np.int32 and set(np.unique(ids)) >= {0, 1} and depth[ids >= 0].min() > 0
    with pytest.raises(ValueError, match="size"):
        histvs.parse_scene("surfaces:\n  - kind: plane\n    size: [-1, 1]\n")

    s = histvs.scenario("paper-nonplanar")
    assert s.scene.raycast_scene is not None
    nonplanar = histvs.make_renderer(s.scene)
    image, depth = nonplanar.render(s.scene.desired_pose)
    assert depth.min() < 0.79 and nonplanar.label == s.scene.scene_name


def test_scenarios_are_editable_and_run(tmp_path):
    assert "paper-6dof" in histvs.scenario_names()
    s = histvs.scenario("paper-4dof")
    s.stop.max_iterations = 5
    s.init = np.array([0.005, 0, 0, 0, 0, 0])
    histvs.apply_condition(s, "noise")
    assert s.perturb.noise.sigma > 0 and s.perturb.any()
    records = []
    run = histvs.run_scenario(s, progress=records.append)
    assert run.summary.iterations == 5 == len(records) and run.summary.termination == "iteration-limit"
    assert run.desired.shape == (240, 320) and run.servo["status"] == "iteration-limit"
    assert "iteration" in run.summary.trajectory_csv().splitlines()[0]
    assert histvs.paper_occluder().area_fraction == pytest.approx(0.15)
