#!/usr/bin/env python3
"""Plot `loom sim3d` results (schema loom.sim3d/1) as PNG figures.

    python3 scripts/plot/sim3d.py KIND OUT.png IN.json [IN2.json ...] [options]
    python3 scripts/plot/sim3d.py fit OUT.png FIT.json [options]

KIND is one of
  fig10  the scattered intensity over outgoing azimuth phi (x) and outgoing longitudinal
        angle theta_o (y) as a heat map, one panel per result with its own colour bar, the
        specular cone theta_o = -theta_i dashed (Fig. 10 of the Xia et al. supplement,
        "Scattering intensity plot with roughness value 0.1"; `loom sim3d --plot OUT.png`
        calls `fig10 OUT.png IN.json`);
  marginals  per result, two line plots: the azimuthal distribution (summed over theta_o,
        in the units of a loom.sim2d/1 curve, to set beside sim2d's) and the longitudinal
        distribution (summed over phi), the cone dashed in the second;
  fit  a `loom fit` result (loom.fit/1) whose target is a loom.sim3d/1 file (`loom fit --plot`
        calls `fit OUT.png FIT.json` for one): a row per fitted angle, titled with the fit's
        relative L2 and its fitted alpha_0..2, of four panels: the simulated heat map, the
        model's on the same colour scale, then the phi distributions (summed over theta_o)
        and the theta_o distributions (summed over phi) of simulation (black) and model
        (blue), the cone dashed in the last.

Options: --sigma-a X, --theta-i X, --radius R (show only the results, or fitted angles, with
this sigma_a, theta_i or fiber radius; default: every one), --log (the default) or --linear
intensity scale. A log scale runs from LOG_RANGE (1e-4) x the panel's largest value (fit: the
larger of a row's two heat maps') to it; lower values, zeros included, take the colour at its
floor.

Panels are ordered by cross-section (the single circle or a given section, then the fiber
radii), sigma_a and theta_i. When every (cross-section, sigma_a) holds the same two to four
theta_i, fig10 lays them out as a grid, a row per (cross-section, sigma_a) and a column per
theta_i; else it fills rows of four.

The `results` arrays of all input files are merged (they must share their bins, theta bins
and roughness); a result is identified by (fiber_radius, sigma_a, theta_i_deg), with
fiber_radius null for the single circle or a given cross-section (the file's params.fibers
says which: "single", or the circles file's path).

Schema loom.sim3d/1 is loom.sim2d/1 (see sim2d.py) plus "theta_bins" (M), "theta_edges_deg"
(M + 1 edges over [-90, 90]) and "phi_edges_deg" (N + 1 edges over [-180, 180], N = bins),
with params.roughness (the GGX alpha of the fiber surfaces); each result's "intensity" is M
rows (theta_o bins, from -90 up) of N values (phi bins): energy per radian of phi and per
radian of theta_o per incident ray. phi = 0 is straight through (forward), phi = +-180 deg
straight back (docs/design.md); theta_o is the outgoing direction's angle from the plane
normal to the fibers, and light reflected on the specular cone leaves at theta_o = -theta_i.
Summed over theta_o times the bin width (pi / M) a result is the sim2d azimuthal
distribution; summed over phi times 2 pi / N, energy per radian of theta_o per incident ray.

A loom.fit/1 file (schema: see fit.py; thread model) names its target, found relative to the
current directory and then to the fit file's directory; each fitted angle is matched to the
target's result of the same (fiber_radius, sigma_a, theta_i_deg), within 1e-9. For a sim3d
target an angle's "curve" is laid out as a result's "intensity" (M rows of N values, the same
units); a fit whose curves are flat (to a loom.sim2d/1 target) is plotted with
`scripts/plot/fit.py curves`.

Needs Debian 12's python3-matplotlib and python3-numpy. Bad input (a loom.sim2d/1 file
included), no matching result or an unwritable output gives one line `plot: error: ...` on
stderr and exit code 2; so do, for fit, a fit to a sim2d target, a target not found, an angle
without its simulated result and a curve whose shape is not the target's.
"""

import json
import math
import os
import sys
from dataclasses import dataclass, replace
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))  # plot_common lives beside it
# plot_common first: it exits with a `plot: error: ...` line when matplotlib or numpy is missing
import plot_common  # noqa: E402
from plot_common import (SIGMA_A, SIM2D_SCHEMA, THETA_I, X_LABEL, PlotError,  # noqa: E402
                         draw, finite_curve, finite_number, need_fields, new_parser,
                         phi_grid, radius_value, read_json, run, same, save_png,
                         unique_sorted)

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402
from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullFormatter  # noqa: E402
import numpy as np  # noqa: E402

import fit as fit_files  # noqa: E402  (fit.py beside it: reading loom.fit/1 files)

