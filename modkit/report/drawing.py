"""The drawing kit of modkit's figures (matplotlib, imported lazily, Agg backend): a figure laid
out in inches, measured without drawing, drawn once as it is saved with its title and caption on
the page. :mod:`modkit.report.figures` (the paper's figures), :mod:`modkit.report.walk_figures`,
:mod:`modkit.report.direction_figures` and :mod:`modkit.report.sweep_report` draw with it.

A figure is made by :func:`figure`, laid out with the measures here, finished with its title and
caption into a :class:`Drawn` (:func:`finish`), and saved as a PNG (:func:`save`).

Drawing is most of the cost of a run's report, and matplotlib (3.11) spends it on text, a
glyph at a time, and on ticks; so each figure is drawn once, when it is saved:

* laid out once, in inches, from the sizes of its labels measured alone (:func:`text_size`,
  :func:`tick_labels`), not by ``tight_layout`` or a tight bounding box, which draw the
  figure to measure it; its ticks fixed to those it shows (:func:`freeze_ticks`) and its
  axis labels put beside them (:func:`place_axis_labels`) before it is drawn;
* the numbers on a matrix and the limbs' labels on a top view drawn as one collection of
  glyph outlines each (:func:`cell_labels`), not an artist per number;
* the title and the caption set onto the page by PIL after the figure is drawn
  (:func:`_set_page_text`), in the figures' font; the figure's own text unhinted
  (:data:`HINTING`), as measured;
* the page written as a PNG by :func:`png`, its rows deflated unfiltered, in a third of the
  time Pillow takes to choose a filter for each row and deflate them, and no larger;
* Python's cyclic garbage collector paused while a set of figures is made and drawn
  (:func:`collection_paused`).

The figures are made without pyplot (:func:`figure`): nothing is kept once one is saved.
"""

from __future__ import annotations

import functools
import gc
import io
import struct
import textwrap
import zlib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from modkit.io.outputs import atomic_path

# --- a figure and its page ---------------------------------------------------------------------

CAPTION_SIZE = 7.5  # pt
DPI = 120
PNG_COMPRESSION = 3  # zlib level of a PNG's unfiltered rows (:func:`png`)
HINTING = "no_hinting"  # glyphs as their outlines give them (and as measured); hinted: twice the time


