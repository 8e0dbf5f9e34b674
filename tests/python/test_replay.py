"""histvs.replay and histvs.RecordedSequence (docs/replay.md): a recorded
sequence through the servo from Python, as `histvs replay` runs it."""

import json
import pathlib
import subprocess

import numpy as np
import pytest

import histvs

CASTLE = pathlib.Path("/usr/share/visp-images-data/ViSP-images/mbt-depth/Castle-simu")
CASTLE_CAMERA = histvs.Camera(700, 700, 320, 240)


def approach(scenario, n):
    """The planar renderer's frames along the straight path from the
    scenario's offset to its goal, with their poses: (image, None, cMo)."""
    s = scenario
    r = histvs.make_renderer(s.scene)
    xi = histvs.log_se3(histvs.pose_from_vector(s.init))
    frames = []
    for k in range(n):
        cdMc = histvs.exp_se3(xi * (1 - k / (n - 1)))
        cMo = histvs.compose(histvs.inverse(cdMc), s.scene.desired_pose)
        frames.append((r.render(cMo)[0], None, cMo))
    return frames


def test_replay_gives_each_frame_the_command_a_servo_of_ones_own_gives(paper6dof):
    frames = approach(paper6dof, 8)
    s = paper6dof
    result = histvs.replay(frames[-1], frames, s.scene.camera, z=s.scene.constant_z)
    assert len(result.records) == 8 and result.method == "kernel-photometric"
    servo = histvs.Servo("kernel-photometric", s.scene.camera)
    servo.set_desired(frames[-1][0], z=s.scene.constant_z)
    for record, (image, _, _) in zip(result.records, frames):
        step = servo.step(image)
        assert np.array_equal(record.velocity, step.velocity)
        assert record.status == step.status
    # Poses judge the commands: all but the last frame (the goal) have an angle.
    assert result.angle_count == 7 and result.records[-1].angle_deg is None
    assert result.median_angle_deg is not None and result.median_angle_deg < 90
    columns = result.columns()
    assert columns["velocity"].shape == (8, 6) and np.isnan(columns["angle_deg"][-1])
    assert result.to_json()["goal_angle"]["frames"] == 7
    assert result.to_csv().count("\n") == 9


def test_replay_needs_a_depth_and_names_a_bad_frame(paper6dof):
    frames = approach(paper6dof, 3)
    camera = paper6dof.scene.camera
    with pytest.raises(ValueError, match="pass z"):
        histvs.replay(frames[-1], frames, camera)
    bad = frames[:2] + [(np.zeros((200, 320), np.uint8), None, None)]
    with pytest.raises(ValueError, match=r"frame 2: .*expected \(240, 320\)"):
        histvs.replay(frames[-1], bad, camera, z=0.8)
    with pytest.raises(ValueError, match="tuple"):
        histvs.replay(frames[-1], [frames[0][0]], camera, z=0.8)


def test_an_exception_of_the_frames_reaches_the_caller(paper6dof):
    frames = approach(paper6dof, 3)

    def failing():
        yield frames[0]
        raise KeyError("the camera unplugged")

    with pytest.raises(KeyError, match="unplugged"):
        histvs.replay(frames[-1], failing(), paper6dof.scene.camera, z=0.8)


@pytest.mark.skipif(not CASTLE.exists(), reason="visp-images-data's Castle-simu is not installed")
def test_castle_simu_from_python_matches_the_cli(cli, tmp_path):
    seq = histvs.RecordedSequence(
        CASTLE_CAMERA, images=str(CASTLE / "Images/Image_%04d.pgm"), depth_maps=str(CASTLE / "Depth/Depth_%04d.bin"),
        depth_extrinsics=histvs.pose_from_vector([0.05, 0, 0, 0, 0, 0]),
        poses=str(CASTLE / "CameraPose/Camera_%03d.txt"), step=4)
    assert seq.numbers == list(range(1, 41, 4)) and len(seq) == 10 and (seq.width, seq.height) == (640, 480)
    desired = seq.load(40)
    assert desired.depth.dtype == np.float32 and desired.cMo.shape == (4, 4)
    result = histvs.replay(desired, seq, CASTLE_CAMERA)
    subprocess.run([cli, "replay", "--images", str(CASTLE / "Images/Image_%04d.pgm"), "--depth-maps",
                    str(CASTLE / "Depth/Depth_%04d.bin"), "--depth-extrinsics", "0.05,0,0,0,0,0", "--poses",
                    str(CASTLE / "CameraPose/Camera_%03d.txt"), "--camera", "700,700,320,240", "--step", "4",
                    "--desired-frame", "40", "--quiet", "--no-plots", "--out", str(tmp_path)], check=True,
                   stdout=subprocess.DEVNULL)
    assert (tmp_path / "replay.csv").read_text() == result.to_csv()
    written = json.loads((tmp_path / "replay.json").read_text())
    assert written["goal_angle"] == result.to_json()["goal_angle"]
    assert [r.number for r in result.records] == seq.numbers