SCHEMA = "loom.sim3d/1"
THETA_O = r"$\theta_\mathrm{o}$"
THETA_LABEL = f"outgoing longitudinal angle {THETA_O} (deg)"
COLORMAP = "inferno"
CONE_COLOR = "#4fc3f7"  # the specular cone on a heat map: light blue, seen on dark and bright
CONE_STYLE = {"color": CONE_COLOR, "linewidth": 1.2, "linestyle": (0, (4, 3))}
MARGINAL_CONE_STYLE = {"color": "tab:blue", "linewidth": 1.0, "linestyle": (0, (4, 3))}
CURVE_STYLE = {"color": "black", "linewidth": 1.3}
PANELS_PER_ROW = 4  # fig10
PAIRS_PER_ROW = 2  # marginals: results side by side, two plots each
LOG_RANGE = 1e-4  # log scales show at most [LOG_RANGE * max, max] (line plots: 1.4 x max)
EDGE_TOLERANCE = 1e-6  # deg: the first and last edges must be the schema's to this
DPI = 150
# the fit kind: a row of four panels per fitted angle
ALPHAS = ("alpha_0", "alpha_1", "alpha_2")  # the thread model's longitudinal roughnesses
FIT_WIDTH, FIT_ROW_HEIGHT = 17.0, 3.5  # inches
FIT_WIDTH_RATIOS = (1.15, 1.15, 1.1, 0.85)  # the two heat maps, then the φ and θ_o plots
FIT_SIM_STYLE = {"color": "black", "linewidth": 1.3, "zorder": 2}
FIT_MODEL_STYLE = {"color": "tab:blue", "linewidth": 1.3, "zorder": 3}
FIT_CONE_STYLE = {"color": "0.45", "linewidth": 1.0, "linestyle": (0, (4, 3)), "zorder": 1}
FIT_MODEL_CLIP = 2.0  # line plots show a model curve up to this x the simulation's peak


@dataclass(frozen=True)
class Result:
    """One simulated distribution: a fiber radius (None = single circle or given section), σa
    and θ_i; `intensity` is [θ_o bin][φ bin]; `fibers` is its file's params.fibers ("single",
    "random", a circles file's path or None when absent)."""

    fiber_radius: float | None
    sigma_a: float
    theta_i_deg: float
    intensity: np.ndarray
    source: str
    fibers: str | None = None

    def azimuthal(self, ds: "Dataset") -> np.ndarray:
        """Energy per radian of φ per incident ray (a sim2d curve): summed over θ_o."""
        return np.radians(np.diff(ds.theta_edges)) @ self.intensity

    def longitudinal(self, ds: "Dataset") -> np.ndarray:
        """Energy per radian of θ_o per incident ray: summed over φ."""
        return self.intensity @ np.radians(np.diff(ds.phi_edges))


@dataclass(frozen=True)
class Dataset:
    """The merged results of all input files, with their bin edges in degrees (θ_o: M + 1,
    φ: N + 1) and the fibers' roughness."""

    theta_edges: np.ndarray
    phi_edges: np.ndarray
    roughness: float
    results: list[Result]
    complete: bool
    thread_radii: frozenset[float]


# ---------------------------------------------------------------------------------------
# Reading


def read_sim3d(path: str) -> dict:
    """The JSON object of a loom.sim3d/1 file; a loom.sim2d/1 file gets an error of its own."""
    try:
        return read_json(path, SCHEMA)
    except PlotError as e:
        error = e
    try:
        read_json(path, SIM2D_SCHEMA)
    except PlotError:
        raise error from None
    raise PlotError(f"{path} is a 2D file ({SIM2D_SCHEMA}, from `loom sim2d`), not a {SCHEMA} "
                    "file from `loom sim3d`; plot it with scripts/plot/sim2d.py")


def _count(value, what: str, least: int, where: str) -> int:
    """`value` as an integer >= `least`, or a PlotError."""
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise PlotError(f"{what} must be an integer >= {least}, got {json.dumps(value)} "
                        f"({where})")
    return value


def _edges(value, what: str, bins: int, low: float, high: float, where: str) -> np.ndarray:
    """Bin edges: `bins` + 1 finite, increasing numbers from `low` to `high` (deg)."""
    edges = finite_curve(value, what, where, bins + 1)
    if not np.all(np.diff(edges) > 0):
        raise PlotError(f"{what} must increase ({where})")
    if abs(edges[0] - low) > EDGE_TOLERANCE or abs(edges[-1] - high) > EDGE_TOLERANCE:
        raise PlotError(f"{what} must run from {low:g} to {high:g} deg, got {edges[0]:g} to "
                        f"{edges[-1]:g} ({where})")
    return edges


def _intensity(value, rows: int, bins: int, where: str) -> np.ndarray:
    """A result's intensity: `rows` lists (θ_o bins) of `bins` finite numbers (φ bins)."""
    if not isinstance(value, list) or len(value) != rows:
        got = f"{len(value)}" if isinstance(value, list) else type(value).__name__
        raise PlotError(f"intensity must be a list of {rows} rows (theta_bins), one per theta_o "
                        f"bin, got {got} ({where})")
    return np.array([finite_curve(row, f"intensity[{j}]", where, bins)
                     for j, row in enumerate(value)])


