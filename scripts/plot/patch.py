#!/usr/bin/env python3
"""Plot a woven patch (`loom weave`, schema loom.patch/1) as a PNG figure.

    python3 scripts/plot/patch.py views OUT.png PATCH.json [--tiles N]

KIND is (for now) only
  views  three panels: (1) the top view (x-y) of the patch tiled N x N with its lattice
        vectors (--tiles, default 2, at most 16), every yarn a band 2 radius wide in its
        colour (linear RGB shown as sRGB) with a thin darker (for a near-black yarn, lighter)
        outline inside that width, cut into short pieces drawn in order of their mean height
        (a painter's algorithm) so that a yarn on top hides the yarns below it, and the
        patch's own cell (a, b from the origin) dashed; (2) the side view of the warp yarns
        (y-z, looking along x) and (3) of the weft yarns (x-z, looking along y) over one
        period of the first yarn of the role plus a wrap of 12% of it on either side (dotted
        lines mark the period): that yarn as a tube in its colour with its centerline (black)
        and its plies' B-spline curves (thin, one colour each), the other yarns of the role as
        thin dashed grey centerlines, and the yarns of the other role as cross-sections
        (ellipses of their width and height) where they pass the first yarn's mean x (or y). All three
        are to scale (equal aspect); band widths, set in points, are computed from the laid-out
        axes' data-to-points scale. The title gives params (the pattern first), the lattice
        and the relaxation (energy initial -> final, residual, iterations, converged).

Schema loom.patch/1 (lengths in mm): {"schema", "units": "mm", "params": {...} (what made
it), "lattice": {"a": [x, y, z], "b": [x, y, z]}, "relaxation": {"initial_energy", "energy",
"residual", "iterations", "converged"}, "yarns": [{"role": "warp" | "weft", "thread",
"color": [r, g, b] (linear RGB in [0, 1]), "half_width", "half_height", "period": [x, y, z] (the lattice
translation along the yarn: its centerline goes on as its copy translated by it),
"centerline": [[x, y, z], ...] (one period), "helix_radius", "turns", "plies": [{"radius",
"control_points": [[x, y, z], ...] (a uniform cubic B-spline: segment j uses points j..j+3,
so n + 3 points give the n segments of one period), "fit_max_error", "fit_rms_error"}]}]}.
Warp yarns run along y, weft yarns along x, z is the cloth normal. params, relaxation, plies
and the per-yarn helix_radius, turns and fit errors are optional here.

Needs Debian 12's python3-matplotlib and python3-numpy. Bad input or an unwritable output
gives one line `plot: error: ...` on stderr and exit code 2. The PNG is written at 150 dpi
through a temporary file renamed over OUT.
"""

import json
import math
import os
import sys
import textwrap

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))  # plot_common lives beside it
# plot_common first: it exits with a `plot: error: ...` line when matplotlib or numpy is missing
from plot_common import (Parser, PlotError, finite_number, need_fields,  # noqa: E402
                         read_json, run, save_png)

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Ellipse, Patch, Polygon  # noqa: E402
import numpy as np  # noqa: E402

SCHEMA = "loom.patch/1"
ROLES = ("warp", "weft")
DPI = 150
MAX_TILES = 16
FIG_WIDTH = 15.0  # inches
TOP_WIDTH_RATIO = 1.0  # the top view's column against the side views' column
SIDE_WIDTH_RATIO = 1.25
OUTLINE_PT = 0.9  # a yarn's outline, points, inside its band 2 radius wide
SEGMENTS_PER_RADIUS = 3  # top view: a yarn is cut into pieces at most radius / this long
# A piece's outline runs on this fraction of its length past either end, its fill further, so
# that the pieces of a yarn join without seams (the fill covers its neighbour's outline ends).
OUTLINE_OVERLAP, FILL_OVERLAP = 0.15, 0.35
WRAP = 0.12  # side views: this fraction of the period shown before and after it
BSPLINE_SAMPLES = 24  # points per B-spline segment
PLY_COLORS = ("tab:orange", "tab:green", "tab:purple", "tab:cyan", "tab:pink", "tab:olive",
              "tab:brown", "tab:red")
