"""Videos (ite.figures.video, ite video): frames are the evaluation, the MP4 is H.264, bad input refused."""

import json

import numpy as np
import pytest
from helpers import result_document

from ite.adapt.result import AdaptationResult
from ite.cli import main
from ite.figures import video
from ite.settings import RealityGap, SimulationSettings
from ite.sim.controller import random_gaits, tripod
from ite.sim.simulation import make_evaluator

SHORT = SimulationSettings(duration=1.0)


@pytest.mark.parametrize(
    ("damage", "seed", "fps"), [("none", None, 25), ("leg-1", 3, 20), ("short-4", 7, 100)]
)
def test_the_body_drawn_is_the_evaluators_path_at_the_frames_times(damage, seed, fps):
    gap = RealityGap() if seed is not None else None
    params = random_gaits(np.random.default_rng(2), 1)[0]
    with make_evaluator(damage, SHORT, gap, seed) as evaluator:
        clip = video.render_clip(evaluator, params, "test", "modified", fps=fps, size=(96, 64))
        reference = evaluator.evaluate(params[None, :])
    step = 100 // fps
    assert len(clip.frames) == 100 // step + 1 and clip.frames.shape[1:] == (64, 96, 3)
    np.testing.assert_allclose(clip.times, np.arange(0, 101, step) / 100)
    # Frame 0 is the start; frame k shows sample k * step, the path's row k * step - 1.
    assert np.array_equal(clip.body_xy[0], [0.0, 0.0])
    assert np.array_equal(clip.body_xy[1:], reference.path[0, step - 1 :: step])
    assert np.array_equal(clip.evaluation.path, reference.path)


def test_fps_and_size_are_checked():
    assert video.check_fps(25) == 25
    for bad in (0, 3, 30, 200):
        with pytest.raises(ValueError, match="must divide 100"):
            video.check_fps(bad)
    assert video.check_size((640, 480)) == (640, 480)
    with pytest.raises(ValueError, match="even"):
        video.check_size((641, 480))


def mp4_is_h264(path):
    data = path.read_bytes()
    return data[4:8] == b"ftyp" and b"avc1" in data


@pytest.fixture(scope="module")
def short_config(tmp_path_factory):
    path = tmp_path_factory.mktemp("config") / "short.yaml"
    path.write_text("simulation: {duration: 1.0}\n")
    return path


def test_ite_video_of_a_gait_writes_an_h264_mp4(tmp_path, short_config, capsys):
    out = tmp_path / "tripod.mp4"
    argv = ["video", "--gait", "tripod", "--config", str(short_config), "--size", "160x120", "-o", str(out)]
    assert main(argv) == 0
    assert "26 frames at 25 fps" in capsys.readouterr().out
    assert mp4_is_h264(out)
    import imageio.v2 as imageio

    frames = [frame for frame in imageio.get_reader(out, format="FFMPEG")]  # its len() is inf
    assert len(frames) == 26 and frames[0].shape == (120, 160, 3)


