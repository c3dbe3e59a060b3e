"""The drawing kit's PNG writer and its pause of the garbage collector (issue 28, the drawing
process's CPU): the pixels and texts read back as written, the rows unfiltered, and no collection
while a run's figures are drawn."""

from __future__ import annotations

import gc
import io
import struct
import zlib
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import compiled
from PIL import Image

from modkit import controller
from modkit.report import drawing as D
from modkit.report import walk_figures as WF
from modkit.report.figures import foot_layout
from modkit.sim.walking import WalkSettings, summarize, walk

CAPTION = "Each limb's swing share; ▼ where eq. (7) put a motor on another limb, −1 to 1, 5 °C"


def chunks(data: bytes) -> list[tuple[bytes, bytes]]:
    """The (type, data) of each chunk of the PNG ``data``, each CRC checked."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    found, at = [], 8
    while at < len(data):
        size, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + size]
        assert struct.unpack(">I", data[at + 8 + size:at + 12 + size])[0] == zlib.crc32(kind + body)
        found.append((kind, body))
        at += 12 + size
    return found


@pytest.mark.parametrize("channels, mode", [(3, "RGB"), (4, "RGBA")])
def test_a_png_reads_back_as_its_pixels_texts_and_resolution(channels, mode):
    pixels = np.random.default_rng(channels).integers(0, 256, (37, 53, channels), dtype=np.uint8)
    texts = {"Title": "quadruped: K of eq. (8), 5 °C", "Description": CAPTION}
    data = D.png(pixels, texts, dpi=100)
    with Image.open(io.BytesIO(data)) as image:
        assert image.mode == mode and image.size == (53, 37)
        assert np.array_equal(np.asarray(image), pixels)
        assert image.text == texts  # the Latin-1 title as tEXt, the caption (▼, −) as iTXt
        assert image.info["dpi"] == pytest.approx((100, 100), abs=0.01)
    kinds = [kind for kind, _ in chunks(data)]
    assert kinds == [b"IHDR", b"tEXt", b"iTXt", b"pHYs", b"IDAT", b"IEND"]  # texts before the pixels
    assert b"pHYs" not in [kind for kind, _ in chunks(D.png(pixels))]
    with pytest.raises(ValueError, match="rows x columns x 3 .RGB. or 4 .RGBA., not .37, 53."):
        D.png(pixels[..., 0])


def test_a_saved_figures_rows_are_unfiltered_and_its_text_kept(tmp_path):
    """Pillow chose a filter for each row (most of a figure's rows got one); the kit's writer
    leaves every row unfiltered (filter type 0), in a third of the time and no larger a file."""
    fig = D.figure(3.0, 2.0)
    ax = fig.add_subplot()
    ax.plot(np.linspace(0, 1, 50), np.sin(np.linspace(0, 6, 50)), color="C0")
    ax.imshow(np.linspace(0, 1, 64).reshape(8, 8), extent=(0, 1, -1, 1), aspect="auto", cmap="RdBu_r")
    D.grid(fig, 0.5, 0.4, 2.85, 1.85)
    path = D.save(D.finish(fig, "a line over a matrix ▼", CAPTION), tmp_path / "figure.png")
    data = path.read_bytes()
    found = chunks(data)
    header = found[0][1]
    width, height, depth, colour = struct.unpack(">IIBB", header[:10])
    rows = np.frombuffer(zlib.decompress(b"".join(body for kind, body in found if kind == b"IDAT")),
                         dtype=np.uint8).reshape(height, 1 + 3 * width)
    assert (depth, colour) == (8, 2) and not rows[:, 0].any()  # 8-bit RGB, every row's filter 0
    with Image.open(path) as image:
        assert np.array_equal(np.asarray(image), rows[:, 1:].reshape(height, width, 3))
        assert image.text == {"Title": "a line over a matrix ▼", "Description": CAPTION}
        assert len(set(np.asarray(image).reshape(-1, 3)[:, 0].tolist())) > 20  # drawn, not blank


def test_the_collector_is_paused_in_the_block_and_resumed_as_it_was():
    assert gc.isenabled()
    with D.collection_paused():
        assert not gc.isenabled()
        with D.collection_paused():
            assert not gc.isenabled()
        assert not gc.isenabled()  # the inner block does not resume what the outer paused
    assert gc.isenabled()
    with pytest.raises(RuntimeError, match="drawing failed"), D.collection_paused():
        raise RuntimeError("drawing failed")
    assert gc.isenabled()
    gc.disable()
    try:
        with D.collection_paused():
            pass
        assert not gc.isenabled()  # paused by someone else before: left paused
    finally:
        gc.enable()


def test_no_collection_runs_while_a_walks_figures_are_drawn(tmp_path):
    """Collections traversed each figure's objects as they aged, and a full one the whole
    process's; paused, none runs until the figures are made, drawn and written, and the first
    after them (as the pause ends) frees them."""
    robot = compiled("quadruped")
    k = controller.simple_tegotae(4)
    record = walk(robot, k, controller.sigma_from_k(k, np.pi, robot.limb_map.weight), np.zeros(4),
                  WalkSettings(duration=4.0))
    summary = summarize(record)
    folder = SimpleNamespace(path_for=lambda rel: tmp_path / rel)
    written: list[int] = []  # at each collection's start, how many of the figures were written

    def count(phase, info):
        if phase == "start":
            written.append(len(list(tmp_path.glob("*.png"))))

    gc.collect()  # none due as the figures start
    gc.callbacks.append(count)
    try:
        paths = WF.walk_figures(record, summary, folder, feet=foot_layout(robot))
    finally:
        gc.callbacks.remove(count)
    assert [p.name for p in paths] == ["walk_phases.png", "walk_gait_diagram.png", "walk_path.png",
                                       "walk_forces.png"]
    assert set(written) <= {4} and gc.isenabled()