def _parse_result(obj, rows: int, bins: int, where: str, fibers: str | None) -> Result:
    """One element of a file's `results` array."""
    need_fields(obj, "a result", ("fiber_radius", "sigma_a", "theta_i_deg", "intensity"), where)
    return Result(fiber_radius=radius_value(obj["fiber_radius"], where),
                  sigma_a=finite_number(obj["sigma_a"], "sigma_a", where),
                  theta_i_deg=finite_number(obj["theta_i_deg"], "theta_i_deg", where),
                  intensity=_intensity(obj["intensity"], rows, bins, where),
                  source=where,
                  fibers=fibers)


@dataclass(frozen=True)
class _File:
    theta_edges: np.ndarray
    phi_edges: np.ndarray
    roughness: float
    results: list[Result]
    complete: bool
    thread_radius: float | None


def _read_file(path: str) -> _File:
    """One loom.sim3d/1 file."""
    doc = read_sim3d(path)
    need_fields(doc, "the file", ("bins", "theta_bins", "theta_edges_deg", "phi_edges_deg",
                                  "params", "results"), path)
    bins = _count(doc["bins"], "bins", 2, path)
    rows = _count(doc["theta_bins"], "theta_bins", 1, path)
    theta_edges = _edges(doc["theta_edges_deg"], "theta_edges_deg", rows, -90, 90, path)
    phi_edges = _edges(doc["phi_edges_deg"], "phi_edges_deg", bins, -180, 180, path)
    params = doc["params"]
    need_fields(params, "params", ("roughness",), f"{path}, params")
    roughness = finite_number(params["roughness"], "params.roughness", path)
    if "theta_bins" in params and params["theta_bins"] != rows:
        raise PlotError(f"params.theta_bins is {json.dumps(params['theta_bins'])} but "
                        f"theta_bins is {rows} ({path})")
    fibers = params.get("fibers")
    if fibers is not None and not isinstance(fibers, str):
        raise PlotError(f"params.fibers must be a string, got {json.dumps(fibers)} ({path})")
    thread_radius = params.get("thread_radius")
    if thread_radius is not None:
        thread_radius = finite_number(thread_radius, "params.thread_radius", path)
    if not isinstance(doc["results"], list):
        raise PlotError(f"'results' must be an array ({path})")
    results = [_parse_result(obj, rows, bins, f"{path}, results[{i}]", fibers)
               for i, obj in enumerate(doc["results"])]
    return _File(theta_edges, phi_edges, roughness, results,
                 doc.get("complete", True) is not False, thread_radius)


def load(paths: list[str]) -> Dataset:
    """Reads and merges the files, which must agree on their bins and roughness; a result
    present twice is an error."""
    first: _File | None = None
    results: list[Result] = []
    complete = True
    thread_radii = set()
    for path in paths:
        f = _read_file(path)
        if first is None:
            first = f
        elif (len(f.phi_edges) != len(first.phi_edges)
              or not np.allclose(f.phi_edges, first.phi_edges)):
            raise PlotError(f"{path} has {len(f.phi_edges) - 1} phi bins, {paths[0]} "
                            f"{len(first.phi_edges) - 1} (or their edges differ)")
        elif (len(f.theta_edges) != len(first.theta_edges)
              or not np.allclose(f.theta_edges, first.theta_edges)):
            raise PlotError(f"{path} has {len(f.theta_edges) - 1} theta bins, {paths[0]} "
                            f"{len(first.theta_edges) - 1} (or their edges differ)")
        elif not same(f.roughness, first.roughness):
            raise PlotError(f"{path} has roughness {f.roughness:g}, {paths[0]} "
                            f"{first.roughness:g}; plot them separately")
        complete &= f.complete
        if f.thread_radius is not None:
            thread_radii.add(f.thread_radius)
        for r in f.results:
            for other in results:
                if (same(other.fiber_radius, r.fiber_radius) and same(other.sigma_a, r.sigma_a)
                        and same(other.theta_i_deg, r.theta_i_deg)):
                    raise PlotError(f"{describe(r)} appears twice ({other.source} and "
                                    f"{r.source})")
            results.append(r)
    return Dataset(theta_edges=first.theta_edges, phi_edges=first.phi_edges,
                   roughness=first.roughness, results=results, complete=complete,
                   thread_radii=frozenset(thread_radii))


# ---------------------------------------------------------------------------------------
# Selecting


def describe(r: Result) -> str:
    """A result's key, as error messages name it."""
    what = "single circle" if r.fiber_radius is None else f"fiber_radius = {r.fiber_radius:g}"
    return f"{what}, sigma_a = {r.sigma_a:g}, theta_i = {r.theta_i_deg:g}"