OTHER_CENTERLINE = {"color": "0.4", "linewidth": 0.8, "linestyle": (0, (4, 2)), "zorder": 3.5}
BACKGROUND = "#dde1e6"  # behind the yarns: light grey, so that white yarns show
CELL_STYLE = {"color": "black", "linewidth": 0.9, "linestyle": (0, (5, 3)), "zorder": 5}


class Yarn:
    """One yarn of the patch; points in mm, colour in linear RGB."""

    def __init__(self, role, thread, color, radius, half_height, period, centerline, plies,
                 helix_radius, turns, where):
        self.role, self.thread, self.color, self.radius = role, thread, color, radius
        self.half_height = half_height  # radius is the half-width
        self.period, self.centerline, self.plies = period, centerline, plies
        self.helix_radius, self.turns, self.where = helix_radius, turns, where

    @property
    def label(self) -> str:
        return f"{self.role} {self.thread}"

    def closed(self) -> np.ndarray:
        """The centerline over one period with its first point's copy one period on."""
        return np.vstack([self.centerline, self.centerline[:1] + self.period])


class Ply:
    def __init__(self, radius, control, max_error, rms_error):
        self.radius, self.control = radius, control
        self.max_error, self.rms_error = max_error, rms_error


class PatchFile:
    def __init__(self, path, params, a, b, relaxation, yarns):
        self.path, self.params, self.a, self.b = path, params, a, b
        self.relaxation, self.yarns = relaxation, yarns

    def role(self, role: str) -> list[Yarn]:
        return [y for y in self.yarns if y.role == role]


# ---------------------------------------------------------------------------------------
# Reading


def _vec3(value, what: str, where: str) -> np.ndarray:
    """`value` as 3 finite numbers, or a PlotError."""
    if not isinstance(value, list) or len(value) != 3:
        raise PlotError(f"{what} must be a list of 3 numbers [x, y, z], got "
                        f"{json.dumps(value)[:60]} ({where})")
    return np.array([finite_number(v, what, where) for v in value])


def _points(value, what: str, least: int, where: str) -> np.ndarray:
    """`value` as an (n, 3) array of finite numbers, n >= `least`, or a PlotError."""
    if not isinstance(value, list) or len(value) < least:
        got = f"{len(value)} points" if isinstance(value, list) else type(value).__name__
        raise PlotError(f"{what} must be a list of at least {least} points [x, y, z], got "
                        f"{got} ({where})")
    return np.array([_vec3(p, f"{what}[{i}]", where) for i, p in enumerate(value)])


def _positive(value, what: str, where: str) -> float:
    x = finite_number(value, what, where)
    if x <= 0:
        raise PlotError(f"{what} must be positive, got {json.dumps(value)} ({where})")
    return x


def _optional_number(obj: dict, key: str, where: str) -> float | None:
    return None if obj.get(key) is None else finite_number(obj[key], key, where)


def _read_ply(obj, where: str) -> Ply:
    need_fields(obj, "a ply", ("radius", "control_points"), where)
    control = _points(obj["control_points"], "control_points", 4, where)
    return Ply(_positive(obj["radius"], "radius", where), control,
               _optional_number(obj, "fit_max_error", where),
               _optional_number(obj, "fit_rms_error", where))


def _read_yarn(obj, where: str) -> Yarn:
    need_fields(obj, "a yarn",
                ("role", "thread", "color", "half_width", "half_height", "period", "centerline"),
                where)
    role = obj["role"]
    if role not in ROLES:
        raise PlotError(f"role must be \"warp\" or \"weft\", got {json.dumps(role)} ({where})")
    thread = obj["thread"]
    if isinstance(thread, bool) or not isinstance(thread, int):
        raise PlotError(f"thread must be an integer, got {json.dumps(thread)} ({where})")
    color = _vec3(obj["color"], "color", where)
    if np.any(color < -1e-6) or np.any(color > 1 + 1e-6):
        raise PlotError(f"color must be linear RGB in [0, 1], got {json.dumps(obj['color'])} "
                        f"({where})")
    period = _vec3(obj["period"], "period", where)
    if np.linalg.norm(period) == 0:
        raise PlotError(f"period must not be zero ({where})")
    centerline = _points(obj["centerline"], "centerline", 2, where)
    plies_value = obj.get("plies", [])
    if not isinstance(plies_value, list):
        raise PlotError(f"plies must be an array ({where})")
    plies = [_read_ply(p, f"{where}, plies[{k}]") for k, p in enumerate(plies_value)]
    turns = obj.get("turns")
    return Yarn(role, thread, color, _positive(obj["half_width"], "half_width", where),
                _positive(obj["half_height"], "half_height", where), period, centerline, plies, _optional_number(obj, "helix_radius", where),
                turns if isinstance(turns, int) and not isinstance(turns, bool) else None,
                where)


