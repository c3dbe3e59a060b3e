"""Figures like the paper's, drawn with matplotlib (imported lazily, Agg backend), each saying
what it shows and how to read it.

Learning: one twitch, commanded and measured (Fig. 2a), the weights' convergence over the
twitch cycles (Fig. 2b), the Jacobian rescaled per sensor group with a colour bar (Fig. 3), the
limb assignment of eq. (7) (Fig. 4) and the Tegotae matrix K with what it means on the body
(Fig. 5/6).

Every figure has a title, a caption under it (also written into the PNG as its
``Description``), colour bars where colour carries a number, legends outside the data, text
coloured by the luminance of what is behind it, and, on per-limb figures, a small top view of
the body (:func:`limb_map`) that says which limb is where: from the feet of the compiled robot
when given (:func:`foot_layout`), else from the labels (R1 front right, ...). Each public
figure function draws through a ``_draw_*`` twin that returns a :class:`Drawn`, which the
tests read.

Drawing is most of the cost of a run's report, and matplotlib (3.11) spends it on text, a
glyph at a time, and on ticks; so each figure is drawn once, when it is saved:

* laid out once, in inches, from the sizes of its labels measured alone (:func:`_text_size`,
  :func:`_tick_labels`), not by ``tight_layout`` or a tight bounding box, which draw the
  figure to measure it; its ticks fixed to those it shows (:func:`_freeze_ticks`) and its
  axis labels put beside them (:func:`_place_axis_labels`) before it is drawn;
* the numbers on a matrix and the limbs' labels on the top view drawn as one collection of
  glyph outlines each (:func:`_cell_labels`), not an artist per number;
* the title and the caption set onto the page by PIL after the figure is drawn
  (:func:`_set_page_text`), in the figures' font; the figure's own text unhinted
  (:data:`HINTING`), as measured.

The figures are made without pyplot (:func:`_figure`): nothing is kept once one is saved.
"""

from __future__ import annotations

import functools
import io
import math
import textwrap
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from modkit.controller.filters import moving_average
from modkit.controller.gait import label_order, limb_location, side_labels
from modkit.controller.probing import STILL_FRAMES
from modkit.io.outputs import OutputFolder, atomic_path

CAPTION_SIZE = 7.5  # pt
DPI = 120
PNG_COMPRESSION = 3  # zlib level: as small as the default 6 for these figures, in half the time
HINTING = "no_hinting"  # glyphs as their outlines give them (and as measured); hinted: twice the time