def section_key(r: Result) -> tuple:
    """Orders and groups the cross-sections: the single circle or a given section (by file),
    then the fiber radii."""
    if r.fiber_radius is None:
        return (0, 0.0, r.fibers or "")
    return (1, r.fiber_radius, "")


def same_section(a: Result, b: Result) -> bool:
    ka, kb = section_key(a), section_key(b)
    return ka[0] == kb[0] and ka[2] == kb[2] and same(ka[1], kb[1])


def select(ds: Dataset, args) -> list[Result]:
    """The results --radius, --sigma-a and --theta-i let through, sorted by cross-section,
    σa and θ_i."""
    results = ds.results
    if not results:
        raise PlotError("no results in the input files")
    asked: list[str] = []
    for value, field, name in ((args.radius, "fiber_radius", "fiber_radius"),
                               (args.sigma_a, "sigma_a", "sigma_a"),
                               (args.theta_i, "theta_i_deg", "theta_i")):
        if value is None:
            continue
        kept = [r for r in results if same(getattr(r, field), value)]
        if not kept:
            there = unique_sorted(getattr(r, field) for r in results)
            listed = ", ".join("single circle" if v is None else f"{v:g}" for v in there)
            which = f"those with {', '.join(asked)} have" if asked else "they hold"
            raise PlotError(f"no result with {', '.join(asked + [f'{name} = {value:g}'])} in "
                            f"the input files ({which} {name}: {listed})")
        asked.append(f"{name} = {value:g}")
        results = kept
    return sorted(results, key=lambda r: (section_key(r), r.sigma_a, r.theta_i_deg))


def layout(results: list[Result]) -> tuple[int, int, list[tuple[int, int]]]:
    """(rows, columns, (row, column) of each result) for fig10: a grid by θ_i when every
    (cross-section, σa) holds the same two to four θ_i, else rows of PANELS_PER_ROW."""
    groups: list[list[Result]] = []
    for r in results:
        if groups and same_section(groups[-1][0], r) and same(groups[-1][0].sigma_a, r.sigma_a):
            groups[-1].append(r)
        else:
            groups.append([r])
    thetas = unique_sorted(r.theta_i_deg for r in results)
    if 2 <= len(thetas) <= PANELS_PER_ROW and all(len(g) == len(thetas) for g in groups):
        return len(groups), len(thetas), [(i, j) for i, g in enumerate(groups)
                                          for j in range(len(g))]
    ncols = min(PANELS_PER_ROW, len(results))
    return math.ceil(len(results) / ncols), ncols, [divmod(k, ncols)
                                                   for k in range(len(results))]


# ---------------------------------------------------------------------------------------
# Drawing


def section_text(r: Result) -> str:
    if r.fiber_radius is not None:
        return f"r = {r.fiber_radius:g}"
    if r.fibers in (None, "single", "random"):
        return "single circle"
    return f"given section {Path(r.fibers).name}"


def panel_title(r: Result) -> str:
    """'r = 1, σa = 0.05, θi = 30°'."""
    return f"{section_text(r)}, {SIGMA_A} = {r.sigma_a:g}, {THETA_I} = {r.theta_i_deg:g}°"


def figure_title(ds: Dataset, results: list[Result], what: str, narrow: bool) -> str:
    """'<what> with roughness 0.1 (multiple fibers, thread R = 10)', on two lines if
    `narrow`, marked 'partial run' when some input came from an interrupted run."""
    kinds = []
    if any(r.fiber_radius is None and section_text(r) == "single circle" for r in results):
        kinds.append("single circle")
    if any(r.fiber_radius is None and section_text(r) != "single circle" for r in results):
        kinds.append("given cross-section")
    if any(r.fiber_radius is not None for r in results):
        kinds.append("multiple fibers")
    parts = [" vs ".join(kinds)]
    if len(ds.thread_radii) == 1:
        parts.append(f"thread R = {next(iter(ds.thread_radii)):g}")
    if not ds.complete:
        parts.append("partial run")
    return (f"{what} with roughness {ds.roughness:g}" + ("\n" if narrow else " ")
            + f"({', '.join(parts)})")


def theta_axis(axis, major: float = 30, minor: float = 10) -> None:
    """A θ_o axis (matplotlib's x or y axis object) from -90 to 90 deg."""
    axis.set_ticks(np.arange(-90, 91, major))
    axis.set_ticks(np.arange(-90, 91, minor), minor=True)


def map_norm(peak: float, log: bool) -> tuple:
    """(norm, floor, colour-bar extend) of heat maps whose largest value is `peak` > 0: a log
    scale over [LOG_RANGE * peak, peak] (lower values take its floor) or a linear one from 0."""
    if log:
        return LogNorm(LOG_RANGE * peak, peak), LOG_RANGE * peak, "min"
    return Normalize(0, peak), None, "neither"


