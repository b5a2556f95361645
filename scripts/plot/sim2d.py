#!/usr/bin/env python3
"""Plot `loom sim2d` results (schema loom.sim2d/1) as PNG figures.

    python3 scripts/plot/sim2d.py KIND OUT.png IN.json [IN2.json ...] [options]

KIND is one of
  fig3  the single-circle azimuthal scattering distribution and its lobes R, TT, TRT and
        higher, on a log and a linear axis (Fig. 3 of the Xia et al. supplement);
  fig4  the single circle against multi-fiber threads, one curve per fiber radius (Fig. 4);
  fig5  the fig4 comparison for every sigma_a in the results, one panel each (Fig. 5);
  curves  whatever an arbitrary run holds (`loom sim2d --plot OUT.png` uses it): one panel
        per sigma_a (three per row), one curve per (fiber_radius, theta_i) in each, with the
        same colour for the same curve in every panel and one legend for all.

Options: --sigma-a X, --theta-i X, --radii LIST (comma-separated fiber radii), --log.

The `results` arrays of all input files are merged; a result is identified by
(fiber_radius, sigma_a, theta_i_deg), with fiber_radius null for the single circle or a given
cross-section (the file's params.fibers says which: "single", or the circles file's path).
fig3 and fig4 use theta_i = 0 and the smallest sigma_a unless --theta-i / --sigma-a say
otherwise; fig5 uses theta_i = 0 unless --theta-i says otherwise. curves shows every sigma_a
and theta_i present, or only those --sigma-a / --theta-i name; --radii limits the fiber
radii of all kinds but fig3 (the single circle or given section is always shown).

Azimuth convention (docs/design.md): phi = 0 is straight through (forward), phi = +-180 deg
straight back; bin k of N covers [-pi + k 2pi/N, -pi + (k+1) 2pi/N). Intensity is energy per
radian per incident ray.

Needs Debian 12's python3-matplotlib and python3-numpy. Bad input, a missing result or an
unwritable output gives one line `plot: error: ...` on stderr and exit code 2.
"""

import argparse
import json
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))  # plot_common lives beside it
# plot_common first: it exits with a `plot: error: ...` line when matplotlib or numpy is missing
from plot_common import (SIGMA_A, THETA_I, X_LABEL, Y_LABEL, PlotError,  # noqa: E402
                         describe, draw, finite_number, label_panel_grid, legend_layout,
                         need_fields, new_parser, number_array, phi_deg, phi_grid, radius_value,
                         read_sim2d, run, same, save_png, unique_sorted, warn_or_raise)

import matplotlib  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402

LOBES = ("R", "TT", "TRT", "higher")
LOBE_COLORS = {"R": "tab:blue", "TT": "tab:orange", "TRT": "tab:green", "higher": "tab:purple"}
SINGLE_COLOR = "black"
GIVEN_COLORS = ("tab:red", "tab:brown", "tab:pink", "tab:gray")
RADIUS_COLORMAP = "viridis"
THETA_COLORMAP = "plasma"
THETA_DASHES = ("-", (0, (5, 2)), (0, (1.5, 1.5)), (0, (6, 2, 1.5, 2)), (0, (10, 3)),
                (0, (3, 1, 1, 1, 1, 1)))  # curves: θ_i by line style when colour shows the section
LOG_RANGE = 1e-4  # log axes show [LOG_RANGE * max, 2 * max]
DPI = 150


@dataclass(frozen=True)
class Result:
    """One simulated distribution: a fiber radius (None = single circle or given section), σa
    and θ_i; `fibers` is its file's params.fibers ("single", "random", a circles file's path
    or None when absent)."""

    fiber_radius: float | None
    sigma_a: float
    theta_i_deg: float
    intensity: np.ndarray
    lobes: dict[str, np.ndarray] | None
    source: str
    fibers: str | None = None


@dataclass(frozen=True)
class Dataset:
    """The merged results of all input files."""

    bins: int
    results: list[Result]
    complete: bool
    thread_radii: frozenset[float]


# ---------------------------------------------------------------------------------------
# Reading