def _figure(width: float, height: float):
    """A new figure of ``width`` x ``height`` inches drawn by Agg at :data:`DPI`, not kept by
    pyplot: nothing of it outlives its last reference."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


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


def _finish(fig, title: str, caption: str) -> Drawn:
    """``fig``, laid out already (its axes and their labels inside the figure), with room for
    its title just above and its caption, wrapped to the figure's width, just below: the page
    (without another layout pass: their heights are known). Its ticks and axis labels are
    fixed now (:func:`_freeze_ticks`, :func:`_place_axis_labels`)."""
    width, height = fig.get_size_inches()
    lines = tuple(textwrap.wrap(caption, max(60, int(width * 72 / (CAPTION_SIZE * 0.56)))))
    below = PAD + max(1, len(lines)) * CAPTION_SIZE * LINE / 72 + PAD
    above = PAD + TITLE_SIZE * LINE / 72 + PAD
    _freeze_ticks(fig)
    _place_axis_labels(fig)
    return Drawn(fig, title, caption, (-PAD, -below, width + PAD, height + above), lines)


def _save(drawn: Drawn, path: Path) -> Path:
    """Write ``drawn`` to ``path`` as a PNG of its extent, title and caption in its text chunks
    too; renamed into place when complete. The figure is drawn once, by Agg, onto the whole
    page (its extent is given, not measured); the title and the caption are then set onto the
    page by PIL (:func:`_set_page_text`), a line of text at a time rather than matplotlib's
    glyph at a time."""
    import matplotlib
    from matplotlib.transforms import Bbox
    from PIL import Image, PngImagePlugin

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
    info = PngImagePlugin.PngInfo()
    info.add_text("Title", drawn.title)
    info.add_text("Description", drawn.caption)
    with atomic_path(path) as tmp:
        page.save(tmp, format="png", pnginfo=info, compress_level=PNG_COMPRESSION)
    return path


def _page_font(size: float):
    """The figures' font (matplotlib's, ``findfont``) at ``size`` pt on a page of :data:`DPI`,
    for PIL."""
    from matplotlib.font_manager import FontProperties, findfont
    from PIL import ImageFont

    file, pixels = findfont(FontProperties(size=size)), size * DPI / 72
    try:
        return ImageFont.truetype(file, pixels)
    except TypeError:  # a Pillow before 10.1 takes whole pixels only
        return ImageFont.truetype(file, round(pixels))


def _set_page_text(page, drawn: Drawn) -> None:
    """Set the title of ``drawn`` onto ``page`` (its PNG's pixels) just above the figure, and
    its caption's lines just below it, from 1 % of the figure's width, where :func:`_finish`
    made room for them: the title's descent :data:`PAD` over the figure, the caption's first
    line's ascent :data:`PAD` under it, its lines :data:`LINE` font sizes apart."""
    from PIL import ImageDraw

    x0, _, _, y1 = drawn.extent
    width, height = drawn.figure.get_size_inches()
    left = (0.01 * width - x0) * DPI
    draw = ImageDraw.Draw(page)
    draw.text((left, (y1 - height - PAD) * DPI), drawn.title, font=_page_font(TITLE_SIZE), fill=(0, 0, 0),
              anchor="ld")
    font, top, step = _page_font(CAPTION_SIZE), (y1 + PAD) * DPI, CAPTION_SIZE * LINE * DPI / 72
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

    figure, renderer = _ruler()
    laid = Text(0.0, 0.0, "\n".join(["lp"] * lines), fontsize=size, fontweight=weight, ha="left",
                va="baseline")
    laid.set_figure(figure)
    with matplotlib.rc_context({"text.hinting": HINTING}):
        box = laid.get_window_extent(renderer)
    return box.y0 * 72 / DPI, box.y1 * 72 / DPI


@functools.lru_cache(maxsize=1)
def _ruler():
    """A figure and a renderer at :data:`DPI` to lay text out on, alone: nothing is drawn."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.figure import Figure

    return Figure(dpi=DPI), RendererAgg(1, 1, DPI)


def _text_size(strings: Iterable[str], size: float, weight: str = "normal") -> tuple[float, float]:
    """The width of the widest of ``strings`` and the height of the one of most lines, in
    inches, as matplotlib lays them out at ``size`` pt; (0, 0) for none."""
    rows = [str(text).split("\n") for text in strings if text]
    width = max((_line_width(row, size, weight) for lines in rows for row in lines if row), default=0.0)
    lines = max((len(lines) for lines in rows), default=0)
    bottom, top = _lines_box(lines, size, weight) if lines else (0.0, 0.0)
    return width / 72, (top - bottom) / 72


def _tick_labels(axis) -> list[str]:
    """The major tick labels ``axis`` will draw at its present limits, from its locator and
    formatter as matplotlib's own tick update does, without making the ticks."""
    low, high = sorted(axis.get_view_interval())
    locations = axis.get_major_locator()()
    labels = axis.get_major_formatter().format_ticks(locations)
    slack = 1e-10 * (high - low)
    return [label for x, label in zip(locations, labels) if low - slack <= x <= high + slack and label]


def _ytick_width(ax, size: float = 10.0) -> float:
    """The width (in) of the widest y tick label of ``ax`` at ``size`` pt."""
    return _text_size(_tick_labels(ax.yaxis), size)[0]


def _xtick_overhang(ax, size: float = 10.0) -> float:
    """How far (in) the x tick labels of ``ax`` at ``size`` pt can reach past its sides: half
    the widest, centred on a tick at the end."""
    return 0.5 * _text_size(_tick_labels(ax.xaxis), size)[0]


def _ylabel_space(ax, tick_size: float = 10.0, label_size: float = 10.0) -> float:
    """The room (in) left of ``ax`` for its y tick labels and its y label (rotated: its lines
    side by side), from the axes to the label's outer side."""
    label = ax.get_ylabel()
    lines = _text_size([label], label_size)[1] + LABEL_PAD if label else 0.0
    return TICKS + _ytick_width(ax, tick_size) + lines


def _xlabel_space(tick_size: float = 10.0, label_size: float | None = 10.0) -> float:
    """The room (in) below an axes for one-line x tick labels at ``tick_size`` pt and, unless
    ``label_size`` is None, a one-line x label at ``label_size`` pt."""
    ticks = TICKS + _text_size(["0"], tick_size)[1]
    return ticks + (LABEL_PAD + _text_size(["x"], label_size)[1] if label_size else 0.0)


def _title_space(size: float) -> float:
    """The room (in) above an axes for a one-line title at ``size`` pt."""
    return TITLE_PAD + _text_size(["T"], size)[1]


def _grid(fig, left: float, bottom: float, right: float, top: float, rows: int = 1, cols: int = 1,
          row_gap: float = 0.0, col_gap: float = 0.0) -> None:
    """Lay the figure's grid of ``rows`` x ``cols`` subplots out between ``left`` and ``right``,
    ``bottom`` and ``top``, ``row_gap`` and ``col_gap`` apart (all in inches)."""
    width, height = fig.get_size_inches()
    panel_w = (right - left - (cols - 1) * col_gap) / cols
    panel_h = (top - bottom - (rows - 1) * row_gap) / rows
    fig.subplots_adjust(left=left / width, right=right / width, bottom=bottom / height, top=top / height,
                        wspace=col_gap / panel_w, hspace=row_gap / panel_h)


def _legend_height(rows: int, size: float) -> float:
    """The height (in) of a legend without a frame of ``rows`` rows of one line at ``size`` pt
    (matplotlib's label spacing 0.5 and border pad 0.4 font sizes)."""
    return rows * _text_size(["lp"], size)[1] + (0.5 * (rows - 1) + 2 * 0.4) * size / 72


def _freeze_ticks(fig) -> None:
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


def _place_axis_labels(fig) -> None:
    """Put the axis labels of ``fig`` where matplotlib would, :attr:`labelpad` beyond the axis'
    ticks and tick labels (those measured, :func:`_text_size`), once its ticks are fixed: drawing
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
                width, height = _text_size(_tick_labels(axis), label.get_fontsize())
                across = height if (axis is ax.xaxis) == (label.get_rotation() % 180 == 0) else width
                room += tick.get_pad() + 72 * across
            room = (room + axis.labelpad) / 72 * (-1 if first else 1)  # in, outwards
            if axis is ax.xaxis:
                axis.set_label_coords(0.5, 0.0 if first else 1.0,
                                      ax.transAxes + ScaledTranslation(0.0, room, fig.dpi_scale_trans))
            else:
                axis.set_label_coords(0.0 if first else 1.0, 0.5,
                                      ax.transAxes + ScaledTranslation(room, 0.0, fig.dpi_scale_trans))


def _rect(fig, left: float, bottom: float, width: float, height: float) -> tuple[float, float, float, float]:
    """The box ``left``, ``bottom``, ``width``, ``height`` (in, from the figure's bottom left)
    as fractions of ``fig``, for ``add_axes`` and ``set_position``."""
    w, h = fig.get_size_inches()
    return (left / w, bottom / h, width / w, height / h)


BAR_WIDTH, BAR_PAD, BAR_ASPECT = 0.046, 0.02, 20  # as colorbar(fraction=, pad=, aspect=) has them


def _colorbar(image, label: str):
    """A colour bar of ``image`` labelled ``label`` (ticks and label at 7 pt) in an axes of its
    own, for the figure's layout to place (:func:`_place_heatmap`)."""
    fig = image.axes.figure
    bar = fig.colorbar(image, cax=fig.add_axes((0.0, 0.0, 1.0, 1.0), label="<colorbar>"))
    bar.set_label(label, fontsize=7)
    bar.ax.tick_params(labelsize=7)
    return bar


def _place_heatmap(ax, bar, left: float, bottom: float, right: float, top: float) -> None:
    """Put the matrix ``ax`` and its colour bar ``bar`` into the box from ``left``, ``bottom``
    to ``right``, ``top`` (in), the bar and its tick labels and label at the right, sized as
    ``colorbar(ax=ax)`` sizes them: the bar :data:`BAR_WIDTH` of the width of matrix, gap and
    bar, at most 1/:data:`BAR_ASPECT` of its height, after a gap of :data:`BAR_PAD`."""
    fig = ax.figure
    height = top - bottom
    bar.ax.set_position(_rect(fig, left, bottom, height / BAR_ASPECT, height))  # its height sets its ticks
    labels = TICKS + _ytick_width(bar.ax, 7) + LABEL_PAD + _text_size([bar.ax.get_ylabel()], 7)[1]
    room = right - left - labels  # for matrix, gap and bar
    thin = BAR_WIDTH * room > height / BAR_ASPECT  # a bar narrower than its share: the matrix takes the rest
    block = (room - height / BAR_ASPECT) / (1 - BAR_WIDTH) if thin else room
    ax.set_position(_rect(fig, left, bottom, (1 - BAR_WIDTH - BAR_PAD) * block, height))
    bar.ax.set_position(_rect(fig, left + (1 - BAR_WIDTH) * block, bottom,
                              min(BAR_WIDTH * block, height / BAR_ASPECT), height))


def readable_text_colour(rgba: Sequence[float]) -> str:
    """"black" or "white", whichever reads better on the colour ``rgba`` (0-1 floats): white
    when the colour's relative luminance (ITU-R BT.709 weights of the linearised sRGB channels)
    is below 0.18, the luminance at which both have about the same contrast."""
    def linear(c: float) -> float:
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = (linear(float(c)) for c in rgba[:3])
    return "white" if 0.2126 * r + 0.7152 * g + 0.0722 * b < 0.18 else "black"


def _heatmap(ax, M, rows, cols, title, fmt="{:.0f}", vmax=None, cmap="RdBu_r", fontsize: float = 6.5):
    """``M`` as an image with each entry's value written on it in black or white by luminance
    (:func:`_cell_labels`), rows and columns named by ``rows`` and ``cols`` (7 pt); returns the
    image (for :func:`_colorbar`)."""
    M = np.asarray(M)
    vmax = vmax or (float(np.max(np.abs(M))) or 1.0)
    image = ax.imshow(M, cmap=cmap, vmin=-vmax if cmap == "RdBu_r" else 0, vmax=vmax,
                      aspect="auto")
    ax.set_xticks(range(len(cols)), cols, rotation=90, fontsize=7)
    ax.set_yticks(range(len(rows)), rows, fontsize=7)
    behind = image.cmap(image.norm(M)).reshape(-1, 4)  # each cell's colour, at once
    i, j = np.indices(M.shape)
    _cell_labels(ax, [fmt.format(value) for value in M.flat], np.column_stack([j.ravel(), i.ravel()]),
                 [readable_text_colour(c) for c in behind], fontsize)
    ax.set_title(title, fontsize=9, y=1.0)
    return image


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


def _cell_labels(ax, texts: Sequence[str], centres, colours: Sequence[str], size: float,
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


# --- which limb is where -----------------------------------------------------------------------


def limb_layout(labels: Sequence[str], feet: Mapping[str, Sequence[float]] | None = None
                ) -> dict[str, tuple[float, float]]:
    """Each limb's place in a top view, (forward, left): the given ``feet`` (label ->
    (forward, left), e.g. :func:`foot_layout`), or from the labels alone: R1..Rk and L1..Lk
    in two rows front to back, P1..Pn round a circle counter-clockwise from the forward axis."""
    if feet is not None and all(l in feet for l in labels):
        return {l: (float(feet[l][0]), float(feet[l][1])) for l in labels}
    out = {}
    k = side_labels(labels)
    for n, label in enumerate(labels):
        if k is not None:
            index = int(label[1:])
            out[label] = (-(index - 1.0), 0.8 if label[0] == "L" else -0.8)
        else:
            digits = "".join(c for c in label if c.isdigit())
            i = int(digits) - 1 if digits else n
            a = 2 * math.pi * i / len(labels)
            out[label] = (math.cos(a), math.sin(a))
    return out


def foot_layout(compiled) -> dict[str, tuple[float, float]]:
    """The feet of a :class:`~modkit.export.compiler.CompiledRobot` at its neutral pose, label
    -> (forward, left) in m from the feet's centre, for :func:`limb_layout`."""
    m = compiled.limb_map
    f = np.array(m.forward, dtype=float)
    f = f / (np.linalg.norm(f) or 1.0)
    left = np.cross([0.0, 0.0, 1.0], f)
    feet = np.array([l.foot_position for l in m.limbs], dtype=float)
    centre = feet.mean(axis=0)
    return {l.label: (float((p - centre) @ f), float((p - centre) @ left))
            for l, p in zip(m.limbs, feet)}


def locations(labels: Sequence[str], feet: Mapping[str, Sequence[float]] | None = None) -> dict[str, str]:
    """Each limb's place on the body in words ("front right", ...; :func:`limb_location`)."""
    layout = limb_layout(labels, feet)
    return {l: limb_location(l, labels, layout[l]) for l in labels}


def limb_map(ax, labels: Sequence[str], feet: Mapping[str, Sequence[float]] | None = None,
             colours: Mapping[str, Any] | None = None, highlight: Sequence[str] = (),
             title: str = "which limb is where") -> dict[str, tuple[float, float]]:
    """Draw a small top view of the body into ``ax``: the body's outline, each foot as a disc
    with its label (coloured by ``colours``, ringed when in ``highlight``) and the forward
    arrow, forward to the right and left upwards as in the design picture. Returns the layout."""
    from matplotlib.collections import LineCollection
    from matplotlib.colors import to_rgba
    from matplotlib.patches import FancyArrowPatch, Polygon

    layout = limb_layout(labels, feet)
    xy = np.array([layout[l] for l in labels])
    span = float(np.max(np.ptp(xy, axis=0))) or 1.0
    ax.set_aspect("equal")
    ax.axis("off")
    centre = xy.mean(axis=0)
    if len(xy) >= 3:  # the body: the feet's polygon, drawn in towards the centre
        angles = np.arctan2(xy[:, 1] - centre[1], xy[:, 0] - centre[0])
        hull = centre + 0.55 * (xy[np.argsort(angles)] - centre)
        ax.add_patch(Polygon(hull, closed=True, fc="0.88", ec="0.55", lw=0.8, zorder=1))
    # the legs, the feet and their labels: one artist each for all the limbs
    ax.add_collection(LineCollection([(centre, foot) for foot in xy], colors="0.6", linewidths=1.0,
                                     capstyle="projecting", zorder=2), autolim=False)
    fill = [(colours or {}).get(label, "0.35") for label in labels]
    ax.scatter(xy[:, 0], xy[:, 1], s=230, c=fill, zorder=3, linewidths=2.0,
               edgecolors=["k" if label in highlight else "none" for label in labels])
    _cell_labels(ax, labels, xy, [readable_text_colour(to_rgba(c)) for c in fill], 6.5, weight="bold",
                 zorder=4)
    front = xy[:, 0].max() + 0.25 * span
    ax.add_patch(FancyArrowPatch((front, centre[1]), (front + 0.3 * span, centre[1]),
                                 arrowstyle="-|>", mutation_scale=9, color="k", lw=1.0))
    ax.text(front + 0.15 * span, centre[1] + 0.08 * span, "front", ha="center", va="bottom", fontsize=6)
    ax.set_xlim(xy[:, 0].min() - 0.3 * span, front + 0.4 * span)
    ax.set_ylim(xy[:, 1].min() - 0.3 * span, xy[:, 1].max() + 0.3 * span)
    ax.set_title(title, fontsize=7, y=1.0)
    return layout


def _map_axes(fig, rect=(0.80, 0.62, 0.19, 0.3)):
    """An axes for :func:`limb_map` at ``rect`` of the figure (left, bottom, width, height)."""
    return fig.add_axes(rect)


def _where(label: str, labels: Sequence[str], feet=None) -> str:
    place = locations(labels, feet).get(label, "")
    return f"{label} ({place})" if place else label


# --- Fig. 2a -----------------------------------------------------------------------------------


def twitch_signals(result, path: Path, feet=None) -> Path:
    """Fig. 2a: one twitch of the first lift servo, raw and filtered, the servo's commanded
    goal beside its measured angle."""
    return _save(_draw_twitch_signals(result, feet), path)


def _draw_twitch_signals(result, feet=None) -> Drawn:
    from matplotlib.patches import Rectangle

    routine = result.routine
    protocol = routine.protocol
    motor = result.motors.index(result.lift_motors[0])
    rec = next(r for r in routine.recordings if r.motor == motor and r.direction == 1)
    limb = result.structural_limb[motor]
    cell = result.limbs.index(limb) if limb in result.limbs else 0
    axis = result.normal_rows[cell] - 3 * cell
    t = rec.time - rec.time[STILL_FRAMES - 1]
    measured = np.degrees(rec.servo_positions[:, motor])
    goal = np.zeros(len(t))
    ramp = np.degrees(protocol.ramp(1))
    goal[STILL_FRAMES:STILL_FRAMES + len(ramp)] = ramp[:len(goal) - STILL_FRAMES]
    signals = [
        ("servo angle (deg)", measured),
        (f"load cell {limb}\nup axis ({'xyz'[axis]}) (N)", rec.load_forces[:, cell, axis]),
        ("gyro roll\n(rad/s)", rec.gyro[:, 0]),
        ("accelerometer x\n(m/s²)", rec.accelerometer[:, 0]),
    ]
    fig = _figure(6.2, 7)
    axes = fig.subplots(len(signals), 1, sharex=True)
    for ax, (name, raw) in zip(axes, signals):
        ax.axvspan(0, t[-1], color="C0", alpha=0.08, lw=0)
        ax.plot(t, raw, ".-", color="0.55", lw=0.8, label="measured, raw\n(every 25 ms)")
        ax.plot(t, moving_average(raw[:, None], 5)[:, 0], "-", color="C0", lw=1.6,
                label="measured, moving\naverage of 5 (eq. 6)")
        ax.set_ylabel(name, fontsize=8)
    # the goal sent at sample k holds until the next: a step after each sample
    axes[0].step(t, np.concatenate([goal[1:], goal[-1:]]), where="post", color="C1", lw=1.6,
                 label=f"commanded goal\n(ramp to {ramp[-1]:.1f}°)")
    shaded = Rectangle((0, 0), 1, 1, color="C0", alpha=0.15, label="the ramp eq. (6)\nlearns on")
    handles, names = axes[0].get_legend_handles_labels()
    axes[-1].set_xlabel("time from the ramp's start (s)")
    width, height = fig.get_size_inches()  # the panels in the left 70 %, 0.2 in apart
    bottom, right, top = EDGE + _xlabel_space(), 0.70 * width - EDGE, height - EDGE
    _grid(fig, 1.0, bottom, right, top, rows=len(axes), row_gap=0.2)  # their heights choose the y ticks
    left = EDGE + max(_ylabel_space(ax, 10, 8) for ax in axes)
    _grid(fig, left, bottom, right, top, rows=len(axes), row_gap=0.2)
    fig.legend(handles + [shaded], names + [shaded.get_label()], loc="upper left",
               bbox_to_anchor=(0.71, 0.93), fontsize=7, frameon=False)
    limb_map(_map_axes(fig, (0.73, 0.42, 0.25, 0.25)), result.limbs, feet, highlight=(limb,),
             title=f"twitching: {limb}")
    at_rest = float(np.mean(measured[:STILL_FRAMES]))
    short = float(ramp[-1] - measured[-1])
    c = result.parameters.get("compliance", {}).get("twitching", {})
    setting = (f" (compliance margin {c['margin']}, slope {c['slope']} position units)"
               if {"margin", "slope"} <= set(c) else "")
    title = (f"{result.design}: one twitch of {result.motors[motor]}, the lift servo of "
             f"{_where(limb, result.limbs, feet)}, + direction, first cycle")
    caption = (f"Orange: the goal sent to the servo every {1000 * protocol.dt:.0f} ms, "
               f"{ramp[-1] / len(ramp):.2f}° a sample up to {ramp[-1]:.1f}°. Grey: what the sensors "
               f"read (the servo's own position, in 0.29° steps); blue: its causal moving average of "
               f"5. The measured angle ends {measured[-1]:.1f}°, {short:.1f}° short of the goal, and "
               f"stood {at_rest:.1f}° off it at rest: a compliant position servo{setting} makes "
               "torque in proportion to its error, so it needs an error to carry the leg's load "
               "and to move it, and trails a moving goal. Eq. (6) learns from the measured rates, "
               "so its weights are per degree actually turned. Shaded: the ramp's samples, the "
               f"only ones eq. (6) learns on. Lower panels: the load on {limb}'s cell as its foot "
               "is lifted, and what the IMU on the body sees.")
    return _finish(fig, title, caption)


# --- Fig. 2b -----------------------------------------------------------------------------------


def _per_cycle(result, direction: int) -> tuple[np.ndarray | None, dict[int, list[int]]]:
    """The weight history of one twitch direction and, per motor, the update after each of its
    twitches (one per cycle)."""
    jac = result.learning.jacobian
    hist = jac.history_positive if direction == 1 else jac.history_negative
    ends: dict[int, list[int]] = {}
    n = 0
    for record in result.learning.records:
        if record.direction != direction:
            continue
        n += len(record.mdot)
        ends.setdefault(record.motor, []).append(n - 1)
    return hist, ends


ROLE_ORDER = {"lift": 0, "swing": 1, "other": 2}
SETTLED = 0.1  # a weight that changed less than this fraction in the last twitch cycle has settled


def weight_convergence(result, path: Path, feet=None) -> Path:
    """Fig. 2b: each motor's weight on its own limb's load cell (up axis), after each twitch
    cycle, both directions, one panel per motor."""
    return _save(_draw_weight_convergence(result, feet), path)


def _draw_weight_convergence(result, feet=None) -> Drawn:
    limbs = sorted(result.limbs, key=label_order)
    where = locations(result.limbs, feet)
    columns = {l: sorted((j for j, own in enumerate(result.structural_limb) if own == l),
                         key=lambda j: (ROLE_ORDER.get(result.motor_roles[j], 3), result.motors[j]))
               for l in limbs}
    n_rows = max([len(v) for v in columns.values()] + [1])
    fig = _figure(1.75 * len(limbs) + 0.6, 1.75 * n_rows + 0.4)
    axes = fig.subplots(n_rows, len(limbs), squeeze=False, sharex=True)
    histories = {d: _per_cycle(result, d) for d in (1, -1)}
    changes = []
    for c, limb in enumerate(limbs):
        for r in range(n_rows):
            ax = axes[r][c]
            if r >= len(columns[limb]):
                ax.axis("off")
                continue
            j = columns[limb][r]
            row = result.normal_rows[result.limbs.index(limb)]
            finals = []
            for d, style, marker in ((1, "-", "o"), (-1, "--", "s")):
                hist, ends = histories[d]
                if hist is None or j not in ends:
                    continue
                values = hist[ends[j], row, j]
                cycles = np.arange(1, len(values) + 1)
                ax.plot(cycles, values, style, marker=marker, ms=3.5, lw=1.2,
                        color="C3" if d == 1 else "C0", label=f"{'+' if d == 1 else '-'} twitches")
                if len(values) >= 2:
                    changes.append((result.motor_roles[j], abs(values[-1] - values[-2]),
                                    abs(values[-1]) or 1.0))
                finals.append(values[-1])
            if finals:
                mean = float(np.mean(finals))
                ax.axhline(mean, color="0.3", lw=0.8, ls=":")
                ax.text(0.97, 0.05, f"learned {mean:+.2g}", transform=ax.transAxes, ha="right",
                        va="bottom", fontsize=6.5, color="0.2")
            ax.set_title(f"{result.motors[j]} ({result.motor_roles[j]})", fontsize=7, y=1.0)
            ax.tick_params(labelsize=6.5)
            ax.margins(y=0.25)
            if c == 0:
                ax.set_ylabel("w (N/rad)", fontsize=7)
            if r == n_rows - 1 or r == len(columns[limb]) - 1:
                ax.set_xlabel("twitch cycle", fontsize=7)
                ax.set_xticks(range(1, result.routine.protocol.cycles + 1))
        axes[0][c].annotate(f"{limb} {where[limb]}".strip(), (0.5, 1.28), xycoords="axes fraction",
                            ha="center", fontsize=8, fontweight="bold")
    handles, names = axes[0][0].get_legend_handles_labels()
    width, height = fig.get_size_inches()  # margins in inches: a grid of equal panels needs no tight layout
    fig.subplots_adjust(left=0.7 / width, right=1 - 0.12 / width, bottom=0.5 / height,
                        top=1 - 0.95 / height, wspace=0.5, hspace=0.65)
    fig.legend(handles, names, loc="center", bbox_to_anchor=(0.5, 1 - 0.2 / height), ncol=2, fontsize=7.5,
               frameon=False)
    skipped = sum(own is None for own in result.structural_limb)
    lift = [d / size for role, d, size in changes if role == "lift"]
    lift_sizes = [size for role, _, size in changes if role == "lift"]
    rest = [(d, size) for role, d, size in changes if role != "lift"]
    settled = ""
    if lift:
        settled = ("settles" if max(lift) <= SETTLED else "has not settled yet") + (
            f": the lift servos' weights, which K of eq. (8) is made of, changed by at most "
            f"{100 * max(lift):.0f} % in the last cycle")
    if rest:
        smaller = " (much smaller on this axis)" if lift_sizes and max(
            size for _, size in rest) < 0.3 * min(lift_sizes) else ""
        settled += (("; " if settled else "") + f"the other servos' weights{smaller} by at most "
                    f"{max(d for d, _ in rest):.2g} N/rad")
    title = (f"{result.design}: how the weights of eq. (6) settle, twitch cycle by twitch cycle "
             f"(eta = {result.eta:.3g})")
    caption = ("Each panel is one motor and the weight eq. (6) has learned for it on the up axis of "
               "its own limb's load cell (\"LC L1 up\": the load cell of limb L1, the axis that "
               "points up at the neutral pose), in N of load per rad of servo angle, read after each "
               "of that motor's twitches: red for the + twitches, blue for the - twitches, which "
               "learn apart; dotted, the mean of their last values, the learned Jacobian's entry. Within a "
               "twitch the weight follows each ramp sample and swings; read after each twitch it "
               f"{settled or 'cannot be judged from one cycle'}. A negative weight: turning the "
               "servo positive unloads the cell." +
               (f" {skipped} motor(s) on no limb are not shown." if skipped else ""))
    return _finish(fig, title, caption)


# --- Fig. 3 ------------------------------------------------------------------------------------


def jacobian(result, path: Path) -> Path:
    """Fig. 3: both twitch directions, rescaled to +-100 within each sensor group, with a
    colour bar and the scale of each group."""
    return _save(_draw_jacobian(result), path)


def _draw_jacobian(result) -> Drawn:
    W = result.learning.jacobian.interleaved.copy()
    n_lc = len(result.cells)
    groups = [("load cells", slice(0, 3 * n_lc), "N/rad"),
              ("body speed", slice(3 * n_lc, 3 * n_lc + 3), "(m/s)/(rad/s)"),
              ("gyro", slice(3 * n_lc + 3, None), "(rad/s)/(rad/s)")]
    scales = []
    for _, span, unit in groups:
        peak = float(np.max(np.abs(W[span]))) or 1.0
        W[span] = 100 * W[span] / peak
        scales.append(f"{peak:.3g} {unit}")
    cols = [f"{m} {d}" for m in result.motors for d in "-+"]
    names = [s.replace("speed", "body speed") for s in result.sensors]
    fig = _figure(max(6.5, 0.36 * len(cols) + 2), max(4.5, 0.3 * len(names) + 1))
    ax = fig.add_subplot()
    bar = _colorbar(_heatmap(ax, W, names, cols, "", vmax=100), "% of the group's largest |weight|")
    for boundary in (3 * n_lc, 3 * n_lc + 3):
        ax.axhline(boundary - 0.5, color="k", lw=1.2)
    for j in range(1, len(result.motors)):
        ax.axvline(2 * j - 0.5, color="0.5", lw=0.4)
    ax.set_title("100 = " + "; ".join(f"{name}: {scale}" for (name, _, _), scale in zip(groups, scales)),
                 fontsize=8, y=1.0)
    width, height = fig.get_size_inches()
    _place_heatmap(ax, bar, EDGE + TICKS + _text_size(names, 7)[0], EDGE + TICKS + _text_size(cols, 7)[0],
                   width - EDGE, height - EDGE - _title_space(8))
    title = f"{result.design}: the learned sensor-motor Jacobian, eq. (6), both twitch directions"
    caption = ("Columns: each motor twitched - and +; rows: the sensor channels. Each entry is how much "
               "that channel changed per radian of the motor's angle (a weight of eq. (6)), in percent "
               "of the largest magnitude within its group of rows, so that groups of different units "
               "read on one colour scale: load cells (x, y, z of each cell, in its own frame), body "
               "speed (x, y, z in the IMU's frame, integrated from the accelerometer, gravity removed "
               "at rest) and gyro (roll, pitch, yaw rates). What 100 is in each group is given above "
               "the matrix. Red: the channel grows as the motor turns positive; blue: it falls.")
    return _finish(fig, title, caption)


# --- Fig. 4 ------------------------------------------------------------------------------------


def limb_assignment(result, path: Path, feet=None) -> Path:
    """Fig. 4: eq. (7) impact of each motor on each load cell, per motor in percent of its
    strongest; boxes: the motor's own limb, green when eq. (7) found it, red when not."""
    return _save(_draw_limb_assignment(result, feet), path)


def _draw_limb_assignment(result, feet=None) -> Drawn:
    from matplotlib.patches import Rectangle

    peak = np.max(result.impact, axis=0)
    impact = 100 * result.impact / np.where(peak > 0, peak, 1.0)
    margins = result.own_cell_margin
    cols = [f"{m}\n{own or '-'} {role}" + ("" if math.isnan(margin) else f"\n×{margin:.2f}")
            for m, own, role, margin in zip(result.motors, result.structural_limb, result.motor_roles,
                                            margins)]
    fig = _figure(max(6, 0.75 * len(result.motors) + 2.5), 0.5 * len(result.cells) + 2.2)
    ax = fig.add_subplot()
    where = locations(result.limbs, feet)
    rows = [f"LC {c} ({where[c]})" if where.get(c) else f"LC {c}" for c in result.cells]
    image = _heatmap(ax, impact, rows, cols, "", cmap="Purples", vmax=100, fontsize=7)
    bar = _colorbar(image, "impact, % of the motor's strongest")
    ax.tick_params(axis="x", rotation=0)
    for j, (own, assigned) in enumerate(zip(result.structural_limb, result.assigned_limb)):
        if own in result.limbs:
            i = result.limbs.index(own)
            ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False,
                                   ec="#1a9641" if own == assigned else "#d7191c", lw=2.5))
        if assigned != own and assigned in result.limbs:
            ax.plot(j, result.limbs.index(assigned) - 0.3, marker="v", color="#d7191c", ms=5)
    agree, n = result.found, result.limb_motors
    width, height = fig.get_size_inches()  # the matrix and its colour bar in the left 82 %
    _place_heatmap(ax, bar, EDGE + TICKS + _text_size(rows, 7)[0], EDGE + TICKS + _text_size(cols, 7)[1],
                   0.82 * width - EDGE, height - EDGE)
    limb_map(_map_axes(fig, (0.82, 0.35, 0.17, 0.5)), result.limbs, feet)
    verdict = ("every motor was found on its own limb: the twitching recovered the body's structure"
               if agree == n else f"{n - agree} motor(s) were put on another limb")
    title = f"{result.design}: limb assignment, eq. (7): {agree}/{n} motors on their own limb"
    caption = ("Each column is a motor (its name, its own limb in the compiled robot and its role, and "
               "×: its impact on its own limb's cell over the strongest other cell's, above 1 when it "
               "wins). Each number is the motor's impact on a load cell, eq. (7) (the size of the "
               "weights of the cell's x, y and z), in percent of that motor's strongest, so the 100 "
               "in each column is the cell eq. (7) assigns it to. A box marks the motor's own limb: "
               "green when eq. (7) assigned it there, red when another cell won (marked ▼). "
               f"Here {verdict}. The walk does not depend on it: K (eq. 8) takes each limb's lift "
               "servo from the compiled robot.")
    return _finish(fig, title, caption)


# --- Fig. 5/6 ----------------------------------------------------------------------------------


def tegotae_matrix(result, path: Path, feet=None) -> Path:
    """Fig. 5/6: K of eq. (8), normalised (with the raw scale), and what its entries mean on
    the body: which limbs the lifting of a limb unloads, and which take its load."""
    return _save(_draw_tegotae_matrix(result, feet), path)


def _near_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray, within: float = 0.15) -> bool:
    """Whether ``p`` lies within ``within`` of the segment's length of the segment a-b, inside it."""
    d = b - a
    length = float(np.linalg.norm(d)) or 1.0
    t = float((p - a) @ d) / length ** 2
    return 0.0 < t < 1.0 and float(np.linalg.norm(a + t * d - p)) < within * length