def heat_map(ax, ds: Dataset, intensity: np.ndarray, norm, floor: float | None):
    """The pcolormesh of one [θ_o][φ] intensity (values below `floor` shown at it)."""
    values = intensity if floor is None else np.maximum(intensity, floor)
    return ax.pcolormesh(ds.phi_edges, ds.theta_edges, values, cmap=COLORMAP, norm=norm,
                         shading="flat", rasterized=True)


def no_energy(ax) -> None:
    """A black panel saying that nothing was scattered (everything absorbed, say)."""
    ax.set_facecolor("black")
    ax.text(0.5, 0.75, "no scattered energy", transform=ax.transAxes, ha="center",
            va="center", color="white", fontsize=9)


def draw_map(fig, ax, ds: Dataset, r: Result, log: bool, colorbar_label: str | None) -> None:
    """One heat map with its colour bar and the specular cone."""
    peak = float(r.intensity.max())
    if peak <= 0:  # everything absorbed, say: a black panel and no colour bar
        no_energy(ax)
    else:
        norm, floor, extend = map_norm(peak, log)
        mesh = heat_map(ax, ds, r.intensity, norm, floor)
        bar = fig.colorbar(mesh, ax=ax, extend=extend, pad=0.02, fraction=0.06, aspect=15)
        bar.ax.tick_params(labelsize=7)
        if colorbar_label:
            bar.set_label(colorbar_label, fontsize=7.5)
    map_axes(ax, r.theta_i_deg)
    ax.set_title(panel_title(r), fontsize=9.5)


def map_axes(ax, theta_i_deg: float) -> None:
    """A heat map's specular cone θ_o = -θ_i (dashed, labelled) and its φ and θ_o axes."""
    cone = -theta_i_deg
    ax.axhline(cone, **CONE_STYLE)
    above = cone < 70  # the label on the side of the line with room for it
    ax.text(172, cone + (4 if above else -4), f"{THETA_O} = −{THETA_I}", color=CONE_COLOR,
            fontsize=7.5, ha="right", va="bottom" if above else "top",
            bbox={"facecolor": "black", "alpha": 0.6, "edgecolor": "none",
                  "boxstyle": "round,pad=0.2"})
    ax.set_xlim(-180, 180)
    ax.set_ylim(-90, 90)
    ax.set_xticks(np.arange(-180, 181, 90))
    ax.set_xticks(np.arange(-180, 181, 30), minor=True)
    theta_axis(ax.yaxis)
    ax.tick_params(labelsize=8)


def plot_fig10(ds: Dataset, args):
    """A heat map of intensity over (φ, θ_o) per result."""
    results = select(ds, args)
    nrows, ncols, cells = layout(results)
    width, panel_height = (8.0, 4.6) if len(results) == 1 else (4.3 * ncols + 0.4, 2.75)
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, panel_height * nrows + 0.9),
                             sharex=True, sharey=True, squeeze=False, layout="constrained")
    used = set(cells)
    label = "intensity (per rad φ,\nper rad θo, per ray)"
    for r, (i, j) in zip(results, cells):
        last_column = j == ncols - 1 or (i, j + 1) not in used
        draw_map(fig, axes[i, j], ds, r, args.log, label if last_column else None)
    for i in range(nrows):
        for j in range(ncols):
            ax = axes[i, j]
            if (i, j) not in used:
                ax.set_visible(False)
                continue
            if j == 0 or (i, j - 1) not in used:
                ax.set_ylabel(THETA_LABEL if len(results) == 1 else f"{THETA_O} (deg)",
                              fontsize=9)
                ax.yaxis.set_tick_params(labelleft=True)
            if (i + 1, j) not in used:  # nothing below it: label its x axis
                ax.set_xlabel(X_LABEL, fontsize=9)
                ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(figure_title(ds, results, "Scattering intensity", ncols < 3), fontsize=13)
    return fig


def curve_limits(ax, y: np.ndarray, log: bool) -> None:
    """y limits for a line plot: from 0 on a linear axis; on a log axis down to half the
    curve's smallest positive value, but at least LOG_RANGE x its peak."""
    peak = float(y.max())
    if peak <= 0:
        ax.set_ylim(0, 1)
        ax.text(0.5, 0.5, "no scattered energy", transform=ax.transAxes, ha="center",
                va="center", color="0.4", fontsize=9)
        return
    if not log:
        ax.set_ylim(0, 1.05 * peak)
        return
    ax.set_yscale("log")
    low = 0.5 * float(y[y > 0].min())
    ax.set_ylim(max(low, LOG_RANGE * peak), 1.4 * peak)
    label_log_axis(ax)


def label_log_axis(ax) -> None:
    """Plain numbers on a log y axis: the decades, and when it spans under two decades (an
    azimuthal distribution often does) the 1s, 2s and 5s between them, or finer steps when
    those give fewer than three labels."""
    low, high = ax.get_ylim()
    ticks = None
    if math.log10(high / low) < 2:
        decades = range(math.floor(math.log10(low)) - 1, math.ceil(math.log10(high)) + 1)
        for mantissas in ((1, 2, 5), (1, 1.5, 2, 3, 4, 5, 6, 8)):
            ticks = [m * 10.0 ** k for k in decades for m in mantissas
                     if low <= m * 10.0 ** k <= high]
            if len(ticks) >= 3:
                break
    ax.yaxis.set_major_locator(FixedLocator(ticks) if ticks else LogLocator(base=10))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_locator(LogLocator(base=10, subs=np.arange(2, 10)))
    ax.yaxis.set_minor_formatter(NullFormatter())