def test_ite_video_replays_a_result_on_its_robot(tmp_path, short_map, capsys):
    map_dir, _ = short_map
    config = tmp_path / "short.yaml"
    config.write_text("simulation: {duration: 1.0}\nadaptation: {max_trials: 3}\n")
    result = tmp_path / "result.json"
    adapt = ["adapt", "--map", str(map_dir), "--damage", "leg-3", "--seed", "2", "--config", str(config)]
    assert main([*adapt, "-o", str(result)]) == 0
    document = json.loads(result.read_text())
    out = tmp_path / "answer.mp4"
    assert main(["video", "--result", str(result), "--fps", "10", "--size", "96x64", "--out", str(out)]) == 0
    assert mp4_is_h264(out) and "11 frames" in capsys.readouterr().out
    subject = video.result_subject(AdaptationResult.read(result))
    assert (subject.damage, subject.seed, subject.variant) == ("leg-3", 2, "original")
    np.testing.assert_array_equal(subject.params, document["best_params"])

    # A result whose recorded walk is not the replayed one fails after
    # rendering: it writes no video and leaves no folder made for it.
    document["max_forward"] += 0.01
    result.write_text(json.dumps(document))
    nested = tmp_path / "new" / "videos" / "answer.mp4"
    capsys.readouterr()
    assert main(["video", "--result", str(result), "--fps", "10", "--size", "96x64", "-o", str(nested)]) == 1
    assert "does not reproduce the walk it measured" in capsys.readouterr().err
    assert not (tmp_path / "new").exists()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"fitness": "original"}, "fitness is not a mapping with a name"),
        ({"fitness": {"weights": [0.6, 0.4]}}, "fitness is not a mapping with a name"),
        ({"seed": [1, 2]}, "seed is not an integer"),
        ({"damage": 3}, "damage is not a string"),
        ({"simulation": [0.01]}, "simulation is not a mapping"),
        ({"simulation": {"duration": -1.0}}, "simulation.duration must be a finite number > 0"),
        ({"best_params": ["fast"]}, "best_params is not a list of numbers"),
        ({"drop": ("max_forward", "path")}, "lacks max_forward, path"),
        ({"best_params": None}, "holds no best_params to replay"),
    ],
)
def test_ite_video_names_what_is_wrong_with_a_malformed_result(tmp_path, capsys, change, message):
    document = result_document(**change)
    result = tmp_path / "result.json"
    result.write_text(json.dumps(document))
    out = tmp_path / "out.mp4"
    assert main(["video", "--result", str(result), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not out.exists()


@pytest.mark.parametrize(
    ("case", "status", "message"),
    [
        ("not a result", 1, "is not an adaptation result"),
        ("a JSON list, no result", 1, "is a JSON list, not an object"),
        ("a cell not in the map", 1, "cell 15624 is not in the map"),
        ("a row out of range", 1, "--row 5 is out of range"),
        ("an unwritable output", 1, "cannot write"),
        ("an unknown damage", 1, "unknown damage 'leg-7'"),
        ("fps not dividing 100", 1, "fps must divide 100"),
        ("an odd size", 1, "even number of pixels"),
        ("a size that is no size", 2, "WIDTHxHEIGHT"),
        ("--cell without --map", 1, "--cell goes with --map"),
        ("--seed with --result", 1, "--seed does not go with --result"),
    ],
)
def test_ite_video_bad_input(tmp_path, short_map, short_config, capsys, case, status, message):
    out = tmp_path / "out.mp4"
    not_result = tmp_path / "notes.json"
    not_result.write_text("[1, 2]" if case == "a JSON list, no result" else "not json")
    gaits = tmp_path / "gaits.csv"
    np.savetxt(gaits, np.vstack([tripod()] * 2), delimiter=",")
    blocker = tmp_path / "file"
    blocker.write_text("")
    base = ["video", "--config", str(short_config), "--size", "96x64"]
    argv = {
        "not a result": ["--result", str(not_result)],
        "a JSON list, no result": ["--result", str(not_result)],
        "a cell not in the map": ["--map", str(short_map[0]), "--cell", "15624"],
        "a row out of range": ["--params", str(gaits), "--row", "5"],
        "an unwritable output": ["--gait", "tripod", "-o", str(blocker / "x.mp4")],
        "an unknown damage": ["--gait", "tripod", "--damage", "leg-7"],
        "fps not dividing 100": ["--gait", "tripod", "--fps", "30"],
        "an odd size": ["--gait", "tripod", "--size", "97x64"],
        "a size that is no size": ["--gait", "tripod", "--size", "big"],
        "--cell without --map": ["--gait", "tripod", "--cell", "3"],
        "--seed with --result": ["--result", str(not_result), "--seed", "1"],
    }[case]
    if "-o" not in argv:
        argv = [*argv, "-o", str(out)]
    capsys.readouterr()
    if status == 2:
        with pytest.raises(SystemExit) as exit_info:
            main([*base, *argv])
        assert exit_info.value.code == 2
    else:
        assert main([*base, *argv]) == status
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not out.exists() and not (blocker / "x.mp4").exists()
    assert not list(tmp_path.glob(".*.mp4"))  # no temporary file left either


def test_the_html_page_embeds_the_video(tmp_path):
    import base64
    import re

    mp4 = tmp_path / "v.mp4"
    video.write_mp4(np.zeros((3, 64, 96, 3), np.uint8), mp4, fps=25)
    page = video.html_page(mp4, "A <title>", "caption & more")
    assert "data:video/mp4;base64," in page and "A &lt;title&gt;" in page and "caption &amp; more" in page
    embedded = re.search(r'src="data:video/mp4;base64,([A-Za-z0-9+/=]+)"', page)[1]
    assert base64.b64decode(embedded) == mp4.read_bytes()


def test_a_video_page_too_large_for_a_browsers_frame_is_refused(tmp_path):
    # The report embeds the page as a data: URL (base64 of a page holding the MP4 in base64):
    # an MP4 of 1.6 MB makes one of about 2.8 MiB, above the 2 MiB Chromium opens in a frame.
    mp4 = tmp_path / "big.mp4"
    mp4.write_bytes(np.random.default_rng(0).bytes(1_600_000))
    with pytest.raises(ValueError, match=r"data: URL of 2\.[0-9] MiB, above the 2 MiB"):
        video.html_page(mp4, "t", "c")
    mp4.write_bytes(mp4.read_bytes()[:1_000_000])
    assert len(video.html_page(mp4, "t", "c")) < video.DATA_URL_LIMIT


@pytest.fixture(scope="module")
def walking_clips():
    """The tripod and a random gait walking 1 s on the intact robot, 10 frames a second."""
    params = [tripod(), random_gaits(np.random.default_rng(8), 1)[0]]
    with make_evaluator("none", SHORT) as evaluator:
        return [video.render_clip(evaluator, p, "test", "original", fps=10, size=(160, 120)) for p in params]


def test_a_clip_shows_a_scene_that_changes_as_the_robot_walks(walking_clips):
    frames = walking_clips[0].frames.astype(int)
    # Not a uniform or black picture: many colours, in every frame.
    assert all(len(np.unique(frame.reshape(-1, 3), axis=0)) > 50 for frame in frames)
    # The picture changes from frame to frame as the robot moves (and its path is drawn).
    differences = [np.abs(frames[k + 1] - frames[k]).mean() for k in range(len(frames) - 1)]
    assert min(differences) > 0.05 and np.abs(frames[-1] - frames[0]).mean() > 1.0


def test_the_path_is_traced_on_the_floor():
    # The same 2 s walk with two path colours: only the trace differs, and it grows with
    # the walk (the body hides part of it), so the pictures match at the start and not later.
    with make_evaluator("none", SimulationSettings(duration=2.0)) as evaluator:
        clips = [
            video.render_clip(evaluator, tripod(), "t", v, fps=10, size=(320, 240))
            for v in ("original", None)
        ]
    difference = np.abs(clips[0].frames.astype(int) - clips[1].frames.astype(int)).sum(axis=-1)
    changed = (difference > 30).sum(axis=(1, 2))
    assert changed[0] <= 2 and np.mean(changed[-5:]) > 15, changed
    assert np.linalg.norm(clips[0].body_xy[-1] - clips[0].body_xy[0]) > 0.1  # the body moved


def test_side_by_side_puts_the_first_walk_on_the_left(walking_clips):
    left, right = walking_clips
    frames = video.side_by_side(left, right)
    assert frames.shape == (len(left.frames), 120, 320, 3)
    assert np.array_equal(frames[:, :, :160], left.frames) and np.array_equal(
        frames[:, :, 160:], right.frames
    )
    assert not np.array_equal(left.frames, right.frames)  # two different walks


def test_a_walk_of_another_backend_is_not_drawn_as_if_it_were_the_c_librarys():
    document = result_document(
        simulation={"timestep": 0.01, "duration": 1.0, "layout": "36", "backend": "warp"},
        reality_gap={"friction": 0.2, "mass": 0.1, "gain": 0.1, "heading_deg": 5.0},
    )
    with pytest.raises(ValueError, match=r"simulation\.backend 'warp'"):
        video.result_subject(AdaptationResult.from_dict(document)).clip()