def _draw_tegotae_matrix(result, feet=None) -> Drawn:
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch

    K = np.asarray(result.k, dtype=float)
    scale = float(np.max(np.abs(result.k_raw)))
    fig = _figure(10, 4.3)
    heat, ax = fig.add_axes((0.0, 0.0, 0.5, 1.0)), fig.add_axes((0.5, 0.0, 0.5, 1.0))
    rows = [f"lift {l}" for l in result.limbs]
    image = _heatmap(heat, K, rows, [f"load {c}".replace(" ", "\n") for c in result.cells],
                     "K, eq. (8), normalised",
                     fmt="{:+.2f}", vmax=1.0, fontsize=7.5)
    bar = _colorbar(image, "k_ij (1 = " f"{scale:.3g} N/rad)")
    heat.tick_params(axis="x", rotation=0)
    layout = limb_map(ax, result.limbs, feet, title="K on the body (mean of k_ij and k_ji)")
    n = len(result.limbs)
    for i in range(n):
        for j in range(i + 1, n):
            v = 0.5 * (K[i, j] + K[j, i])
            if abs(v) < 0.05:
                continue
            a, b = np.array(layout[result.limbs[i]]), np.array(layout[result.limbs[j]])
            # an edge that would pass over a third limb (a row of feet) is bent round it
            between = [np.array(layout[l]) for k, l in enumerate(result.limbs) if k not in (i, j)]
            bent = any(_near_segment(p, a, b) for p in between)
            ax.add_patch(FancyArrowPatch(tuple(a), tuple(b), arrowstyle="-", gid="coupling",
                                         connectionstyle=f"arc3,rad={0.35 if bent else 0.0}",
                                         color="#2166ac" if v < 0 else "#b2182b", lw=0.6 + 4 * abs(v),
                                         alpha=0.75, zorder=2.5, shrinkA=0, shrinkB=0))
    ax.legend([Line2D([], [], color="#2166ac", lw=3), Line2D([], [], color="#b2182b", lw=3)],
              ["k < 0: lifting one unloads the other too", "k > 0: the other takes up the load"],
              loc="upper center", bbox_to_anchor=(0.5, -0.02), fontsize=7, frameon=False)
    width, height = fig.get_size_inches()  # matrix and bar, a gap of 0.5 in, the body, 1.15 : 1
    left, gap = EDGE + TICKS + _text_size(rows, 7)[0], 0.5
    bottom = EDGE + max(_xlabel_space(7, None), 0.02 * (height - 2 * EDGE) + _legend_height(2, 7))
    split = left + 1.15 / 2.15 * (width - EDGE - left - gap)
    _place_heatmap(heat, bar, left, bottom, split, height - EDGE - _title_space(9))
    ax.set_position(_rect(fig, split + gap, bottom, width - EDGE - split - gap,
                          height - EDGE - _title_space(7) - bottom))
    largest, extra = result.own_largest, K.shape[1] > n
    title = f"{result.design}: Tegotae coefficients K of eq. (8); sigma = {result.sigma:.3g}"
    caption = ("Left: row i is limb i's lift servo, column j limb j's load cell: k_ij is how the load "
               "on j changes as limb i lifts (eq. 8: w[LCz(j), lift(i)], signed so that k_ii < 0), "
               f"divided by the largest |k| ({scale:.3g} N/rad) so that K lies in [-1, 1] and sigma "
               "alone sets the feedback's strength in eq. (3). Right: the same on the body: a blue "
               "line joins limbs that unload together (lifting one unloads the other, as it unloads "
               "itself), a red line limbs where one takes up the load the other sheds; the thicker, "
               f"the stronger. In {largest} of {n} rows the diagonal (own load) is the largest entry."
               + (" Columns beyond the limbs' own cells are the other load cells (a second cell in a "
                  "limb, one in the body); the body view shows the limbs' own cells only." if extra else ""))
    return _finish(fig, title, caption)