def plot_marginals(ds: Dataset, args):
    """Per result, its azimuthal distribution (a sim2d curve) and its θ_o distribution."""
    results = select(ds, args)
    pairs = min(PAIRS_PER_ROW, len(results))
    nrows = math.ceil(len(results) / pairs)
    fig = plt.figure(figsize=(7.2 * pairs, 2.9 * nrows + 0.7), layout="constrained")
    subfigs = np.atleast_2d(fig.subfigures(nrows, pairs, squeeze=False))
    phi = 0.5 * (ds.phi_edges[:-1] + ds.phi_edges[1:])
    theta = 0.5 * (ds.theta_edges[:-1] + ds.theta_edges[1:])
    for k, sub in enumerate(subfigs.flat):
        if k >= len(results):
            continue
        r = results[k]
        if len(results) > 1:  # a frame tells the pairs apart
            sub.patch.set_edgecolor("0.8")
            sub.patch.set_linewidth(1.0)
        ax_phi, ax_theta = sub.subplots(1, 2, gridspec_kw={"width_ratios": (1.6, 1)})
        sub.suptitle(panel_title(r), fontsize=10.5)
        azimuthal, longitudinal = r.azimuthal(ds), r.longitudinal(ds)
        for ax, x, y in ((ax_phi, phi, azimuthal), (ax_theta, theta, longitudinal)):
            draw(ax, x, y, args.log, **CURVE_STYLE)
            curve_limits(ax, y, args.log)
            ax.tick_params(labelsize=8)
        phi_grid(ax_phi, 90, 30)
        ax_phi.set_xlabel(X_LABEL, fontsize=9)
        ax_phi.set_ylabel("intensity (per rad φ per ray)", fontsize=9)
        scattered = float(azimuthal @ np.radians(np.diff(ds.phi_edges)))
        ax_phi.text(0.02, 0.97, f"scattered {scattered:.4g}", transform=ax_phi.transAxes,
                    ha="left", va="top", fontsize=8,
                    bbox={"facecolor": "white", "edgecolor": "0.8", "alpha": 0.85,
                          "boxstyle": "round,pad=0.25"})
        ax_theta.set_xlim(-90, 90)
        theta_axis(ax_theta.xaxis)
        ax_theta.axvline(-r.theta_i_deg, **MARGINAL_CONE_STYLE,
                         label=f"cone {THETA_O} = −{THETA_I}")
        ax_theta.grid(True, which="major", color="0.9", linewidth=0.6)
        ax_theta.set_axisbelow(True)
        ax_theta.set_xlabel(f"{THETA_O} (deg)", fontsize=9)
        ax_theta.set_ylabel(f"intensity (per rad {THETA_O} per ray)", fontsize=9)
        ax_theta.legend(loc="upper right", fontsize=7, frameon=False, handlelength=1.8)
    fig.suptitle(figure_title(ds, results, "Azimuthal and longitudinal distributions",
                              pairs < 2), fontsize=13)
    return fig


# ---------------------------------------------------------------------------------------
# The fit kind: a `loom fit` result against its sim3d target


@dataclass(frozen=True)
class FitRow:
    """One fitted angle: the simulated result it was fitted to, the model's intensity
    ([θ_o bin][φ bin], as a result's) and its fit's error, convergence and parameters."""

    sim: Result
    model: np.ndarray
    relative_l2: float
    converged: bool
    parameters: dict[str, float]


@dataclass(frozen=True)
class FitPlot:
    """A loom.fit/1 file's fitted angles, with its target's Dataset (`complete` false when
    the fit or the simulation was a partial run)."""

    ds: Dataset
    rows: list[FitRow]
    model: str
    mode: str
    target: str  # the sim3d file's path, as found


