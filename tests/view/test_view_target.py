"""Issue 30: what ``modkit view`` opens. A run folder's replay is the run as it happened (its body's
path as summary.json gives it, within 1 mm; its twitching and its walk); a folder from a
stranger that does not hold together is refused with one message, nothing read from outside it.
"""

from __future__ import annotations

import io
import json
import shutil
import zipfile

import numpy as np
import pytest

from modkit.io import documents
from modkit.view.replay import TWITCHING, WALKING
from modkit.view.target import ViewError, ViewTarget, is_folder_target, open_folder


def test_a_run_folders_replay_walks_the_path_its_summary_gives(run_folder):
    target = open_folder(run_folder)
    summary = json.loads((run_folder / "summary.json").read_text())
    start, end = target.replay.body_path()
    assert np.abs(start - summary["body_path"]["start"]).max() < 1e-3
    assert np.abs(end - summary["body_path"]["end"]).max() < 1e-3
    assert np.linalg.norm(end[:2] - start[:2]) > 0.05  # it walked: 4 s at about 5 cm/s


def test_the_replay_holds_the_twitching_and_then_the_walk(run_folder):
    replay = open_folder(run_folder).replay
    learning = json.loads((run_folder / "learning.json").read_text())
    summary = json.loads((run_folder / "summary.json").read_text())
    stages = replay.stage
    first_walk = int(np.flatnonzero(stages == WALKING)[0])
    assert (stages[:first_walk] == TWITCHING).all() and (stages[first_walk:] == WALKING).all()
    assert replay.time[first_walk - 1] == pytest.approx(learning["simulated_time"], abs=0.05)
    assert replay.time[-1] == pytest.approx(summary["simulated_time"], abs=1e-6)
    assert (np.diff(replay.clock) > 0).all()  # one timeline
    twitched = {int(m) for m in replay.twitch[:first_walk, 0] if m >= 0}
    assert twitched == set(range(len(replay.servos)))  # every servo twitches
    moving = replay.twitch[:first_walk, 0] >= 0
    i = int(np.flatnonzero(moving)[len(np.flatnonzero(moving)) // 2])
    caption = replay.caption(i)
    assert caption.startswith("twitching ") and replay.servos[replay.twitch[i, 0]] in caption
    stance = replay.stance[first_walk:]
    assert stance.any(axis=0).all() and (~stance).any(axis=0).all()  # every foot lifts and lands
    assert "stance" in replay.caption(len(replay.clock) - 1)


def test_a_compiled_folder_is_a_design_to_view(tmp_path):
    from modkit.cli.commands import main

    assert main(["compile", "hexapod", "-q", "--no-picture", "-o", str(tmp_path / "hex")]) == 0
    target = open_folder(tmp_path / "hex")
    assert target.replay is None and target.no_replay is None
    assert [l.text for l in target.scene.limbs][0].endswith("(1)") and len(target.scene.limbs) == 6
    assert is_folder_target(tmp_path / "hex") and not is_folder_target(tmp_path / "hexapod.yaml")


def test_the_same_design_in_memory_and_from_its_folder_marks_alike(tmp_path):
    from conftest import compiled

    from modkit.cli.commands import main

    assert main(["compile", "quadruped", "-q", "--no-picture", "-o", str(tmp_path / "q")]) == 0
    here, there = ViewTarget.of_compiled(compiled("quadruped")), open_folder(tmp_path / "q")
    assert here.scene == there.scene


@pytest.fixture
def forged(run_folder, tmp_path):
    """A copy of the run folder, for a test to forge."""
    copy = tmp_path / "forged"
    shutil.copytree(run_folder, copy)
    return copy


def _refused(folder, *words) -> str:
    with pytest.raises(ViewError) as caught:
        open_folder(folder)
    message = str(caught.value)
    for w in words:
        assert w in message, message
    return message


def test_a_folder_that_is_neither_is_refused_with_what_would_be(tmp_path):
    _refused(tmp_path, "neither a run folder nor a compiled design's folder", "expected a run folder")


def test_a_maps_json_naming_a_model_elsewhere_is_refused(forged):
    maps = forged / "model" / "maps.json"
    doc = json.loads(maps.read_text())
    for mjcf in ("../../quadruped.xml", "/etc/hostname", "model.txt", 7):
        maps.write_text(json.dumps(doc | {"mjcf": mjcf}))
        _refused(forged, "maps.json", "its 'mjcf' is", "the plain name of an .xml file beside it")


def test_a_model_that_reads_a_file_outside_its_folder_is_refused(forged, tmp_path):
    secret = tmp_path / "secret.stl"
    shutil.copy(next((forged / "model" / "meshes").glob("*.stl")), secret)
    xml = forged / "model" / "quadruped.xml"
    text = xml.read_text()
    mesh = text.index('file="', text.index("<mesh ")) + len('file="')
    xml.write_text(text[:mesh] + str(secret) + text[text.index('"', mesh):])
    _refused(forged, "secret.stl", "outside its folder")


def test_a_model_mujoco_cannot_read_is_refused(forged):
    (forged / "model" / "quadruped.xml").write_text("<mujoco><worldbody><body></mujoco>")
    _refused(forged, "quadruped.xml", "not a model MuJoCo reads")


def test_a_limb_map_that_does_not_fit_the_model_is_refused(forged):
    maps = forged / "model" / "maps.json"
    doc = json.loads(maps.read_text())
    doc["servos"][0]["name"] = "no_such_servo"
    maps.write_text(json.dumps(doc))
    _refused(forged, "the map does not fit the model", "no_such_servo")
    maps.write_text(json.dumps({"format": documents.MAPS, "limbs": "many"}))
    _refused(forged, "its limb map is incomplete")


def _rewrite_replay(folder, **changes) -> None:
    path = folder / "replay.npz"
    with np.load(path, allow_pickle=False) as npz:
        arrays = {k: npz[k] for k in npz.files}
    arrays.update(changes)
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    path.write_bytes(buffer.getvalue())


@pytest.mark.parametrize("change, words", [
    ({"format": np.array("modkit-replay/0")}, "format 'modkit-replay/0'"),
    ({"walking_time": np.array([0.0, 2.0, 1.0])}, "walking_qpos of shape"),
    ({"walking_qpos": np.zeros((3, 3), np.float32)}, "walking_qpos of shape"),
    ({"walking_phases": np.full((1, 1), np.nan, np.float32)}, "walking_phases of shape"),
    ({"learning_twitch": np.zeros((2, 2), np.int8)}, "learning_twitch of shape"),
    ({"waypoints": np.zeros(3)}, "waypoints of shape"),
])
def test_a_replay_that_does_not_hold_together_is_refused(forged, change, words):
    _rewrite_replay(forged, **change)
    _refused(forged, "replay.npz", "not a replay this modkit reads", words)


def test_a_replay_with_times_going_back_or_states_not_finite_is_refused(forged):
    with np.load(forged / "replay.npz", allow_pickle=False) as npz:
        t, q = npz["walking_time"].copy(), npz["walking_qpos"].copy()
    _rewrite_replay(forged, walking_time=t[::-1].copy())
    _refused(forged, "walking_time is not one increasing run of times")
    _rewrite_replay(forged, walking_time=t)
    q[5, 0] = np.inf
    _rewrite_replay(forged, walking_qpos=q)
    _refused(forged, "walking_qpos holds numbers that are not finite")


def test_a_replay_naming_a_servo_it_lacks_or_unpacking_to_too_much_is_refused(forged):
    with np.load(forged / "replay.npz", allow_pickle=False) as npz:
        twitch = npz["learning_twitch"].copy()
    twitch[100, 0] = 99
    _rewrite_replay(forged, learning_twitch=twitch)
    _refused(forged, "learning_twitch names a servo or direction it does not have")
    _rewrite_replay(forged, learning_twitch=twitch.astype(float))
    _refused(forged, "learning_twitch names")
    twitch[100, 0] = 0
    _rewrite_replay(forged, learning_twitch=twitch, walking_stance=np.zeros((2, 4)))
    _refused(forged, "walking_stance of shape")
    with zipfile.ZipFile(forged / "replay.npz", "w", zipfile.ZIP_DEFLATED) as z:  # a zip bomb
        z.writestr("format.npy", b"\0" * (documents.REPLAY_MAX_BYTES + 1))
    _refused(forged, "arrays of more than", "unpacked")


def test_a_replay_with_a_pickled_object_or_no_archive_is_refused_unread(forged):
    _rewrite_replay(forged, limbs=np.array([{"evil": 1}, "R1"], dtype=object))
    _refused(forged, "not a replay this modkit reads", "not an archive of plain arrays")
    (forged / "replay.npz").write_bytes(b"PK\x03\x04 not a zip")
    _refused(forged, "not an archive of plain arrays")
    with zipfile.ZipFile(forged / "replay.npz", "w") as z:
        z.writestr("walking_time.npy", b"garbage")
    _refused(forged, "not a replay this modkit reads")


def test_a_replay_of_another_model_is_refused(forged, tmp_path):
    from modkit.cli.commands import main

    assert main(["compile", "hexapod", "-q", "--no-picture", "-o", str(tmp_path / "hex")]) == 0
    shutil.rmtree(forged / "model")
    shutil.copytree(tmp_path / "hex", forged / "model")
    _refused(forged, "replay.npz", "do not fit the model")


def test_a_run_folder_without_its_replay_shows_its_model_and_says_why(forged):
    (forged / "replay.npz").unlink()
    target = open_folder(forged)
    assert target.replay is None and "replay.npz is missing" in target.no_replay