def figure(width: float, height: float, dpi: float = DPI):
    """A new figure of ``width`` x ``height`` inches drawn by Agg at ``dpi``, not kept by
    pyplot: nothing of it outlives its last reference."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


@contextmanager
def collection_paused() -> Iterator[None]:
    """Python's cyclic garbage collector paused while the block makes and draws figures, and
    resumed as it was after it (usable as a decorator too).

    A figure is tens of thousands of objects in reference cycles (each artist and its axes and
    figure), alive until it is saved. Made while the collector runs, they are traversed by
    each collection of the generations they age through, and the full collection that at last
    frees them traverses every object of the process too (matplotlib's and MuJoCo's modules:
    100,000 objects, 60 ms a time). Paused, the collector meets the block's figures once, in
    its youngest generation, at its first collection after the block, and frees them there: in
    a run's drawing process the collections during its jobs took 0.13-0.17 s instead of
    0.27-0.36 s (three runs of the quadruped's), and it peaked smaller."""
    running = gc.isenabled()  # not when an enclosing block paused it: that block resumes it
    gc.disable()
    try:
        yield
    finally:
        if running:
            gc.enable()


@dataclass(frozen=True, eq=False)
class Drawn:
    """A drawn figure before it is saved: the matplotlib ``figure``, its ``title`` and its
    ``caption`` (what is shown and how to read it), to be set above and under it (the caption
    in the ``lines`` it is wrapped to), and the part of the page (inches from the figure's
    bottom left, (x0, y0, x1, y1)) that holds them all."""

    figure: Any
    title: str
    caption: str
    extent: tuple[float, float, float, float]
    lines: tuple[str, ...]


TITLE_SIZE = 9.5  # pt
LINE = 1.3  # line height in font sizes
PAD = 0.08  # in: between the figure and its title or caption
CAPTION_GREY = (38, 38, 38)  # "0.15"


def finish(fig, title: str, caption: str) -> Drawn:
    """``fig``, laid out already (its axes and their labels inside the figure), with room for
    its title just above and its caption, wrapped to the figure's width, just below: the page
    (without another layout pass: their heights are known). Its ticks and axis labels are
    fixed now (:func:`freeze_ticks`, :func:`place_axis_labels`)."""
    width, height = fig.get_size_inches()
    lines = tuple(textwrap.wrap(caption, max(60, int(width * 72 / (CAPTION_SIZE * 0.56)))))
    below = PAD + max(1, len(lines)) * CAPTION_SIZE * LINE / 72 + PAD
    above = PAD + TITLE_SIZE * LINE / 72 + PAD
    freeze_ticks(fig)
    place_axis_labels(fig)
    return Drawn(fig, title, caption, (-PAD, -below, width + PAD, height + above), lines)


def save(drawn: Drawn, path: Path) -> Path:
    """Write ``drawn`` to ``path`` as a PNG of its extent, title and caption in its text chunks
    too; renamed into place when complete. The figure is drawn once, by Agg, onto the whole
    page (its extent is given, not measured); the title and the caption are then set onto the
    page by PIL (:func:`_set_page_text`), a line of text at a time rather than matplotlib's
    glyph at a time, and the page written by :func:`png`."""
    import matplotlib
    from matplotlib.transforms import Bbox
    from PIL import Image

    fig = drawn.figure
    fig.set_layout_engine(None)  # laid out already: no second drawing pass before the one saved
    extent = Bbox.from_extents(*drawn.extent)
    pixels = io.BytesIO()
    with matplotlib.rc_context({"text.hinting": HINTING}):
        fig.savefig(pixels, dpi=DPI, format="rgba", bbox_inches=extent)
    size = (int(extent.width * DPI), int(extent.height * DPI))  # as Agg sizes the page
    rgba = pixels.getvalue()
    if len(rgba) != 4 * size[0] * size[1]:
        raise RuntimeError(f"matplotlib drew a page of {len(rgba)} bytes, not {size[0]} x {size[1]} "
                           f"pixels of 4 bytes, for the extent {drawn.extent} at {DPI} dpi")
    page = Image.frombuffer("RGBA", size, rgba, "raw", "RGBA", 0, 1).convert("RGB")
    _set_page_text(page, drawn)
    data = png(np.asarray(page), {"Title": drawn.title, "Description": drawn.caption})
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return path


PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_chunk(kind: bytes, data: bytes) -> bytes:
    """One PNG chunk: length, type, data and the CRC of type and data."""
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(pixels: np.ndarray, texts: Mapping[str, str] | None = None, dpi: float | None = None) -> bytes:
    """``pixels`` (rows x columns x 3 or 4 bytes: RGB or RGBA, 8 bits a channel) as a PNG: the
    ``texts`` first (``tEXt`` chunks, or ``iTXt`` in UTF-8 where a text is not Latin-1, as
    Pillow writes them), the resolution ``dpi`` if given (``pHYs``), then the rows, each with
    filter type 0 (none), deflated at level :data:`PNG_COMPRESSION` in one ``IDAT``.

    Unfiltered because a figure is mostly flat colour and sharp edges, which deflate well as
    they are: Pillow's encoder tries the five filters on each row and keeps the best, which
    took as long as the deflating and gave no smaller a file (a run's ten pictures, medians of
    7: 945 KiB in 199 ms by Pillow at level 3, 916 KiB in 76 ms unfiltered at level 3)."""
    pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
    if pixels.ndim != 3 or pixels.shape[2] not in (3, 4):
        raise ValueError(f"a PNG's pixels are rows x columns x 3 (RGB) or 4 (RGBA), not {pixels.shape}")
    height, width, channels = pixels.shape
    rows = np.zeros((height, 1 + width * channels), dtype=np.uint8)  # a row: its filter type (0), its bytes
    rows[:, 1:] = pixels.reshape(height, -1)
    colour = 2 if channels == 3 else 6  # truecolour, or with alpha
    chunks = [png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour, 0, 0, 0))]
    for key, value in (texts or {}).items():
        name = key.encode("latin-1") + b"\x00"
        try:
            chunks.append(png_chunk(b"tEXt", name + value.encode("latin-1")))
        except UnicodeEncodeError:  # uncompressed (two zero flags), no language nor translated key
            chunks.append(png_chunk(b"iTXt", name + b"\x00\x00\x00\x00" + value.encode("utf-8")))
    if dpi is not None:
        per_metre = int(dpi / 0.0254 + 0.5)
        chunks.append(png_chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)))
    chunks.append(png_chunk(b"IDAT", zlib.compress(rows.data, PNG_COMPRESSION)))
    return PNG_SIGNATURE + b"".join(chunks) + png_chunk(b"IEND", b"")