def matrix_comparison(result, robot_k: np.ndarray, path: Path, note: str = "") -> Path:
    """The learned K beside the real robot's (both in the learned K's limb order), with their
    difference: where the simulated kit learns otherwise than the robot did."""
    fig = _figure(13, 4)
    axes = [fig.add_subplot(1, 3, i + 1) for i in range(3)]
    labels = result.limbs
    _heatmap(axes[0], result.k, labels, labels, "learned in modkit", fmt="{:.2f}", vmax=1.0)
    _heatmap(axes[1], robot_k, labels, labels, "learned by the real robot", fmt="{:.2f}", vmax=1.0)
    bar = _colorbar(_heatmap(axes[2], result.k - robot_k, labels, labels, "modkit minus robot", fmt="{:.2f}",
                             vmax=1.0), "k_ij (normalised)")
    width, height = fig.get_size_inches()  # three boxes alike, the last holding the colour bar too
    names = TICKS + _text_size(labels, 7)[0]
    bottom, top, gap = EDGE + names, height - EDGE - _title_space(9), names + 0.3
    box = (width - 2 * EDGE - names - 2 * gap) / 3
    x = [EDGE + names + k * (box + gap) for k in range(3)]
    for ax, left in zip(axes[:2], x):
        ax.set_position(_rect(fig, left, bottom, (1 - BAR_WIDTH - BAR_PAD) * box, top - bottom))
    _place_heatmap(axes[2], bar, x[2], bottom, x[2] + box, top)
    title = (f"{result.design}: normalised Tegotae matrix K (rows: limb i, columns: load cell j)"
             + (f"; {note}" if note else ""))
    caption = ("Each matrix on the same colour scale, -1 (blue) to 1 (red); row i is limb i's lift "
               "servo, column j the load cell of limb j (eq. 8).")
    return _save(_finish(fig, title, caption), path)


def write_learning(result, folder: OutputFolder, figures: bool = True, feet=None) -> list[Path]:
    """``learning.json`` (and the figures) of a :class:`~modkit.sim.learning.LearningResult`
    into ``folder``; returns the paths. ``feet`` (:func:`foot_layout`) places the limbs in the
    figures' top views."""
    import json

    paths = [folder.write_text("learning.json", json.dumps(result.to_dict(), indent=1) + "\n")]
    return paths + (learning_figures(result, folder, feet) if figures else [])


def learning_figures(result, folder: OutputFolder, feet=None) -> list[Path]:
    """Fig. 2a, 2b, 3, 4 and 5/6 of a :class:`~modkit.sim.learning.LearningResult`, as PNGs
    into ``folder``; returns their paths."""
    return [
        twitch_signals(result, folder.path_for("fig2a_twitch.png"), feet),
        weight_convergence(result, folder.path_for("fig2b_convergence.png"), feet),
        jacobian(result, folder.path_for("fig3_jacobian.png")),
        limb_assignment(result, folder.path_for("fig4_limb_assignment.png"), feet),
        tegotae_matrix(result, folder.path_for("fig5_tegotae.png"), feet),
    ]