def _curve(value, bins: int, what: str, where: str) -> np.ndarray:
    """`value` as an array of `bins` finite numbers, or a PlotError (with a message of its own
    for a non-finite value; unlike plot_common.finite_curve() it lets a nested list through)."""
    curve = number_array(value, what, where, bins)
    if not np.all(np.isfinite(curve)):
        raise PlotError(f"{what} contains a non-finite value ({where})")
    return curve


def _parse_result(obj, bins: int, where: str, fibers: str | None) -> Result:
    """One element of a file's `results` array."""
    need_fields(obj, "a result", ("fiber_radius", "sigma_a", "theta_i_deg", "intensity"), where)
    radius = radius_value(obj["fiber_radius"], where)
    lobes = obj.get("lobes")
    if lobes is not None:
        if not isinstance(lobes, dict) or any(name not in lobes for name in LOBES):
            raise PlotError(f"lobes must be an object with {', '.join(LOBES)} ({where})")
        lobes = {name: _curve(lobes[name], bins, f"lobes.{name}", where) for name in LOBES}
    return Result(fiber_radius=radius,
                  sigma_a=finite_number(obj["sigma_a"], "sigma_a", where),
                  theta_i_deg=finite_number(obj["theta_i_deg"], "theta_i_deg", where),
                  intensity=_curve(obj["intensity"], bins, "intensity", where),
                  lobes=lobes,
                  source=where,
                  fibers=fibers)


def _read_file(path: str) -> tuple[int, list[Result], bool, float | None]:
    """One loom.sim2d/1 file: (bins, results, complete, thread radius or None)."""
    doc, bins = read_sim2d(path)
    params = doc.get("params") if isinstance(doc.get("params"), dict) else {}
    fibers = params.get("fibers")
    if fibers is not None and not isinstance(fibers, str):
        raise PlotError(f"params.fibers must be a string, got {json.dumps(fibers)} ({path})")
    results = [_parse_result(obj, bins, f"{path}, results[{i}]", fibers)
               for i, obj in enumerate(doc["results"])]
    thread_radius = params.get("thread_radius")
    if thread_radius is not None:
        thread_radius = finite_number(thread_radius, "params.thread_radius", path)
    return bins, results, doc.get("complete", True) is not False, thread_radius


def load(paths: list[str]) -> Dataset:
    """Reads and merges the files; a result present twice is an error."""
    bins = None
    results: list[Result] = []
    complete = True
    thread_radii = set()
    for path in paths:
        file_bins, file_results, file_complete, thread_radius = _read_file(path)
        if bins is not None and file_bins != bins:
            raise PlotError(f"{path} has {file_bins} bins, {paths[0]} has {bins}")
        bins = file_bins
        complete &= file_complete
        if thread_radius is not None:
            thread_radii.add(thread_radius)
        for r in file_results:
            for other in results:
                if matches(other, r.fiber_radius, r.sigma_a, r.theta_i_deg):
                    raise PlotError(f"{describe(r.fiber_radius, r.sigma_a, r.theta_i_deg)} "
                                    f"appears twice ({other.source} and {r.source})")
            results.append(r)
    return Dataset(bins=bins, results=results, complete=complete,
                   thread_radii=frozenset(thread_radii))


# ---------------------------------------------------------------------------------------
# Selecting


def matches(r: Result, radius: float | None, sigma_a: float, theta_i: float) -> bool:
    """Whether `r` has this key."""
    return (same(r.fiber_radius, radius) and same(r.sigma_a, sigma_a)
            and same(r.theta_i_deg, theta_i))


def find(ds: Dataset, radius: float | None, sigma_a: float, theta_i: float) -> Result:
    """The result with this key, or a PlotError."""
    for r in ds.results:
        if matches(r, radius, sigma_a, theta_i):
            return r
    raise PlotError(f"no result for {describe(radius, sigma_a, theta_i)} in the input files")


def sigma_a_values(ds: Dataset, theta_i: float, single_only: bool = False) -> list[float]:
    """The σa values present at this θ_i (only single-circle results if `single_only`)."""
    return unique_sorted(r.sigma_a for r in ds.results if same(r.theta_i_deg, theta_i)
                         and (r.fiber_radius is None or not single_only))