@functools.lru_cache(maxsize=8)
def page_font(size: float):
    """The figures' font (matplotlib's, ``findfont``) at ``size`` pt on a page of :data:`DPI`,
    for PIL (read once a size)."""
    from matplotlib.font_manager import FontProperties, findfont
    from PIL import ImageFont

    file, pixels = findfont(FontProperties(size=size)), size * DPI / 72
    try:
        return ImageFont.truetype(file, pixels)
    except TypeError:  # a Pillow before 10.1 takes whole pixels only
        return ImageFont.truetype(file, round(pixels))


def _set_page_text(page, drawn: Drawn) -> None:
    """Set the title of ``drawn`` onto ``page`` (its PNG's pixels) just above the figure, and
    its caption's lines just below it, from 1 % of the figure's width, where :func:`finish`
    made room for them: the title's descent :data:`PAD` over the figure, the caption's first
    line's ascent :data:`PAD` under it, its lines :data:`LINE` font sizes apart."""
    from PIL import ImageDraw

    x0, _, _, y1 = drawn.extent
    width, height = drawn.figure.get_size_inches()
    left = (0.01 * width - x0) * DPI
    draw = ImageDraw.Draw(page)
    draw.text((left, (y1 - height - PAD) * DPI), drawn.title, font=page_font(TITLE_SIZE), fill=(0, 0, 0),
              anchor="ld")
    font, top, step = page_font(CAPTION_SIZE), (y1 + PAD) * DPI, CAPTION_SIZE * LINE * DPI / 72
    for k, line in enumerate(drawn.lines):
        draw.text((left, top + k * step), line, font=font, fill=CAPTION_GREY, anchor="la")


# --- layout in inches, measured without drawing ------------------------------------------------

EDGE = 0.15  # in: free border inside the figure round what is drawn (tight_layout's default pad)
TICKS = 7 / 72  # in: a tick and the gap to its label (3.5 pt each, matplotlib's defaults)
LABEL_PAD = 4 / 72  # in: between the tick labels and the axis label (matplotlib's default)
TITLE_PAD = 6 / 72  # in: between the axes and its title (matplotlib's default)