def load(path: str) -> PatchFile:
    """A loom.patch/1 file, checked."""
    doc = read_json(path, SCHEMA)
    need_fields(doc, "the file", ("lattice", "yarns"), path)
    units = doc.get("units", "mm")
    if units != "mm":
        raise PlotError(f"units must be \"mm\", got {json.dumps(units)} ({path})")
    lattice = doc["lattice"]
    need_fields(lattice, "lattice", ("a", "b"), f"{path}, lattice")
    a = _vec3(lattice["a"], "lattice.a", path)
    b = _vec3(lattice["b"], "lattice.b", path)
    if abs(a[0] * b[1] - a[1] * b[0]) < 1e-12:
        raise PlotError(f"lattice.a and lattice.b must span the x-y plane ({path})")
    params = doc.get("params") or {}
    if not isinstance(params, dict):
        raise PlotError(f"params must be an object ({path})")
    relaxation = doc.get("relaxation")
    if relaxation is not None and not isinstance(relaxation, dict):
        raise PlotError(f"relaxation must be an object ({path})")
    if not isinstance(doc["yarns"], list) or not doc["yarns"]:
        raise PlotError(f"'yarns' must be a non-empty array ({path})")
    yarns = [_read_yarn(y, f"{path}, yarns[{i}]") for i, y in enumerate(doc["yarns"])]
    return PatchFile(path, params, a, b, relaxation, yarns)


# ---------------------------------------------------------------------------------------
# Geometry