def pick_sigma_a(ds: Dataset, args, single_only: bool = False) -> float:
    """--sigma-a if given, else the smallest σa present at θ_i."""
    if args.sigma_a is not None:
        return args.sigma_a
    values = sigma_a_values(ds, args.theta_i, single_only)
    if not values:
        what = "single-circle results" if single_only else "results"
        raise PlotError(f"no {what} with theta_i = {args.theta_i:g} in the input files")
    return values[0]


def pick_radii(ds: Dataset, args) -> list[float]:
    """--radii if given (each must be present later), else every fiber radius present."""
    if args.radii is not None:
        return unique_sorted(args.radii)
    return unique_sorted(r.fiber_radius for r in ds.results
                         if r.fiber_radius is not None and same(r.theta_i_deg, args.theta_i))


# ---------------------------------------------------------------------------------------
# Drawing


def radius_colors(radii: list[float]) -> list:
    """One colour per fiber radius from a sequential colormap (light end left out)."""
    cmap = matplotlib.colormaps[RADIUS_COLORMAP]
    return [cmap(x) for x in np.linspace(0.0, 0.85, max(len(radii), 2))[:len(radii)]]


def style_phi_axis(ax, log: bool, peak: float) -> None:
    """x from -180 to 180 deg with 45 deg ticks; a log or linear y axis up to `peak`."""
    phi_grid(ax, 45, 15)
    if peak <= 0:
        return
    if log:
        ax.set_yscale("log")
        ax.set_ylim(LOG_RANGE * peak, 2.0 * peak)
    else:
        ax.set_ylim(0, 1.05 * peak)


def conditions(ds: Dataset, theta_i: float | None, sigma_a: float | None = None) -> str:
    """'(σa = 0.02, θi = 0°, thread R = 10)' for titles; R only when all files agree on it,
    σa and θi only when given."""
    parts = [] if sigma_a is None else [f"{SIGMA_A} = {sigma_a:g}"]
    if theta_i is not None:
        parts.append(f"{THETA_I} = {theta_i:g}°")
    if len(ds.thread_radii) == 1:
        parts.append(f"thread R = {next(iter(ds.thread_radii)):g}")
    return f"({', '.join(parts)})"


def suptitle(fig, ds: Dataset, text: str) -> None:
    """The figure title, marked when some input came from an interrupted run."""
    fig.suptitle(text + ("" if ds.complete else " (partial run)"), fontsize=13)


def comparison_styles(radii: list[float]) -> list[tuple[str, float | None, dict]]:
    """(label, fiber radius, line style) for the single circle and each fiber radius."""
    styles = [("single fiber", None, {"color": SINGLE_COLOR, "linewidth": 1.8, "zorder": 3})]
    styles += [(f"r = {radius:g}", radius, {"color": color, "linewidth": 1.2})
               for radius, color in zip(radii, radius_colors(radii))]
    return styles


def lookup(ds: Dataset, radius: float | None, sigma_a: float, theta_i: float) -> Result | None:
    """find(); but when some input is a partial run, a missing result is only a warning."""
    try:
        return find(ds, radius, sigma_a, theta_i)
    except PlotError as e:
        warn_or_raise(ds.complete, str(e))
        return None


def draw_comparison(ax, ds: Dataset, styles, sigma_a: float, theta_i: float, log: bool) -> None:
    """The single circle and the fiber radii of `styles` at one σa, on one axis."""
    results = [(lookup(ds, radius, sigma_a, theta_i), style) for _, radius, style in styles]
    results = [(r, style) for r, style in results if r is not None]
    if not results:
        raise PlotError(f"nothing to plot for sigma_a = {sigma_a:g}, theta_i = {theta_i:g}")
    x = phi_deg(ds.bins)
    for result, style in results:
        draw(ax, x, result.intensity, log, **style)
    style_phi_axis(ax, log, max(float(r.intensity.max()) for r, _ in results))


def legend_entries(styles) -> tuple[list, list[str]]:
    """Legend handles and labels for `styles`, whichever curves a panel happened to draw."""
    return [Line2D([], [], **style) for _, _, style in styles], [label for label, _, _ in styles]