@functools.lru_cache(maxsize=4096)
def _line_width(line: str, size: float, weight: str) -> float:
    """The width (pt) of one line of text at ``size`` pt as matplotlib lays it out, unhinted as
    saved (:data:`HINTING`)."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import text_to_path

    prop = FontProperties(size=size, weight=weight)
    return text_to_path.get_text_width_height_descent(line, prop, ismath=False)[0]


@functools.lru_cache(maxsize=256)
def _lines_box(lines: int, size: float, weight: str) -> tuple[float, float]:
    """The bottom and top (pt, from the first line's baseline) of the box that matplotlib lays
    out ``lines`` lines of text in at ``size`` pt: the same for any text of that many lines."""
    import matplotlib
    from matplotlib.text import Text

    ruled, renderer = _ruler()
    laid = Text(0.0, 0.0, "\n".join(["lp"] * lines), fontsize=size, fontweight=weight, ha="left",
                va="baseline")
    laid.set_figure(ruled)
    with matplotlib.rc_context({"text.hinting": HINTING}):
        box = laid.get_window_extent(renderer)
    return box.y0 * 72 / DPI, box.y1 * 72 / DPI


@functools.lru_cache(maxsize=1)
def _ruler():
    """A figure and a renderer at :data:`DPI` to lay text out on, alone: nothing is drawn."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.figure import Figure

    return Figure(dpi=DPI), RendererAgg(1, 1, DPI)


def text_size(strings: Iterable[str], size: float, weight: str = "normal") -> tuple[float, float]:
    """The width of the widest of ``strings`` and the height of the one of most lines, in
    inches, as matplotlib lays them out at ``size`` pt; (0, 0) for none."""
    rows = [str(text).split("\n") for text in strings if text]
    width = max((_line_width(row, size, weight) for lines in rows for row in lines if row), default=0.0)
    lines = max((len(lines) for lines in rows), default=0)
    bottom, top = _lines_box(lines, size, weight) if lines else (0.0, 0.0)
    return width / 72, (top - bottom) / 72


def tick_labels(axis) -> list[str]:
    """The major tick labels ``axis`` will draw at its present limits, from its locator and
    formatter as matplotlib's own tick update does, without making the ticks."""
    low, high = sorted(axis.get_view_interval())
    locations = axis.get_major_locator()()
    labels = axis.get_major_formatter().format_ticks(locations)
    slack = 1e-10 * (high - low)
    return [label for x, label in zip(locations, labels) if low - slack <= x <= high + slack and label]


def ytick_width(ax, size: float = 10.0) -> float:
    """The width (in) of the widest y tick label of ``ax`` at ``size`` pt."""
    return text_size(tick_labels(ax.yaxis), size)[0]


def xtick_overhang(ax, size: float = 10.0) -> float:
    """How far (in) the x tick labels of ``ax`` at ``size`` pt can reach past its sides: half
    the widest, centred on a tick at the end."""
    return 0.5 * text_size(tick_labels(ax.xaxis), size)[0]


def ylabel_space(ax, tick_size: float = 10.0, label_size: float = 10.0) -> float:
    """The room (in) left of ``ax`` for its y tick labels and its y label (rotated: its lines
    side by side), from the axes to the label's outer side."""
    label = ax.get_ylabel()
    lines = text_size([label], label_size)[1] + LABEL_PAD if label else 0.0
    return TICKS + ytick_width(ax, tick_size) + lines


def xlabel_space(tick_size: float = 10.0, label_size: float | None = 10.0) -> float:
    """The room (in) below an axes for one-line x tick labels at ``tick_size`` pt and, unless
    ``label_size`` is None, a one-line x label at ``label_size`` pt."""
    ticks = TICKS + text_size(["0"], tick_size)[1]
    return ticks + (LABEL_PAD + text_size(["x"], label_size)[1] if label_size else 0.0)


def title_space(size: float) -> float:
    """The room (in) above an axes for a one-line title at ``size`` pt."""
    return TITLE_PAD + text_size(["T"], size)[1]


def grid(fig, left: float, bottom: float, right: float, top: float, rows: int = 1, cols: int = 1,
         row_gap: float = 0.0, col_gap: float = 0.0) -> None:
    """Lay the figure's grid of ``rows`` x ``cols`` subplots out between ``left`` and ``right``,
    ``bottom`` and ``top``, ``row_gap`` and ``col_gap`` apart (all in inches)."""
    width, height = fig.get_size_inches()
    panel_w = (right - left - (cols - 1) * col_gap) / cols
    panel_h = (top - bottom - (rows - 1) * row_gap) / rows
    fig.subplots_adjust(left=left / width, right=right / width, bottom=bottom / height, top=top / height,
                        wspace=col_gap / panel_w, hspace=row_gap / panel_h)


def legend_height(rows: int, size: float) -> float:
    """The height (in) of a legend without a frame of ``rows`` rows of one line at ``size`` pt
    (matplotlib's label spacing 0.5 and border pad 0.4 font sizes)."""
    return rows * text_size(["lp"], size)[1] + (0.5 * (rows - 1) + 2 * 0.4) * size / 72


def freeze_ticks(fig) -> None:
    """Fix the major ticks of each axis of ``fig`` whose locator finds them to the ones within
    its limits, once the figure is laid out: the same ticks and labels, without the ticks the
    locator adds beyond the limits, which matplotlib would make (and update) but not draw."""
    from matplotlib.ticker import FixedLocator

    for ax in fig.axes:
        if ax.name != "rectilinear" or not ax.axison or ax.get_label() == "<colorbar>":
            continue
        ax.apply_aspect()  # the limits as drawn
        for axis in (ax.xaxis, ax.yaxis):
            locator = axis.get_major_locator()
            if isinstance(locator, FixedLocator):  # given, or a shared axis' already
                continue
            low, high = sorted(axis.get_view_interval())
            slack = 1e-10 * (high - low)
            axis.set_major_locator(FixedLocator([x for x in locator() if low - slack <= x <= high + slack]))


def place_axis_labels(fig) -> None:
    """Put the axis labels of ``fig`` where matplotlib would, :attr:`labelpad` beyond the axis'
    ticks and tick labels (those measured, :func:`text_size`), once its ticks are fixed: drawing
    then need not lay the tick labels out a second time to find the place."""
    from matplotlib.transforms import ScaledTranslation

    for ax in fig.axes:
        if ax.name != "rectilinear" or not ax.axison:
            continue
        for axis in (ax.xaxis, ax.yaxis):
            side = axis.get_label_position()  # "bottom" or "top", "left" or "right"
            first = side in ("bottom", "left")
            tick = axis.majorTicks[0]
            mark, label = (tick.tick1line, tick.label1) if first else (tick.tick2line, tick.label2)
            room = tick.get_tick_padding() if mark.get_visible() else 0.0  # pt
            if label.get_visible():
                width, height = text_size(tick_labels(axis), label.get_fontsize())
                across = height if (axis is ax.xaxis) == (label.get_rotation() % 180 == 0) else width
                room += tick.get_pad() + 72 * across
            room = (room + axis.labelpad) / 72 * (-1 if first else 1)  # in, outwards
            if axis is ax.xaxis:
                axis.set_label_coords(0.5, 0.0 if first else 1.0,
                                      ax.transAxes + ScaledTranslation(0.0, room, fig.dpi_scale_trans))
            else:
                axis.set_label_coords(0.0 if first else 1.0, 0.5,
                                      ax.transAxes + ScaledTranslation(room, 0.0, fig.dpi_scale_trans))


def rect(fig, left: float, bottom: float, width: float, height: float) -> tuple[float, float, float, float]:
    """The box ``left``, ``bottom``, ``width``, ``height`` (in, from the figure's bottom left)
    as fractions of ``fig``, for ``add_axes`` and ``set_position``."""
    w, h = fig.get_size_inches()
    return (left / w, bottom / h, width / w, height / h)


# --- a matrix and its colour bar ---------------------------------------------------------------

BAR_WIDTH, BAR_PAD, BAR_ASPECT = 0.046, 0.02, 20  # as colorbar(fraction=, pad=, aspect=) has them


def colorbar(image, label: str):
    """A colour bar of ``image`` labelled ``label`` (ticks and label at 7 pt) in an axes of its
    own, for the figure's layout to place (:func:`place_heatmap`)."""
    fig = image.axes.figure
    bar = fig.colorbar(image, cax=fig.add_axes((0.0, 0.0, 1.0, 1.0), label="<colorbar>"))
    bar.set_label(label, fontsize=7)
    bar.ax.tick_params(labelsize=7)
    return bar


def place_heatmap(ax, bar, left: float, bottom: float, right: float, top: float) -> None:
    """Put the matrix ``ax`` and its colour bar ``bar`` into the box from ``left``, ``bottom``
    to ``right``, ``top`` (in), the bar and its tick labels and label at the right, sized as
    ``colorbar(ax=ax)`` sizes them: the bar :data:`BAR_WIDTH` of the width of matrix, gap and
    bar, at most 1/:data:`BAR_ASPECT` of its height, after a gap of :data:`BAR_PAD`."""
    fig = ax.figure
    height = top - bottom
    bar.ax.set_position(rect(fig, left, bottom, height / BAR_ASPECT, height))  # its height sets its ticks
    labels = TICKS + ytick_width(bar.ax, 7) + LABEL_PAD + text_size([bar.ax.get_ylabel()], 7)[1]
    room = right - left - labels  # for matrix, gap and bar
    thin = BAR_WIDTH * room > height / BAR_ASPECT  # a bar narrower than its share: the matrix takes the rest
    block = (room - height / BAR_ASPECT) / (1 - BAR_WIDTH) if thin else room
    ax.set_position(rect(fig, left, bottom, (1 - BAR_WIDTH - BAR_PAD) * block, height))
    bar.ax.set_position(rect(fig, left + (1 - BAR_WIDTH) * block, bottom,
                             min(BAR_WIDTH * block, height / BAR_ASPECT), height))


def readable_text_colour(rgba: Sequence[float]) -> str:
    """"black" or "white", whichever reads better on the colour ``rgba`` (0-1 floats): white
    when the colour's relative luminance (ITU-R BT.709 weights of the linearised sRGB channels)
    is below 0.18, the luminance at which both have about the same contrast."""
    def linear(c: float) -> float:
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = (linear(float(c)) for c in rgba[:3])
    return "white" if 0.2126 * r + 0.7152 * g + 0.0722 * b < 0.18 else "black"


def heatmap(ax, M, rows, cols, title, fmt="{:.0f}", vmax=None, cmap="RdBu_r", fontsize: float = 6.5):
    """``M`` as an image with each entry's value written on it in black or white by luminance
    (:func:`cell_labels`), rows and columns named by ``rows`` and ``cols`` (7 pt); returns the
    image (for :func:`colorbar`)."""
    M = np.asarray(M)
    vmax = vmax or (float(np.max(np.abs(M))) or 1.0)
    image = ax.imshow(M, cmap=cmap, vmin=-vmax if cmap == "RdBu_r" else 0, vmax=vmax,
                      aspect="auto")
    ax.set_xticks(range(len(cols)), cols, rotation=90, fontsize=7)
    ax.set_yticks(range(len(rows)), rows, fontsize=7)
    behind = image.cmap(image.norm(M)).reshape(-1, 4)  # each cell's colour, at once
    i, j = np.indices(M.shape)
    cell_labels(ax, [fmt.format(value) for value in M.flat], np.column_stack([j.ravel(), i.ravel()]),
                [readable_text_colour(c) for c in behind], fontsize)
    ax.set_title(title, fontsize=9, y=1.0)
    return image


# --- text as glyph outlines --------------------------------------------------------------------


@functools.lru_cache(maxsize=4096)
def _centred_text_path(text: str, size: float, weight: str):
    """The outline of ``text`` at ``size`` pt (in pt), centred on (0, 0) as matplotlib centres
    a line of text (ha="center", va="center": on the box it lays it out in)."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath
    from matplotlib.transforms import Affine2D

    path = TextPath((0.0, 0.0), text, prop=FontProperties(size=size, weight=weight))
    bottom, top = _lines_box(1, size, weight)
    left, right = (path.vertices[:, 0].min(), path.vertices[:, 0].max()) if len(path.vertices) else (0.0, 0.0)
    # across: on its outlines' points (within a fraction of a pixel of its advance's centre)
    return path.transformed(Affine2D().translate(-(left + right) / 2, -(bottom + top) / 2))


def cell_labels(ax, texts: Sequence[str], centres, colours: Sequence[str], size: float,
                weight: str = "normal", zorder: float = 3):
    """Write ``texts`` centred on ``centres`` (n x 2, data coordinates of ``ax``) in
    ``colours`` at ``size`` pt, as one collection of their glyphs' outlines: one drawing call
    for a matrix of numbers instead of an artist each, the same glyphs as unhinted text. The
    collection (gid "cell labels") keeps what it says in ``cell_texts`` and ``cell_colours``."""
    from matplotlib.collections import PathCollection
    from matplotlib.transforms import Affine2D

    points = Affine2D().scale(1 / 72) + ax.figure.dpi_scale_trans  # pt -> in -> pixels
    paths = [_centred_text_path(t, size, weight) for t in texts]
    labels: Any = PathCollection(paths, offsets=np.asarray(centres), offset_transform=ax.transData,
                                 transform=points, facecolors=list(colours), edgecolors="none", linewidths=0,
                                 zorder=zorder, gid="cell labels")
    labels.cell_texts, labels.cell_colours = tuple(texts), tuple(colours)
    ax.add_collection(labels, autolim=False)
    return labels


# --- colours -----------------------------------------------------------------------------------


def limb_colours(labels) -> dict[str, str]:
    """A colour per limb of ``labels``: matplotlib's colour cycle (C0 to C9, then again) in the
    order of ``labels``, so that a limb has one colour across the figures of a walk."""
    return {label: f"C{i % 10}" for i, label in enumerate(labels)}
