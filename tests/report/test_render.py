"""Pictures of designs (``modkit render``; ``show --picture``; the picture ``compile`` writes):
the panels, what is drawn where, and the files written or refused."""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest
from conftest import REPO, compiled

from modkit.cli import main
from modkit.io.outputs import MANIFEST
from modkit.report import render
from modkit.report.render import DesignPicture, is_modkit_picture, render_design

PANELS = ("perspective", "top", "side")


@pytest.fixture(scope="module")
def quadruped_picture() -> DesignPicture:
    return render_design(compiled("quadruped"))


def png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == render.PNG_SIGNATURE and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_the_picture_is_a_png_of_three_panels_with_every_limb_labelled(quadruped_picture):
    pic = quadruped_picture
    assert png_size(pic.png) == (pic.width, pic.height)
    assert render.picture_comment(compiled("quadruped")).startswith("modkit design quadruped ")
    assert pic.width >= 3 * pic.panel_size[0] and pic.height >= pic.panel_size[1]
    assert pic.panels == PANELS
    limbs = compiled("quadruped").limb_map.limbs
    expected = {f"{l.label} ({l.ccw_index})" for l in limbs}
    assert expected == {"R2 (1)", "R1 (2)", "L1 (3)", "L2 (4)"}
    for panel in PANELS:
        assert sorted(l.text for l in pic.drawn(panel, "limb")) == sorted(expected), panel
        assert len(pic.drawn(panel, "lift")) == 4 and len(pic.drawn(panel, "swing")) == 4
        assert {l.text for l in pic.drawn(panel, "load cell")} == {l.load_cell.part for l in limbs}
        assert len(pic.drawn(panel, "forward")) == 2  # the arrow's two ends
        w, h = pic.panel_size
        for mark in pic.drawn(panel):
            assert 0 <= mark.xy[0] <= w and 0 <= mark.xy[1] <= h, (panel, mark)


def test_top_and_side_panels_show_forward_to_the_right_and_left_upwards(quadruped_picture):
    pic = quadruped_picture
    top = {l.text.split()[0]: l.xy for l in pic.drawn("top", "limb")}
    assert top["L1"][0] > top["L2"][0] and top["R1"][0] > top["R2"][0]  # front to the right
    assert top["L1"][1] < top["R1"][1] and top["L2"][1] < top["R2"][1]  # left up (pixels grow down)
    start, end = (l.xy for l in pic.drawn("top", "forward"))
    assert end[0] - start[0] > 10 and abs(end[1] - start[1]) < 1
    side = {l.text.split()[0]: l.xy for l in pic.drawn("side", "limb")}
    assert side["L1"][0] > side["L2"][0]
    feet = [l.xy[1] for l in pic.drawn("side", "load cell")]
    assert all(y > max(feet) for y in (xy[1] for xy in side.values()))  # labels below the cells


def test_marks_sit_on_what_they_mark():
    """The projection that places the marks agrees with MuJoCo's own rendering: in every panel
    each foot's contact point falls on (or within 2 px of) the pixels MuJoCo drew for that foot."""
    c = compiled("hexapod")
    camera = render._Camera(c, render.PANEL)
    try:
        views, _, _ = render._views(camera, c)
    finally:
        camera.close()
    for view in views:
        seen = 0
        for limb in c.limb_map.limbs:
            rows, cols = np.nonzero(view.segmentation == c.model.geom(f"{limb.foot}/main/visual").id)
            if len(rows) == 0:  # hidden under its load cell (top view)
                continue
            u, v = view.pixels(limb.foot_position)[0]
            assert cols.min() - 2 <= u <= cols.max() + 2 and rows.min() - 2 <= v <= rows.max() + 2, \
                (view.name, limb.label)
            seen += 1
        assert seen >= (0 if view.name == "top" else 3), view.name  # others hide behind legs


