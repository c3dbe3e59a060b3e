"""The walk video: its overlay (time, gait, phases, feet in stance) is in the frames, it is cheap
(few frames, no multisampling, parts rendered in parallel and joined), and it fails whole."""

from __future__ import annotations

import copy
import os
import subprocess
import sys

import imageio.v2 as imageio
import numpy as np
import pytest
from conftest import REPO, compiled

from modkit.controller import TROT, gait_offsets
from modkit.report import video
from modkit.sim.walking import WalkSettings, walk


@pytest.fixture(scope="module")
def trot():
    """Eight seconds of the quadruped's hard-coded trot, with the poses kept for a video."""
    c = compiled("quadruped")
    labels = tuple(l.label for l in c.limb_map.limbs)
    offsets = gait_offsets(labels, TROT)
    return c, walk(c, None, 0.0, offsets, WalkSettings(duration=8.0), mode="fixed",
                   fixed_offsets=offsets, keep_qpos=True)


def read_video(path):
    reader = imageio.get_reader(path)
    try:
        return reader.get_meta_data(), np.array([frame for frame in reader])
    finally:
        reader.close()


def test_the_overlay_says_time_gait_phases_and_stance(trot):
    c, record = trot
    texts = video.frame_texts(record, 5)
    assert len(texts) == len(record.qpos[::5]) == 400 // 5
    first, last = texts[0], texts[-1]
    assert first.names.split("\n") == ["time", "gait", "phases", ""]  # 4 limbs: one row of phases
    first_limb = record.limbs[0]
    assert first.values.startswith(f"0.0 s\nforming (first cycle)\ndegrees from {first_limb}:\n")
    when, gait, status, phases = last.values.splitlines()
    assert when == f"{record.times[5 * (len(texts) - 1)]:.1f} s"
    assert gait == "trot (R1L2)(R2L1)" and status == f"locked, degrees from {first_limb}:"
    # each limb's phase minus the first limb's: a trot's diagonal pairs are half a cycle apart
    shown = dict(zip(phases.split()[::2], map(int, phases.split()[1::2])))
    assert set(shown) == set(record.limbs) and shown[record.limbs[0]] == 0
    assert abs(shown["R1"] - shown["L2"]) % 360 in (0, 1, 359)
    assert abs(shown["R1"] - shown["L1"]) in range(178, 183)
    # stance marks follow the load cells: over the trot each foot is sometimes down, sometimes up
    stance = np.array([t.stance for t in texts])
    assert stance.shape == (len(texts), 4) and stance.any(axis=0).all() and (~stance).any(axis=0).all()


def test_the_feet_map_is_a_top_view_with_forward_up():
    feet = video.foot_map(compiled("quadruped"))
    places = dict(zip(feet.labels, feet.places))
    assert all(0.0 <= u <= 1.0 and 0.0 <= v <= 1.0 for u, v in feet.places)
    assert places["R1"][1] > places["R2"][1] and places["L1"][1] > places["L2"][1]  # front limbs up
    assert places["R1"][0] > places["L1"][0] and places["R2"][0] > places["L2"][0]  # right is right


def test_overlay_pixels_differ_from_a_plain_frame_where_they_are_drawn(trot):
    c, record = trot
    texts = video.frame_texts(record, 5)
    feet = video.foot_map(c)
    renderer = video._FrameRenderer(copy.copy(c.model), video.WIDTH, video.HEIGHT)
    try:
        k = len(texts) - 1
        q = record.qpos[::5][k]
        renderer.frame(q, None, None)  # the first frame of a context may differ by a grey level
        plain = renderer.frame(q, None, None).copy()
        drawn = renderer.frame(q, texts[k], feet).copy()
        later = renderer.frame(q, texts[k - 10], feet).copy()  # same pose, another time and stance
    finally:
        renderer.close()
    assert plain.shape == drawn.shape == (video.HEIGHT, video.WIDTH, 3)
    differs = np.any(plain != drawn, axis=2)
    top_left, top_right = differs[:60, :200], differs[:150, -140:]
    assert top_left.mean() > 0.2 and top_right.mean() > 0.5, "text box and foot map are drawn"
    assert differs[200:, 100:380].mean() < 0.01, "the robot below is left as it is"
    # the foot marks: green for a foot in stance, grey for one in swing
    green = np.all(np.abs(drawn[:150, -140:].astype(int) - np.array(video.STANCE_RGB) * 255) < 3, axis=2)
    grey = np.all(np.abs(drawn[:150, -140:].astype(int) - np.array(video.SWING_RGB) * 255) < 3, axis=2)
    assert green.sum() > 100 and grey.sum() > 100  # the legend shows both, the marks one or both
    assert np.any(drawn[:60, :200] != later[:60, :200]), "the time shown changes"


@pytest.mark.parametrize("processes", [1, 2])
def test_the_video_has_every_frame_at_real_time_and_leaves_nothing_else(trot, tmp_path, processes):
    c, record = trot
    target = tmp_path / "walk.mp4"
    assert video.render_walk(c, record, target, processes=processes) == target
    meta, frames = read_video(target)
    assert frames.shape == (80, video.HEIGHT, video.WIDTH, 3)  # 8 s at 10 frames a second
    assert meta["fps"] == video.FPS and abs(meta["duration"] - 8.0) < 0.2
    assert [p.name for p in tmp_path.iterdir()] == ["walk.mp4"], "the parts are removed"
    # the joint between the parts: time runs on, the text box changes from frame to frame
    middle = len(frames) // 2
    assert np.abs(frames[middle, :60, :200].astype(int) - frames[middle - 1, :60, :200]).max() > 50


def test_a_part_that_fails_fails_the_whole_video_and_leaves_no_file(trot, tmp_path, monkeypatch):
    c, record = trot
    monkeypatch.setenv("MUJOCO_GL", "no-such-backend")  # the second process cannot import MuJoCo
    with pytest.raises(video.NoVideo) as info:
        video.render_walk(c, record, tmp_path / "walk.mp4", processes=2)
    assert "rendering process ended with exit code" in str(info.value)
    assert list(tmp_path.iterdir()) == []


def test_egl_is_the_default_backend():
    """modkit.export sets MUJOCO_GL=egl unless the user chose one, before MuJoCo is imported:
    the video module imports MuJoCo through it."""
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    code = ("import os, modkit.report.video, mujoco; print(os.environ['MUJOCO_GL'], "
            "mujoco.GLContext.__module__)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          cwd=REPO, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["egl", "mujoco.egl"]


def test_processes_share_long_videos_only():
    assert video.processes_for(10) == 1
    assert 1 <= video.processes_for(600) <= min(video.MAX_PROCESSES, len(os.sched_getaffinity(0)))