def plot_fig3(ds: Dataset, args):
    """Single-circle distribution and its lobes, log panel and linear panel."""
    sigma_a = pick_sigma_a(ds, args, single_only=True)
    result = find(ds, None, sigma_a, args.theta_i)
    if result.lobes is None:
        raise PlotError(f"the result for {describe(None, sigma_a, args.theta_i)} has no lobes "
                        f"({result.source})")
    x = phi_deg(ds.bins)
    curves = [("total", result.intensity, {"color": SINGLE_COLOR, "linewidth": 2.0, "zorder": 3})]
    curves += [(name, result.lobes[name], {"color": LOBE_COLORS[name], "linewidth": 1.2})
               for name in LOBES]
    peak = max(float(y.max()) for _, y, _ in curves)
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 4.8))
    for ax, log in zip(axes, (True, False)):
        for label, y, style in curves:
            draw(ax, x, y, log, label=label, **style)
        style_phi_axis(ax, log, peak)
        ax.set_title("log scale" if log else "linear scale", fontsize=11)
        ax.set_xlabel(X_LABEL)
    axes[0].set_ylabel(Y_LABEL)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center",
               ncol=len(curves), frameon=False)
    suptitle(fig, ds, "Single-circle azimuthal scattering and its lobes "
                      + conditions(ds, args.theta_i, sigma_a))
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig


def plot_fig4(ds: Dataset, args):
    """Single circle against multi-fiber threads of several fiber radii, at one σa."""
    sigma_a = pick_sigma_a(ds, args)
    styles = comparison_styles(pick_radii(ds, args))
    fig, ax = plt.subplots(figsize=(9, 5.2))
    draw_comparison(ax, ds, styles, sigma_a, args.theta_i, args.log)
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(Y_LABEL)
    ax.legend(*legend_entries(styles), title="fiber radius", loc="upper left",
              bbox_to_anchor=(1.01, 1.0), frameon=False)
    suptitle(fig, ds, "Single fiber vs multiple fibers, averaged over random packings\n"
                      + conditions(ds, args.theta_i, sigma_a))
    fig.tight_layout()
    return fig


def plot_fig5(ds: Dataset, args):
    """The fig4 comparison for every σa present, one panel each, three per row."""
    if args.sigma_a is not None:
        raise PlotError("--sigma-a does not apply to fig5 (it shows every sigma_a)")
    sigmas = sigma_a_values(ds, args.theta_i)
    if not sigmas:
        raise PlotError(f"no results with theta_i = {args.theta_i:g} in the input files")
    styles = comparison_styles(pick_radii(ds, args))
    ncols = min(3, len(sigmas))
    nrows = math.ceil(len(sigmas) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.6 * nrows + 0.9),
                             sharex=True, squeeze=False)
    for i, (ax, sigma_a) in enumerate(zip(axes.flat, sigmas)):
        draw_comparison(ax, ds, styles, sigma_a, args.theta_i, args.log)
        ax.set_title(f"{SIGMA_A} = {sigma_a:g}", fontsize=11)
    label_panel_grid(axes, len(sigmas), ncols)
    fig.legend(*legend_entries(styles), loc="lower center", ncol=len(styles), frameon=False,
               title="fiber radius")
    suptitle(fig, ds, "Azimuthal scattering function: single fiber vs multiple fibers "
                      + conditions(ds, args.theta_i))
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    return fig


@dataclass(frozen=True)
class Section:
    """What a curve's cross-sections were: the single circle, a given section (its file's
    path) or random packings of one fiber radius."""

    kind: str  # "single", "given" or "random"
    radius: float | None = None
    path: str | None = None

    def order(self) -> tuple:
        return ({"single": 0, "given": 1, "random": 2}[self.kind], self.radius or 0.0,
                self.path or "")

    def same_as(self, other: "Section") -> bool:
        return (self.kind == other.kind and self.path == other.path
                and same(self.radius, other.radius))


def section_of(r: Result) -> Section:
    """The cross-sections `r` was traced through."""
    if r.fiber_radius is not None:
        return Section("random", radius=r.fiber_radius)
    if r.fibers in (None, "single", "random"):
        return Section("single")
    return Section("given", path=r.fibers)