def test_a_pictures_digest_follows_what_it_shows_and_nothing_else(tmp_path):
    import re
    import shutil

    from modkit import compile_design, load_catalogue
    from modkit.design.dsl import parse_design

    path = REPO / "designs" / "quadruped_yaw_hip.yaml"  # a design with a 'femur: beam_40' line
    text = path.read_text()
    digest = render.picture_digest(compiled("quadruped_yaw_hip"))
    commented = compile_design(parse_design("# a comment\n" + text, str(path)))
    assert render.picture_digest(commented) == digest
    femur = re.sub(r"femur: beam_(40|80)", lambda m: "femur: beam_" + {"40": "80", "80": "40"}[m[1]],
                   text, count=1)
    assert render.picture_digest(compile_design(parse_design(femur, str(path)))) != digest
    for folder, old, new, same in (
            ("friction", r"frictionloss: \{value: [0-9.]+", "frictionloss: {value: 0.5", True),
            ("colour", r"color: \[[0-9., ]+\]", "color: [1, 0, 0, 1]", False)):
        parts = tmp_path / folder  # a folder each: catalogues are read once per folder
        shutil.copytree(REPO / "parts", parts)
        servo = parts / "ax12a.yaml"
        changed = re.sub(old, new, servo.read_text(), count=1)
        assert changed != servo.read_text()
        servo.write_text(changed)
        assert (render.picture_digest(compile_design(path, load_catalogue(parts))) == digest) is same


def test_the_picture_is_drawn_without_pyplot_and_each_panel_rendered_once(monkeypatch):
    """Issue 28: pyplot's import and its figure manager are none of the picture's business (the
    drawing kit's figure is drawn by Agg alone), and the perspective camera is framed from its
    projection, not from two renders thrown away: one image and one segmentation a panel."""
    import io
    import sys

    import mujoco
    from PIL import Image

    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)  # importing it now fails
    renders = []
    real = mujoco.Renderer.render

    def counted(self, *args, **kwargs):
        renders.append(1)
        return real(self, *args, **kwargs)

    monkeypatch.setattr(mujoco.Renderer, "render", counted)
    pic = render_design(compiled("quadruped"))
    assert pic.panels == PANELS and len(renders) == 2 * len(PANELS)
    with Image.open(io.BytesIO(pic.png)) as image:  # opaque: RGB, at the figure's resolution
        assert image.mode == "RGB" and image.size == (pic.width, pic.height)
        assert image.info["dpi"] == pytest.approx((render.DPI, render.DPI), abs=0.01)
        assert image.text["Software"] == render.SOFTWARE


def test_pictures_of_different_designs_differ(quadruped_picture):
    hexapod = render_design(compiled("hexapod"))
    assert hexapod.png != quadruped_picture.png
    assert len(hexapod.drawn("top", "limb")) == 6 and len(hexapod.drawn("top", "swing")) == 6


AMBIGUOUS_LEG = """name: probe
root: body
assemblies:
  leg:
    parts: {hip: ax12a, knee: ax12a, knee_hub: hub, femur: beam_80, ankle_hub: hub, cell: load_cell,
            foot: foot}
    connections:
      - {from: hip.horn, to: knee.left, turn: 0}
      - {from: knee.horn, to: knee_hub.nx}
      - {from: knee_hub.pz, to: femur.end_a}
      - {from: femur.end_b, to: ankle_hub.ny}
      - {from: ankle_hub.px, to: cell.top}
      - {from: cell.bottom, to: foot.mount}
    ports: {mount: hip.bottom}
parts: {body: spine, leg_fl: leg}
connections:
  - {from: body.left_front, to: leg_fl.mount, turn: 180}
"""


def test_a_servo_of_ambiguous_role_is_ringed():
    from modkit import compile_design
    from modkit.design.dsl import parse_design

    c = compile_design(parse_design(AMBIGUOUS_LEG, "probe.yaml"))
    assert [w.subject for w in c.warnings if w.code == "ambiguous-role"] == ["leg_fl.hip"]
    pic = render_design(c)
    for panel in PANELS:
        assert [l.text for l in pic.drawn(panel, "ambiguous role")] == ["leg_fl.hip"]


# the command line