def srgb(linear: np.ndarray) -> np.ndarray:
    """Linear RGB in [0, 1] to sRGB (the sRGB transfer curve)."""
    c = np.clip(np.asarray(linear, dtype=float), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def outline_color(rgb: np.ndarray) -> np.ndarray:
    """A yarn's outline: darker than its sRGB colour, or lighter when that is near black."""
    luminance = float(np.dot(rgb, (0.2126, 0.7152, 0.0722)))
    return rgb * 0.45 if luminance > 0.12 else rgb * 0.5 + 0.45


def bspline(control: np.ndarray, samples: int = BSPLINE_SAMPLES) -> np.ndarray:
    """A uniform cubic B-spline (segment j on control points j..j+3), `samples` points per
    segment plus the last segment's end: ((n - 3) samples + 1, 3)."""
    t = np.linspace(0.0, 1.0, samples, endpoint=False)
    basis = np.stack([(1 - t) ** 3, 3 * t ** 3 - 6 * t ** 2 + 4,
                      -3 * t ** 3 + 3 * t ** 2 + 3 * t + 1, t ** 3], axis=1) / 6.0
    segments = len(control) - 3
    curve = [basis @ control[j:j + 4] for j in range(segments)]
    end = np.array([0.0, 1.0, 4.0, 1.0]) / 6.0 @ control[segments - 1:segments + 3]  # t = 1
    return np.vstack(curve + [end[None, :]])


def periodic_window(curve: np.ndarray, period: np.ndarray, wrap: float) -> np.ndarray:
    """A curve sampled over one period (its last point the first one period on) continued by
    its translated copies to `wrap` of the period's sample count before and after."""
    body = curve[:-1]
    n = len(body)
    extra = max(1, int(math.ceil(wrap * n)))
    before = body[n - extra:] - period
    after = body[:extra + 1] + period
    return np.vstack([before, body, after])


def subdivide(points: np.ndarray, step: float) -> np.ndarray:
    """A polyline with each edge cut into pieces at most `step` long."""
    out = [points[:1]]
    for p, q in zip(points[:-1], points[1:]):
        k = max(1, int(math.ceil(np.linalg.norm(q - p) / step)))
        s = np.linspace(0.0, 1.0, k + 1)[1:, None]
        out.append(p + s * (q - p))
    return np.vstack(out)


def crossings(yarn: Yarn, axis: int, value: float, lo: float, hi: float,
              copies: np.ndarray) -> list[np.ndarray]:
    """Where `yarn`'s tiled centerline (its periodic copies, also translated by each of
    `copies`) passes coordinate `axis` = `value`, the points whose other in-plane coordinate
    lies in [lo, hi]."""
    other = 1 - axis
    base = yarn.closed()
    found = []
    for k in (-1, 0, 1):
        pts = base + k * yarn.period
        d = pts[:, axis] - value
        for i in np.nonzero((d[:-1] <= 0) != (d[1:] <= 0))[0]:
            s = d[i] / (d[i] - d[i + 1])
            p = pts[i] + s * (pts[i + 1] - pts[i])
            for c in copies:
                q = p + c
                if lo <= q[other] <= hi and not any(np.allclose(q, f) for f in found):
                    found.append(q)
    return found


# ---------------------------------------------------------------------------------------
# Drawing


def points_per_mm(ax) -> float:
    """Points per data unit (mm) of an equal-aspect axes as the figure is laid out now."""
    (x0, _), (x1, _) = ax.transData.transform([(0.0, 0.0), (1.0, 0.0)])
    return abs(x1 - x0) * 72.0 / ax.figure.dpi


def top_view(ax, pf: PatchFile, tiles: int):
    """The tiled top view; returns a function that sets the band widths once laid out."""
    offsets = [i * pf.a + j * pf.b for i in range(tiles) for j in range(tiles)]
    step = min(y.radius for y in pf.yarns) / SEGMENTS_PER_RADIUS
    z, p0, p1, radius, fill, edge = [], [], [], [], [], []  # per piece
    lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
    for y in pf.yarns:
        pts = subdivide(y.closed(), step)
        tiled = np.concatenate([pts + off for off in offsets])  # (tiles^2 n, 3)
        lo = np.minimum(lo, tiled[:, :2].min(axis=0) - y.radius)
        hi = np.maximum(hi, tiled[:, :2].max(axis=0) + y.radius)
        copies = np.stack([pts + off for off in offsets])  # (tiles^2, n, 3)
        a, b = copies[:, :-1].reshape(-1, 3), copies[:, 1:].reshape(-1, 3)
        z.append(0.5 * (a[:, 2] + b[:, 2]))
        p0.append(a[:, :2])
        p1.append(b[:, :2])
        radius.append(np.full(len(a), y.radius))
        fill.append(np.tile(srgb(y.color), (len(a), 1)))
        edge.append(np.tile(outline_color(srgb(y.color)), (len(a), 1)))
    order = np.argsort(np.concatenate(z), kind="stable")  # painter's order: lowest first
    p0, p1 = np.concatenate(p0)[order], np.concatenate(p1)[order]
    d = p1 - p0
    # per piece its outline, then its fill: (2 M, 2 points, 2 coordinates)
    outline = np.stack([p0 - OUTLINE_OVERLAP * d, p1 + OUTLINE_OVERLAP * d], axis=1)
    body = np.stack([p0 - FILL_OVERLAP * d, p1 + FILL_OVERLAP * d], axis=1)
    segments = np.stack([outline, body], axis=1).reshape(-1, 2, 2)
    colors = np.stack([np.concatenate(edge)[order], np.concatenate(fill)[order]],
                      axis=1).reshape(-1, 3)
    radii = np.repeat(np.concatenate(radius)[order], 2)
    is_fill = np.tile([False, True], len(order))
    lines = LineCollection(segments, colors=colors, capstyle="butt", joinstyle="miter",
                           zorder=3, snap=False)
    ax.add_collection(lines)
    # the patch's own cell
    cell = np.array([[0, 0, 0], pf.a, pf.a + pf.b, pf.b])[:, :2]
    ax.add_patch(Polygon(cell, closed=True, fill=False, **CELL_STYLE))
    margin = 0.04 * (hi - lo).max()
    ax.set_xlim(lo[0] - margin, hi[0] + margin)
    ax.set_ylim(lo[1] - margin, hi[1] + margin)
    ax.set_aspect("equal", adjustable="box")
    ax.set_facecolor(BACKGROUND)
    ax.set_xlabel("x (mm), along the weft")
    ax.set_ylabel("y (mm), along the warp")
    ax.set_title(f"top view, {tiles} × {tiles} cells (the patch's cell dashed)", fontsize=10)
    def set_widths(scale: float) -> None:
        width = 2 * radii * scale
        lines.set_linewidths(np.where(is_fill, np.maximum(width - 2 * OUTLINE_PT, 0.3 * width),
                                      width))

    return set_widths


def side_view(ax, legend_ax, pf: PatchFile, role: str):
    """The side view of one role's yarns, its legend in `legend_ax`; returns the width setter
    (or None), the panel's width over its height in data units and the legend's rows."""
    yarns = pf.role(role)
    legend_ax.set_axis_off()
    if not yarns:
        ax.text(0.5, 0.5, f"no {role} yarns", transform=ax.transAxes, ha="center",
                va="center", color="0.4")
        ax.set_axis_off()
        return None, 6.0, 0
    along = 1 if role == "warp" else 0  # y for warp, x for weft
    across = 1 - along
    axis_name = "y" if role == "warp" else "x"
    across_name = "x" if role == "warp" else "y"
    first = yarns[0]
    window = periodic_window(first.closed(), first.period, 1.5 * WRAP)  # the axes clip it
    start = first.centerline[0][along]
    length = first.period[along]
    lo, hi = sorted((start - WRAP * length, start + (1 + WRAP) * length))
    handles = []

    # the other yarns of the role, thin and grey
    for y in yarns[1:]:
        w = periodic_window(y.closed(), y.period, 1.5 * WRAP)
        ax.plot(w[:, along], w[:, 2], **OTHER_CENTERLINE)
    if len(yarns) > 1:
        handles.append(Line2D([], [], **OTHER_CENTERLINE,
                              label=f"other {role} centerlines ({len(yarns) - 1})"))

    # the other role's cross-sections at this yarn's mean position across
    other_role = "weft" if role == "warp" else "warp"
    at = float(first.centerline[:, across].mean())
    copies = np.array([k * first.period for k in (-1, 0, 1)])
    sections, radii = [], []
    for y in pf.role(other_role):
        fill = srgb(y.color)
        for p in crossings(y, across, at, lo - y.radius, hi + y.radius, copies):
            sections.append(Ellipse((p[along], p[2]), 2 * y.radius, 2 * y.half_height,
                                    facecolor=fill, edgecolor=outline_color(fill),
                                    linewidth=OUTLINE_PT))
            radii.append((y.radius, y.half_height))
    for c in sections:
        c.set_zorder(2.5)
        ax.add_patch(c)
    if sections:
        handles.append(Patch(facecolor=sections[0].get_facecolor(),
                             edgecolor=sections[0].get_edgecolor(),
                             label=f"{other_role} cross-sections at {across_name} = "
                                   f"{_mm(at)} mm"))

    # the first yarn: a tube, its centerline and its plies
    fill = srgb(first.color)
    edge = outline_color(fill)
    (outline,) = ax.plot(window[:, along], window[:, 2], color=edge, solid_capstyle="butt",
                         solid_joinstyle="round", zorder=3)
    (tube,) = ax.plot(window[:, along], window[:, 2], color=fill, solid_capstyle="butt",
                      solid_joinstyle="round", zorder=3.1)
    ax.plot(window[:, along], window[:, 2], color="black", linewidth=0.9, zorder=4)
    handles.append(Patch(facecolor=fill, edgecolor=edge,
                         label=f"{first.label} ({_mm(2 * first.radius)} x {_mm(2 * first.half_height)} mm), its "
                               "centerline black"))
    for k, ply in enumerate(first.plies):
        curve = periodic_window(bspline(ply.control), first.period, 1.5 * WRAP)
        color = PLY_COLORS[k % len(PLY_COLORS)]
        ax.plot(curve[:, along], curve[:, 2], color=color, linewidth=0.9, zorder=4.5)
        err = "" if ply.max_error is None else f", fit error ≤ {ply.max_error:.2g} mm"
        handles.append(Line2D([], [], color=color, linewidth=0.9,
                              label=f"ply {k} (radius {_mm(ply.radius)} mm{err})"))
    for x in (start, start + length):
        ax.axvline(x, color="0.35", linewidth=0.7, linestyle=(0, (1, 2)), zorder=1)

    shown = window[(window[:, along] >= lo) & (window[:, along] <= hi), 2]
    zs = [shown.min() - first.half_height, shown.max() + first.half_height]
    for c in sections:
        zs += [c.center[1] - 0.5 * c.height, c.center[1] + 0.5 * c.height]
    zpad = 0.15 * (max(zs) - min(zs))
    ax.set_xlim(lo, hi)
    ax.set_ylim(min(zs) - zpad, max(zs) + zpad)
    ax.set_aspect("equal", adjustable="box")
    ax.set_anchor("S")  # at the bottom of its slot, just above its legend
    ax.set_xlabel(f"{axis_name} (mm)")
    ax.set_ylabel("z (mm)")
    ply_text = f"{len(first.plies)} plies" if len(first.plies) != 1 else "1 ply"
    if first.turns:
        ply_text += f", {first.turns} turns per period"
    ax.set_title(f"{role} yarns, side view ({axis_name}-z): {first.label} over one period "
                 f"({length:.3g} mm, dotted) plus wrap; {ply_text}", fontsize=9.5)
    ncol = 2 if len(handles) > 2 else len(handles)
    legend_ax.legend(handles=handles, loc="upper center", ncol=ncol, fontsize=7.5,
                     frameon=False, borderaxespad=0.0, columnspacing=1.5)
    ax.set_facecolor(BACKGROUND)

    def set_widths(scale: float) -> None:
        width = 2 * first.half_height * scale
        tube.set_linewidth(max(width - 2 * OUTLINE_PT, 0.3 * width))
        outline.set_linewidth(width)
        for c, (a, b) in zip(sections, radii):  # the outline inside the section too
            c.set_width(2 * max(a - 0.5 * OUTLINE_PT / scale, 0.5 * a))
            c.set_height(2 * max(b - 0.5 * OUTLINE_PT / scale, 0.5 * b))

    zlo, zhi = ax.get_ylim()
    return set_widths, (hi - lo) / (zhi - zlo), math.ceil(len(handles) / max(ncol, 1))


def _fmt(value) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (int, str)):
        return str(value)
    return json.dumps(value, separators=(",", ":"))