def curve_results(ds: Dataset, args) -> list[Result]:
    """The results that curves shows: those --sigma-a, --theta-i and --radii let through
    (the single circle and given sections pass --radii)."""
    results = ds.results
    if not results:
        raise PlotError("no results in the input files")
    for value, field, what in ((args.sigma_a, "sigma_a", "sigma_a"),
                               (args.theta_i, "theta_i_deg", "theta_i")):
        if value is None:
            continue
        results = [r for r in results if same(getattr(r, field), value)]
        if not results:
            raise PlotError(f"no results with {what} = {value:g} in the input files")
    if args.radii is not None:
        radii = unique_sorted(args.radii)
        for radius in radii:
            if not any(same(r.fiber_radius, radius) for r in results):
                warn_or_raise(ds.complete,
                              f"no results for fiber_radius = {radius:g} in the input files")
        results = [r for r in results if r.fiber_radius is None
                   or any(same(r.fiber_radius, radius) for radius in radii)]
        if not results:
            raise PlotError("no results for the fiber radii of --radii in the input files")
    return results


def section_label(section: Section, given_paths: list[str]) -> str:
    """'single fiber', 'given section' (with the file's name if there are several) or 'r = 2'."""
    if section.kind == "single":
        return "single fiber"
    if section.kind == "given":
        return ("given section" if len(given_paths) == 1
                else f"given section {Path(section.path).name}")
    return f"r = {section.radius:g}"


def section_styles(sections: list[Section]) -> list[dict]:
    """A line style per section: the single circle black as in fig4/fig5, given sections in
    their own colours, fiber radii along the radius colormap."""
    radii = [s.radius for s in sections if s.kind == "random"]
    radius_color = dict(zip(radii, radius_colors(radii)))
    given = 0
    styles = []
    for s in sections:
        if s.kind == "single":
            styles.append({"color": SINGLE_COLOR, "linewidth": 1.8, "zorder": 3})
        elif s.kind == "given":
            styles.append({"color": GIVEN_COLORS[given % len(GIVEN_COLORS)], "linewidth": 1.5,
                           "zorder": 2.5})
            given += 1
        else:
            styles.append({"color": radius_color[s.radius], "linewidth": 1.2})
    return styles


def curve_styles(results: list[Result]) -> list[tuple[str, Section, float, dict]]:
    """(label, section, θ_i, line style) for each (section, θ_i) present, in a fixed order.

    Colour tells the sections apart and line style the θ_i when both vary; colour tells the
    θ_i apart when there is only one section. θ_i is named in the labels only when it varies
    (else the title names it)."""
    sections: list[Section] = []
    for r in results:
        s = section_of(r)
        if not any(s.same_as(other) for other in sections):
            sections.append(s)
    sections.sort(key=Section.order)
    thetas = unique_sorted(r.theta_i_deg for r in results)
    given_paths = [s.path for s in sections if s.kind == "given"]
    by_section = section_styles(sections)
    cmap = matplotlib.colormaps[THETA_COLORMAP]
    theta_colors = [cmap(x) for x in np.linspace(0.0, 0.85, max(len(thetas), 2))[:len(thetas)]]
    styles = []
    for section, section_style in zip(sections, by_section):
        for j, theta in enumerate(thetas):
            if not any(section_of(r).same_as(section) and same(r.theta_i_deg, theta)
                       for r in results):
                continue
            label = section_label(section, given_paths)
            if len(thetas) > 1:
                label += f", {THETA_I} = {theta:g}°"
            if len(sections) > 1:
                style = dict(section_style, linestyle=THETA_DASHES[j % len(THETA_DASHES)])
            elif len(thetas) > 1:
                style = {"color": theta_colors[j], "linewidth": 1.3}
            else:
                style = dict(section_style)
            styles.append((label, section, theta, style))
    return styles


def title_of(sections: list[Section]) -> str:
    """'Azimuthal scattering function: single fiber vs multiple fibers' and the like."""
    names = {"single": "single fiber", "given": "given cross-section",
             "random": "multiple fibers"}
    kinds = [k for k in names if any(s.kind == k for s in sections)]
    what = " vs ".join(names[k] for k in kinds)
    if kinds == ["random"]:
        what += ", averaged over random packings"
    return f"Azimuthal scattering function: {what}"