def load_fit(path: str) -> FitPlot:
    """A loom.fit/1 file of fits to a loom.sim3d/1 target, every angle matched to its result
    there by (fiber_radius, sigma_a, theta_i) within fit.py's tolerance (1e-9)."""
    fs = fit_files.load([path], with_targets=False)  # the fits, their 2D curves as arrays
    _, model, mode = fs.files[0]
    if not fs.fits:
        raise PlotError(f"no fits in {path}")
    if any(a.curve.ndim != 2 for f in fs.fits for a in f.angles):
        raise PlotError(f"{path} holds fits to a {SIM2D_SCHEMA} target (curves over phi "
                        f"only); plot them with `scripts/plot/fit.py curves OUT.png {path}`")
    target = fit_files.resolve_target(fs.fits[0].target, path)
    ds = load([target])
    shape = (len(ds.theta_edges) - 1, len(ds.phi_edges) - 1)
    rows = []
    for f in fs.fits:
        missing = [name for name in ALPHAS if name not in f.parameters]
        if missing:
            raise PlotError(f"the {f.model} {f.mode} fit lacks parameter"
                            f"{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
                            f"({f.source})")
        for a in f.angles:
            key = plot_common.describe(f.fiber_radius, f.sigma_a, a.theta_i_deg)
            found = [r for r in ds.results if fit_files.same(r.fiber_radius, f.fiber_radius)
                     and fit_files.same(r.sigma_a, f.sigma_a)
                     and fit_files.same(r.theta_i_deg, a.theta_i_deg)]
            if not found:
                raise PlotError(f"no simulated result for {key} in {target} (the target of "
                                f"{path})")
            if a.curve.shape != shape:
                raise PlotError(f"the curve of {key} has {a.curve.shape[0]} x "
                                f"{a.curve.shape[1]} bins (theta_o x phi), its target in "
                                f"{target} {shape[0]} x {shape[1]} ({f.source})")
            rows.append(FitRow(found[0], a.curve, a.relative_l2, f.converged, f.parameters))
    return FitPlot(replace(ds, complete=ds.complete and fs.complete), rows, model, mode, target)


def fit_row_title(row: FitRow) -> str:
    """'r = 1, σa = 0.05, θi = 30°: relative L2 0.204; α0 = 0.382, α1 = 0.168, α2 = 0.24'."""
    alphas = ", ".join(f"$\\alpha_{p}$ = {row.parameters[name]:.3g}"
                       for p, name in enumerate(ALPHAS))
    return (f"{panel_title(row.sim)}:   relative L2 {row.relative_l2:.3g}"
            + ("" if row.converged else " (not converged)") + f";   fitted {alphas}")


def plot_fit(args):
    """A row per fitted angle: the simulated and the model heat maps on one colour scale,
    then the φ and θ_o distributions of both."""
    fp = load_fit(args.inputs[0])
    if os.path.realpath(args.out) == os.path.realpath(fp.target):
        raise PlotError(f"the output {args.out} is the fit's target")
    ds = fp.ds
    by_id = {id(row.sim): row for row in fp.rows}
    rows = [by_id[id(r)] for r in select(replace(ds, results=[row.sim for row in fp.rows]),
                                         args)]
    fig = plt.figure(figsize=(FIT_WIDTH, FIT_ROW_HEIGHT * len(rows) + 0.75),
                     layout="constrained")
    subfigs = fig.subfigures(len(rows), 1, squeeze=False)[:, 0]
    phi = 0.5 * (ds.phi_edges[:-1] + ds.phi_edges[1:])
    theta = 0.5 * (ds.theta_edges[:-1] + ds.theta_edges[1:])
    d_theta, d_phi = np.radians(np.diff(ds.theta_edges)), np.radians(np.diff(ds.phi_edges))
    model_name = f"{fp.model} model"
    for sub, row in zip(subfigs, rows):
        r = row.sim
        if len(rows) > 1:  # a frame tells the rows apart
            sub.patch.set_edgecolor("0.8")
            sub.patch.set_linewidth(1.0)
        ax_sim, ax_model, ax_phi, ax_theta = sub.subplots(
            1, 4, gridspec_kw={"width_ratios": FIT_WIDTH_RATIOS})
        sub.suptitle(fit_row_title(row), fontsize=10.5)

        # (1), (2): the heat maps, on the scale of the larger of the two peaks
        peak = max(float(r.intensity.max()), float(row.model.max()))
        for ax, intensity, title in ((ax_sim, r.intensity, "simulation"),
                                     (ax_model, row.model, model_name)):
            if peak > 0:
                norm, floor, extend = map_norm(peak, args.log)
                mesh = heat_map(ax, ds, intensity, norm, floor)
            else:
                no_energy(ax)
            map_axes(ax, r.theta_i_deg)
            ax.set_title(title, fontsize=9.5)
            ax.set_xlabel(X_LABEL, fontsize=9)
        if peak > 0:
            bar = sub.colorbar(mesh, ax=[ax_sim, ax_model], extend=extend, pad=0.01,
                               fraction=0.05, aspect=18)
            bar.ax.tick_params(labelsize=7)
            bar.set_label("intensity (per rad φ,\nper rad θo, per ray)", fontsize=7.5)
        ax_sim.set_ylabel(f"{THETA_O} (deg)", fontsize=9)
        ax_model.tick_params(labelleft=False)

        # (3), (4): the marginals, the simulation in black and the model in blue
        for ax, x, sim, model, width in (
                (ax_phi, phi, d_theta @ r.intensity, d_theta @ row.model, d_phi),
                (ax_theta, theta, r.intensity @ d_phi, row.model @ d_phi, d_theta)):
            draw(ax, x, sim, args.log, **FIT_SIM_STYLE,
                 label=f"simulation (total {float(sim @ width):.3g})")
            draw(ax, x, model, args.log, **FIT_MODEL_STYLE,
                 label=f"{model_name} (total {float(model @ width):.3g})")
            sim_peak = float(sim.max())
            shown = np.minimum(model, FIT_MODEL_CLIP * sim_peak) if sim_peak > 0 else model
            curve_limits(ax, np.concatenate([sim, shown]), args.log)
            ax.tick_params(labelsize=8)
        phi_grid(ax_phi, 90, 30)
        ax_phi.set_title("azimuthal distribution", fontsize=9.5)
        ax_phi.set_xlabel(X_LABEL, fontsize=9)
        ax_phi.set_ylabel("intensity (per rad φ per ray)", fontsize=9)
        ax_phi.legend(loc="best", fontsize=7, framealpha=0.85, handlelength=1.8)
        ax_theta.set_xlim(-90, 90)
        theta_axis(ax_theta.xaxis)
        ax_theta.axvline(-r.theta_i_deg, **FIT_CONE_STYLE, label=f"cone {THETA_O} = −{THETA_I}")
        ax_theta.grid(True, which="major", color="0.9", linewidth=0.6)
        ax_theta.set_axisbelow(True)
        ax_theta.set_title("longitudinal distribution", fontsize=9.5)
        ax_theta.set_xlabel(f"{THETA_O} (deg)", fontsize=9)
        ax_theta.set_ylabel(f"intensity (per rad {THETA_O} per ray)", fontsize=9)
        handles, labels = ax_theta.get_legend_handles_labels()
        ax_theta.legend(handles[-1:], labels[-1:], loc="upper right", fontsize=7,
                        framealpha=0.85, handlelength=1.8)
    groups = [] if fp.mode == "joint" else rows  # a joint fit spans a group's angles
    for row in rows if fp.mode == "joint" else []:
        if not any(same_section(g.sim, row.sim) and same(g.sim.sigma_a, row.sim.sigma_a)
                   for g in groups):
            groups.append(row)
    fits = "fit" if len(groups) == 1 else "fits"
    what = f"The {model_name} ({fp.mode} {fits}) against the simulation"
    fig.suptitle(figure_title(ds, [row.sim for row in rows], what, False), fontsize=13)
    return fig