def _mm(x: float) -> str:
    """A length in mm for a label: 4 significant digits, rounding off noise near 0."""
    return f"{0.0 if abs(x) < 1e-9 else x:.4g}"


def _vec(v: np.ndarray) -> str:
    return "(" + ", ".join(_mm(x) for x in v) + ")"


def title(pf: PatchFile, tiles: int) -> str:
    lines = []
    params = dict(pf.params)
    head = "Woven patch"
    if "pattern" in params:
        head += f" ({_fmt(params.pop('pattern'))})"
        if params.get("name") == pf.params["pattern"]:
            del params["name"]
    head += f" — {os.path.basename(pf.path)}"
    lines.append(head)
    if params:
        text = ", ".join(f"{k} {_fmt(v)}" for k, v in params.items())
        lines += textwrap.wrap("params: " + text, 150)
    counts = ", ".join(f"{len(pf.role(r))} {r}" for r in ROLES if pf.role(r))
    size_a, size_b = np.linalg.norm(pf.a), np.linalg.norm(pf.b)
    lines.append(f"lattice a = {_vec(pf.a)}, b = {_vec(pf.b)} mm: a {size_a:.4g} × "
                 f"{size_b:.4g} mm cell; {counts} yarns")
    r = pf.relaxation
    if r:
        parts = []
        if "energy" in r:
            e = f"energy {_fmt(r['energy'])}"
            if "initial_energy" in r:
                e = f"energy {_fmt(r['initial_energy'])} → {_fmt(r['energy'])}"
            parts.append(e)
        for key, name in (("residual", "residual"), ("iterations", "iterations")):
            if key in r:
                parts.append(f"{name} {_fmt(r[key])}")
        if "converged" in r:
            parts.append("converged" if r["converged"] is True else "NOT converged")
        lines.append("relaxation: " + ", ".join(parts))
    return "\n".join(lines)