def plot_curves(ds: Dataset, args):
    """Every (section, θ_i) of the results, one panel per σa, three per row."""
    results = curve_results(ds, args)
    sigmas = unique_sorted(r.sigma_a for r in results)
    styles = curve_styles(results)
    thetas = unique_sorted(theta for _, _, theta, _ in styles)
    theta_i = thetas[0] if len(thetas) == 1 else None
    ncols = min(3, len(sigmas))
    nrows = math.ceil(len(sigmas) / ncols)
    width, panel_height = (9.0, 5.2) if len(sigmas) == 1 else (4.6 * ncols, 3.6)
    ncol, legend_height = legend_layout([label for label, _, _, _ in styles], width)
    height = panel_height * nrows + 0.9 + legend_height
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), sharex=True, squeeze=False)
    x = phi_deg(ds.bins)
    for i, (ax, sigma_a) in enumerate(zip(axes.flat, sigmas)):
        peak = 0.0
        for label, section, theta, style in styles:
            found = [r for r in results if same(r.sigma_a, sigma_a)
                     and same(r.theta_i_deg, theta) and section_of(r).same_as(section)]
            if not found:
                partial = "" if ds.complete else " (partial run)"
                print(f"plot: warning: no result for {label.replace(THETA_I, 'theta_i')} at "
                      f"sigma_a = {sigma_a:g}; left out{partial}", file=sys.stderr)
                continue
            draw(ax, x, found[0].intensity, args.log, **style)
            peak = max(peak, float(found[0].intensity.max()))
        style_phi_axis(ax, args.log, peak)
        if len(sigmas) > 1:
            ax.set_title(f"{SIGMA_A} = {sigma_a:g}", fontsize=11)
    label_panel_grid(axes, len(sigmas), ncols)
    fig.legend([Line2D([], [], **style) for _, _, _, style in styles],
               [label for label, _, _, _ in styles], loc="lower center", ncol=ncol,
               frameon=False)
    sections = [section for _, section, _, _ in styles]
    where = conditions(ds, theta_i, sigmas[0] if len(sigmas) == 1 else None)
    suptitle(fig, ds, title_of(sections) + ("\n" if ncols < 3 else " ") + where)
    fig.tight_layout(rect=(0, legend_height / height, 1, 1))
    return fig


# ---------------------------------------------------------------------------------------
# Writing and the command line


def radius_list(text: str) -> list[float]:
    """argparse type for --radii: a comma-separated list of positive numbers."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma-separated list of numbers: '{text}'")
    if any(not math.isfinite(v) or v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"radii must be positive: '{text}'")
    return values


PLOTS = {"fig3": plot_fig3, "fig4": plot_fig4, "fig5": plot_fig5, "curves": plot_curves}


def parse_args(argv: list[str]):
    parser = new_parser(
        description="Plot loom.sim2d/1 results as PNG figures (Figs. 3-5 of the Xia et al. "
                    "supplement, or every curve of a run).",
        kinds=PLOTS,
        kind_help="fig3 (single circle and its lobes), fig4 (single vs multiple fibers at one "
                  "sigma_a), fig5 (fig4 for every sigma_a), curves (every result of an "
                  "arbitrary run, one panel per sigma_a)",
        out_metavar="OUT.png", out_help="the PNG to write",
        inputs_help="loom.sim2d/1 files; their results are merged")
    parser.add_argument("--sigma-a", type=float, metavar="X",
                        help="sigma_a for fig3/fig4 (default: the smallest present); "
                             "curves: show only this sigma_a (default: all)")
    parser.add_argument("--theta-i", type=float, metavar="X",
                        help="incidence angle theta_i in degrees (default 0); "
                             "curves: show only this theta_i (default: all)")
    parser.add_argument("--radii", type=radius_list, metavar="LIST",
                        help="fig4/fig5/curves: comma-separated fiber radii to show "
                             "(default: all)")
    parser.add_argument("--log", action="store_true",
                        help="fig4/fig5/curves: log intensity axis (fig3 always shows both)")
    args = parser.parse_args(argv)
    if args.theta_i is None and args.kind != "curves":
        args.theta_i = 0.0
    return args


def write_output(args) -> None:
    save_png(PLOTS[args.kind](load(args.inputs), args), args.out, DPI)


def main(argv: list[str]) -> int:
    return run(write_output, parse_args(argv))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