# ---------------------------------------------------------------------------------------
# Writing and the command line


PLOTS = {"fig10": plot_fig10, "marginals": plot_marginals, "fit": plot_fit}


def parse_args(argv: list[str]):
    parser = new_parser(
        description="Plot loom.sim3d/1 results as PNG figures (Fig. 10 of the Xia et al. "
                    "supplement: intensity over phi and theta_o; or each result's phi and "
                    "theta_o distributions).",
        kinds=PLOTS,
        kind_help="fig10 (a heat map of intensity over phi and theta_o per result), "
                  "marginals (per result, its phi distribution, as sim2d's, and its theta_o "
                  "distribution), fit (a `loom fit` result against its sim3d target: per "
                  "fitted angle both heat maps and both distributions)",
        out_metavar="OUT.png", out_help="the PNG to write",
        inputs_help="loom.sim3d/1 files, their results merged (fit: one loom.fit/1 file)")
    parser.add_argument("--sigma-a", type=float, metavar="X",
                        help="show only the results with this sigma_a (default: all)")
    parser.add_argument("--theta-i", type=float, metavar="X",
                        help="show only the results with this incidence angle theta_i, in "
                             "degrees (default: all)")
    parser.add_argument("--radius", type=float, metavar="R",
                        help="show only the results of this fiber radius (default: all, the "
                             "single circle included)")
    scale = parser.add_mutually_exclusive_group()
    scale.add_argument("--log", dest="log", action="store_true", default=True,
                       help=f"log intensity scale, down to {LOG_RANGE:g} x each panel's "
                            "(fit: each row's) largest value (the default)")
    scale.add_argument("--linear", dest="log", action="store_false",
                       help="linear intensity scale from 0")
    args = parser.parse_args(argv)
    for name in ("sigma_a", "theta_i", "radius"):
        value = getattr(args, name)
        if value is not None and not math.isfinite(value):
            parser.error(f"--{name.replace('_', '-')} must be a finite number")
    if args.kind == "fit" and len(args.inputs) != 1:
        parser.error(f"fit plots one loom.fit/1 file, got {len(args.inputs)} inputs")
    return args


def write_output(args) -> None:
    if any(os.path.realpath(args.out) == os.path.realpath(p) for p in args.inputs):
        raise PlotError(f"the output {args.out} is one of the input files")
    if args.kind == "fit":  # its input is a fit file, which names the sim3d file
        save_png(plot_fit(args), args.out, DPI)
    else:
        save_png(PLOTS[args.kind](load(args.inputs), args), args.out, DPI)


def main(argv: list[str]) -> int:
    return run(write_output, parse_args(argv))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