def plot_views(pf: PatchFile, tiles: int):
    fig = plt.figure(figsize=(FIG_WIDTH, 8.0), layout="constrained")
    outer = fig.add_gridspec(1, 2, width_ratios=(TOP_WIDTH_RATIO, SIDE_WIDTH_RATIO))
    right = outer[0, 1].subgridspec(4, 1)
    ax_top = fig.add_subplot(outer[0, 0])
    setters = [(ax_top, top_view(ax_top, pf, tiles))]
    heights = []
    side_width = FIG_WIDTH * SIDE_WIDTH_RATIO / (TOP_WIDTH_RATIO + SIDE_WIDTH_RATIO) - 0.9
    for row, role in enumerate(ROLES):
        ax, legend_ax = fig.add_subplot(right[2 * row]), fig.add_subplot(right[2 * row + 1])
        setter, aspect, legend_rows = side_view(ax, legend_ax, pf, role)
        if setter is not None:
            setters.append((ax, setter))
        # inches: the panel with its title and axis labels, then its legend
        heights += [side_width / aspect + 0.85, 0.19 * legend_rows + 0.1]
    title_text = title(pf, tiles)
    fig.suptitle(title_text, fontsize=10.5)
    top_height = FIG_WIDTH * TOP_WIDTH_RATIO / (TOP_WIDTH_RATIO + SIDE_WIDTH_RATIO) + 0.1
    # side panels no taller than their share of the top view's height (they narrow instead)
    panel_cap = max(1.5, (top_height - heights[1] - heights[3]) / 2)
    heights[0], heights[2] = min(heights[0], panel_cap), min(heights[2], panel_cap)
    spare = max(0.0, top_height - sum(heights))  # below the legends, which hang from the top
    heights[1] += spare / 2
    heights[3] += spare / 2
    height = sum(heights) + 0.2 * (title_text.count("\n") + 1) + 0.3
    right.set_height_ratios(heights)
    fig.set_size_inches(FIG_WIDTH, height)
    # The bands' widths are in points: lay the figure out, then fix it and scale them.
    fig.draw_without_rendering()
    fig.set_layout_engine("none")
    for ax, setter in setters:
        setter(points_per_mm(ax))
    return fig