def test_render_writes_a_picture_and_replaces_only_its_own(tmp_path, capsys):
    out = tmp_path / "pics" / "q.png"
    assert main(["render", "quadruped", "-o", str(out)]) == 0
    assert is_modkit_picture(out) and png_size(out.read_bytes())[0] > 1000
    assert "4 limbs labelled" in capsys.readouterr().out
    assert main(["render", "quadruped", "-o", str(out)]) == 0  # its own picture: replaced
    theirs = tmp_path / "theirs.png"
    theirs.write_bytes(b"\x89PNG\r\n\x1a\nnot modkit's")
    assert main(["render", "quadruped", "-o", str(theirs)]) == 1
    assert "is not a picture modkit rendered" in capsys.readouterr().err
    assert theirs.read_bytes() == b"\x89PNG\r\n\x1a\nnot modkit's"
    assert main(["render", "quadruped", "-o", str(tmp_path / "q.jpg")]) == 1
    assert "is not the name of a .png file" in capsys.readouterr().err
    assert not (tmp_path / "q.jpg").exists()
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".modkit-tmp")]


def test_render_puts_several_designs_in_a_folder_or_none_at_all(tmp_path, capsys):
    folder = tmp_path / "pictures"
    assert main(["render", "quadruped", "hexapod", "-o", str(folder), "--json"]) == 0
    written = json.loads(capsys.readouterr().out)
    assert sorted(p.name for p in folder.iterdir()) == ["hexapod.png", "quadruped.png"]
    assert sorted(written.values()) == sorted(str(folder / n) for n in ("hexapod.png", "quadruped.png"))
    bad = tmp_path / "bad.yaml"
    bad.write_text(AMBIGUOUS_LEG.replace("to: knee.left", "to: knee.lfet"))
    empty = tmp_path / "none"
    assert main(["render", "quadruped", str(bad), "-o", str(empty)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"{bad}:8:9: part 'leg_fl.knee' (ax12a) has no port 'lfet' (did you mean 'left'?); "
                   "its ports are: horn, back, bottom, left, right"]
    assert not empty.exists()


def test_show_renders_only_when_asked(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["show", "quadruped"]) == 0
    assert list(tmp_path.iterdir()) == []
    assert main(["show", "quadruped", "--picture", "map.png"]) == 0
    assert "picture: map.png" in capsys.readouterr().out
    assert is_modkit_picture(tmp_path / "map.png")


def test_compile_writes_the_picture_beside_the_model(tmp_path):
    out = tmp_path / "build"
    assert main(["compile", "quadruped", "-o", str(out)]) == 0
    assert is_modkit_picture(out / "quadruped.png")
    manifest = json.loads((out / MANIFEST).read_text())
    assert "quadruped.png" in [f["path"] for f in manifest["files"]]
    assert main(["compile", "quadruped", "-o", str(out), "--no-picture"]) == 0
    assert not (out / "quadruped.png").exists()  # the earlier compile's picture went with it


def test_without_offscreen_gl_compile_goes_on_and_render_says_why(tmp_path, capsys, monkeypatch):
    import mujoco  # after modkit.export, which chose the offscreen backend

    def no_gl(*args, **kwargs):
        raise RuntimeError("no EGL display")

    monkeypatch.setattr(mujoco, "Renderer", no_gl)
    monkeypatch.setattr(render, "_GL_FAILURE", [])  # the failure is remembered for this test only
    out = tmp_path / "build"
    assert main(["compile", "quadruped", "-o", str(out)]) == 0
    assert (out / "quadruped.xml").is_file() and not (out / "quadruped.png").exists()
    assert "no picture: no offscreen OpenGL (RuntimeError: no EGL display)" in capsys.readouterr().err
    assert main(["render", "quadruped", "-o", str(tmp_path / "q.png")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("no picture: no offscreen OpenGL")
    assert not (tmp_path / "q.png").exists()


def test_a_picture_edited_with_its_text_kept_is_not_replaced(tmp_path, capsys):
    """An editor that saves modkit's picture again, text chunks and all (here Pillow, one pixel
    painted), or an older modkit's picture without the seal: no longer modkit's to replace
    (issue 32, item 5); modkit's own picture still is."""
    from PIL import Image, PngImagePlugin

    out = tmp_path / "q.png"
    assert main(["render", "quadruped", "-o", str(out), "-q"]) == 0
    assert render.is_unedited_picture(out)
    edited = tmp_path / "edited.png"
    with Image.open(out) as image:
        info = PngImagePlugin.PngInfo()
        for key, value in image.text.items():
            info.add_text(key, value)
        image.putpixel((5, 5), (255, 0, 0, 255))
        image.save(edited, pnginfo=info)
    unsealed = tmp_path / "older.png"
    data = out.read_bytes()
    unsealed.write_bytes(data[:-(len(render._seal_chunk(b"")) + 12)] + data[-12:])
    for theirs in (edited, unsealed):
        before = theirs.read_bytes()
        assert render.is_modkit_picture(theirs) and not render.is_unedited_picture(theirs)
        assert main(["render", "quadruped", "-o", str(theirs)]) == 1
        assert "is not a picture modkit rendered, or was changed since" in capsys.readouterr().err
        assert theirs.read_bytes() == before
    assert main(["render", "quadruped", "-o", str(out), "-q"]) == 0


def test_a_backend_whose_library_is_missing_is_one_message_and_no_traceback(monkeypatch, tmp_path, capsys):
    """MUJOCO_GL=osmesa without libosmesa6: MuJoCo's half-made context printed a traceback from
    its destructor (issue 32, item 11); now no context is tried, and the message says what to
    install. (The library is hidden from the look-up, so this runs where it is installed too.)"""
    import ctypes.util

    from modkit.report import gl

    real = ctypes.util.find_library
    monkeypatch.setattr(ctypes.util, "find_library", lambda name: None if name == "OSMesa" else real(name))
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    assert gl.missing_backend() == ("no offscreen OpenGL: MUJOCO_GL=osmesa, but the OSMesa library is "
                                    "not installed (Debian: apt-get install libosmesa6); install it, or "
                                    "set MUJOCO_GL=egl")
    with pytest.raises(render.NoPicture, match="apt-get install libosmesa6"):
        render._Camera(compiled("quadruped"), render.PANEL)
    monkeypatch.setenv("MUJOCO_GL", "egl")
    assert gl.missing_backend() is None  # the machine's own: the other tests render with it
    assert render_design(compiled("quadruped")).png



def test_a_front_limbs_label_does_not_cover_the_forward_arrow_or_its_word():
    """Issue 27, item 10: on the pentapod the front limb's label, beside the arrow, covered the
    word "forward" above it (top and perspective panels); a foot on the forward axis would put its
    label, which reads forward from the foot, over the arrow itself."""
    from types import SimpleNamespace

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(3, 3), dpi=100)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    word = ax.annotate("forward", (0.5, 0.5), xytext=(0, 4), textcoords="offset points", fontsize=7,
                       ha="center", va="bottom")
    render._clear_word(ax, word)
    assert word.get_va() == "bottom"  # nothing in the way: above the arrow
    ax.text(0.5, 0.56, "P1 (3)", fontsize=7, ha="center", va="center")  # a label just above
    render._clear_word(ax, word)
    assert word.get_va() == "top" and tuple(word.xyann) == (0, -4)  # moved below the arrow
    plt.close(fig)
    f, left, origin = np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.zeros(3)

    def robot(*feet):
        limbs = [SimpleNamespace(foot_position=p) for p in feet]
        return SimpleNamespace(limb_map=SimpleNamespace(limbs=limbs))

    on_axis = robot((0.2, 0.005, 0.0), (-0.2, 0.0, 0.0))
    reach = render._label_front(on_axis, origin, f, left)
    assert reach == pytest.approx(0.2 + render.LABEL_OFFSET + render.LABEL_ROOM, abs=1e-3)
    beside = robot((0.2, 0.1, 0.0))
    assert render._label_front(beside, origin, f, left) == -np.inf