# ---------------------------------------------------------------------------------------
# The command line


def parse_args(argv: list[str]):
    parser = Parser(description="Plot a loom.patch/1 woven patch (from `loom weave`) as a PNG: "
                                "a tiled top view and side views of the warp and the weft "
                                "yarns with the first yarn's plies.")
    parser.add_argument("kind", choices=("views",), metavar="KIND",
                        help="views (the only kind: top view tiled N x N, warp and weft side "
                             "views)")
    parser.add_argument("out", metavar="OUT.png", help="the PNG to write")
    parser.add_argument("input", metavar="PATCH.json", help="a loom.patch/1 file")
    parser.add_argument("--tiles", type=int, default=2, metavar="N",
                        help=f"cells per side of the top view (1 to {MAX_TILES}, default 2)")
    args = parser.parse_args(argv)
    if not 1 <= args.tiles <= MAX_TILES:
        parser.error(f"--tiles must be from 1 to {MAX_TILES}, got {args.tiles}")
    return args


def write_output(args) -> None:
    if os.path.realpath(args.out) == os.path.realpath(args.input):
        raise PlotError(f"the output {args.out} is the input file")
    fig = plot_views(load(args.input), args.tiles)
    save_png(fig, args.out, DPI)
    plt.close(fig)


def main(argv: list[str]) -> int:
    return run(write_output, parse_args(argv))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
