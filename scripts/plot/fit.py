#!/usr/bin/env python3
"""Plot `loom fit` results (schema loom.fit/1) as PNG figures, or tabulate their errors.

    python3 scripts/plot/fit.py KIND OUT IN.json [IN2.json ...] [options]

KIND is one of
  curves  every fit of an arbitrary run (`loom fit --plot OUT.png FIT.json` calls it): one
        panel per (fiber_radius, sigma_a, theta_i) and mode, four per row, the simulation in
        black and each model present in its colour, with its relative L2 error in the panel:
            curves OUT.png FIT.json [FIT2.json ...] [--sigma-a X] [--radius R] [--theta-i X]
  fig6  the thread model's per-angle scale factors lambda_0, lambda_1, lambda_2 against
        cos(theta_i) for one (fiber_radius, sigma_a), with the eq. 5 curves of a joint thread
        fit over them when one is given (Fig. 6 of the Xia et al. supplement):
            fig6 OUT.png PERANGLE.json [JOINT.json] [--sigma-a X] [--radius R]
  fig7  one panel per (sigma_a, fiber_radius), a row per sigma_a and a column per radius,
        simulation against the fitted model at one theta_i (Fig. 7):
            fig7 OUT.png FIT.json [--theta-i X]      (one model and mode in the inputs)
  fig8  thread against zhu and zhu-improved for one (fiber_radius, sigma_a), a column per
        theta_i, the per-angle fits in the first row(s) and the joint fits, when given, below
        (Fig. 8):
            fig8 OUT.png THREAD.json ZHU.json ZHUIMP.json
                 [THREAD_JOINT.json ZHU_JOINT.json ZHUIMP_JOINT.json] [--sigma-a X] [--radius R]
  table  a Markdown table of the fit errors (OUT.md, also printed): a row per
        (fiber_radius, sigma_a, theta_i, mode) (and target, in a column of its own when the
        inputs fit several), a relative-L2 and a max-abs column per model, 3 significant
        digits; then a summary row per (model, mode): the mean relative L2 and in how many of
        the configurations both fitted the thread model's relative L2 is lower:
            table OUT.md FIT.json [FIT2.json ...] [--sigma-a X] [--radius R] [--theta-i X]

Options: --sigma-a X, --radius R, --theta-i X, --log (a log intensity axis: curves, fig7,
fig8); an option a kind does not take is an error.

The fits of all input files are merged; a fit is identified by (target, model, mode,
fiber_radius, sigma_a, theta_i), where model and mode come from each file's "model" and "mode"
fields (not from the order of the arguments); the same key twice is an error, and so is a
theta_i that fig6/fig7/fig8 would find fitted to two targets. fig6 and fig8 use the smallest sigma_a and then the smallest
fiber radius present unless --sigma-a / --radius say otherwise; fig7 uses theta_i = 0 unless
--theta-i says otherwise; curves shows every fit, or only those --sigma-a / --radius /
--theta-i name. The simulated curves come from the loom.sim2d/1 file each fit file names as
its "target", found relative to the current directory first and then relative to the fit
file's directory (table does not need it).

A fit to a loom.sim3d/1 target (`loom fit --target` a sim3d file; thread model, with the
longitudinal roughnesses alpha_0..2 among its parameters) has, per angle, a "curve" of M rows
(theta_o bins from -90 up) of N phi values, in the layout and units of the sim3d result's
"intensity". table lists such fits like any other (their errors are numbers); the plots
refuse them with one line saying to use `scripts/plot/sim3d.py fit OUT.png FIT.json`, which
draws them (`loom fit --plot` calls that for a sim3d target).

Azimuth convention (docs/design.md): phi = 0 is straight through (forward), phi = +-180 deg
straight back; bin k of N covers [-pi + k 2pi/N, -pi + (k+1) 2pi/N). Intensity is energy per
radian per incident ray. Eq. 5 of the supplement gives a joint thread fit's scale factors:
lambda_0 = r0a c^2 + r0b c + r0c, lambda_1 = r1a c, lambda_2 = 1 / (r2a c + r2b) + r2c with
c = cos(theta_i), negative values clamped to 0.

Needs Debian 12's python3-matplotlib and python3-numpy. Bad input, a missing fit or target
or an unwritable output gives one line `plot: error: ...` on stderr and exit code 2; when
some input is a partial run (complete: false) a missing fit is only a warning. PNGs are
written at 120 dpi, every output through a temporary file renamed over OUT.
"""

import functools
import json
import math
import os
import sys
from dataclasses import dataclass, replace
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))  # plot_common lives beside it
# plot_common first: it exits with a `plot: error: ...` line when matplotlib or numpy is missing
import plot_common  # noqa: E402
from plot_common import (SIGMA_A, THETA_I, X_LABEL, Y_LABEL, PlotError,  # noqa: E402
                         describe, draw, finite_curve, finite_number, label_panel_grid,
                         need_fields, new_parser, phi_deg, phi_grid, radius_value, read_json,
                         read_sim2d, run, save_png, save_text, warn_or_raise)

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullFormatter  # noqa: E402
import numpy as np  # noqa: E402

SCHEMA = "loom.fit/1"
MODELS = ("thread", "zhu", "zhu-improved")
MODES = ("per-angle", "joint")
MODEL_COLORS = {"thread": "tab:blue", "zhu": "tab:green", "zhu-improved": "tab:red"}
MODEL_STYLES = {"thread": {"color": MODEL_COLORS["thread"], "linewidth": 1.4, "zorder": 3},
                "zhu": {"color": MODEL_COLORS["zhu"], "linewidth": 1.4, "zorder": 3},
                "zhu-improved": {"color": MODEL_COLORS["zhu-improved"], "linewidth": 1.4,
                                 "linestyle": (0, (5, 2)), "zorder": 3.5}}
SIM_COLOR = "black"
SIM_STYLE = {"color": SIM_COLOR, "linewidth": 2.0, "zorder": 2}
LOBE_COLORS = ("tab:blue", "tab:orange", "tab:green")  # lambda_0..2: R, TT, TRT as sim2d.py
LOBE_MARKERS = ("o", "s", "^")
THREAD_PER_ANGLE = ("lambda_0", "lambda_1", "lambda_2")
THREAD_EQ5 = ("r0a", "r0b", "r0c", "r1a", "r2a", "r2b", "r2c")
PANELS_PER_ROW = 4  # curves
FIG8_COLUMNS = 5  # fig8: more θ_i than this wrap onto further rows
LOG_RANGE = 1e-4  # log axes show at most [LOG_RANGE * max, 1.4 * max]
MODEL_CLIP = 2.0  # linear axes show a model curve up to MODEL_CLIP x the simulation's peak
TOLERANCE = 1e-9  # (fiber_radius, sigma_a, theta_i) match when this close
DPI = 120

# plot_common's, at TOLERANCE (relative and absolute)
same = functools.partial(plot_common.same, rel_tol=TOLERANCE, abs_tol=TOLERANCE)
unique_sorted = functools.partial(plot_common.unique_sorted, rel_tol=TOLERANCE,
                                  abs_tol=TOLERANCE)


@dataclass(frozen=True)
class AngleFit:
    """One incidence angle of a fit: its errors, the model curve and (when the target was
    read) the simulated curve it was fitted to."""

    theta_i_deg: float
    relative_l2: float
    max_abs: float
    curve: np.ndarray
    sim: np.ndarray | None


@dataclass(frozen=True)
class Fit:
    """One element of a file's `fits` array, with its file's model, mode and target: `target`
    is what the file says, `target_key` the real path of the file it names (or `target` when
    it could not be found) and tells the targets apart."""

    model: str
    mode: str
    target: str
    target_key: str
    fiber_radius: float | None
    sigma_a: float
    parameters: dict[str, float]
    converged: bool
    angles: list[AngleFit]
    path: str  # the fit file
    source: str  # "path, fits[i]"


@dataclass(frozen=True)
class FitSet:
    """The merged fits of all input files; `files` lists (path, model, mode)."""

    fits: list[Fit]
    complete: bool
    files: list[tuple[str, str, str]]


# ---------------------------------------------------------------------------------------
# Reading


@dataclass(frozen=True)
class SimResult:
    fiber_radius: float | None
    sigma_a: float
    theta_i_deg: float
    intensity: np.ndarray


def _read_target(path: str) -> list[SimResult]:
    """The results of a loom.sim2d/1 file."""
    doc, bins = read_sim2d(path)
    results = []
    for i, obj in enumerate(doc["results"]):
        where = f"{path}, results[{i}]"
        need_fields(obj, "a result", ("fiber_radius", "sigma_a", "theta_i_deg", "intensity"),
                    where)
        results.append(SimResult(radius_value(obj["fiber_radius"], where),
                                 finite_number(obj["sigma_a"], "sigma_a", where),
                                 finite_number(obj["theta_i_deg"], "theta_i_deg", where),
                                 finite_curve(obj["intensity"], "intensity", where, bins)))
    return results


def resolve_target(target: str, fit_path: str) -> str:
    """The target's path: as given (relative to the current directory), else relative to the
    fit file's directory."""
    if os.path.isfile(target):
        return target
    beside = os.path.join(os.path.dirname(os.path.abspath(fit_path)), target)
    if not os.path.isabs(target) and os.path.isfile(beside):
        return beside
    where = "" if os.path.isabs(target) else \
        f" (looked in the current directory and in {os.path.dirname(os.path.abspath(fit_path))})"
    raise PlotError(f"cannot find the target {target} of {fit_path}{where}")


def is_2d_curve(value) -> bool:
    """Whether an angle's "curve" is nested (a fit to a loom.sim3d/1 target: theta_o rows of
    phi bins) rather than a flat list of phi bins."""
    return isinstance(value, list) and bool(value) and isinstance(value[0], list)


def has_2d_curves(doc: dict) -> bool:
    """Whether any angle of a loom.fit/1 document has a nested curve (malformed parts are left
    to the checks that read them)."""
    for obj in doc.get("fits") or []:
        angles = obj.get("angles") if isinstance(obj, dict) else None
        for a in angles if isinstance(angles, list) else []:
            if isinstance(a, dict) and is_2d_curve(a.get("curve")):
                return True
    return False


def _curve(value, where: str) -> np.ndarray:
    """An angle's curve: N finite numbers (phi bins), or for a sim3d target M rows (theta_o
    bins) of N (an M x N array)."""
    if not is_2d_curve(value):
        return finite_curve(value, "curve", where)
    rows = [finite_curve(row, f"curve[{j}]", where) for j, row in enumerate(value)]
    if any(len(row) != len(rows[0]) for row in rows):
        raise PlotError(f"the rows of curve must all have {len(rows[0])} values ({where})")
    return np.array(rows)


def _parse_angle(obj, where: str) -> tuple[float, float, float, np.ndarray]:
    need_fields(obj, "an angle", ("theta_i_deg", "relative_l2", "max_abs", "curve"), where)
    return (finite_number(obj["theta_i_deg"], "theta_i_deg", where),
            finite_number(obj["relative_l2"], "relative_l2", where),
            finite_number(obj["max_abs"], "max_abs", where),
            _curve(obj["curve"], where))


def _read_fit_file(path: str, targets: dict | None) -> tuple[list[Fit], bool, str, str]:
    """One loom.fit/1 file: (fits, complete, model, mode). With `targets` (a cache of read
    sim2d files by path) every angle gets its simulated curve, and fits to a sim3d target (2D
    curves) are an error; without, their curves are M x N arrays (table needs only the
    errors)."""
    doc = read_json(path, SCHEMA)
    model, mode = doc.get("model"), doc.get("mode")
    if model not in MODELS:
        raise PlotError(f"model must be one of {', '.join(MODELS)}, got {json.dumps(model)} "
                        f"({path})")
    if mode not in MODES:
        raise PlotError(f"mode must be one of {', '.join(MODES)}, got {json.dumps(mode)} "
                        f"({path})")
    if not isinstance(doc.get("fits"), list):
        raise PlotError(f"missing 'fits' array ({path})")
    target = doc.get("target")
    if not isinstance(target, str) or not target:
        raise PlotError(f"missing 'target' (the sim2d or sim3d file the fits were made to) "
                        f"({path})")
    if targets is not None and has_2d_curves(doc):
        raise PlotError(f"{path} holds fits to a loom.sim3d/1 target (curves over theta_o and "
                        f"phi); plot them with `scripts/plot/sim3d.py fit OUT.png {path}`")
    sims = None
    if targets is not None:
        target_path = resolve_target(target, path)
        target_key = os.path.realpath(target_path)
        if target_key not in targets:
            targets[target_key] = _read_target(target_path)
        sims = (target_path, targets[target_key])
    else:
        try:
            target_key = os.path.realpath(resolve_target(target, path))
        except PlotError:
            target_key = target  # table: the simulated curves are not needed
    fits = []
    for i, obj in enumerate(doc["fits"]):
        where = f"{path}, fits[{i}]"
        need_fields(obj, "a fit", ("fiber_radius", "sigma_a", "parameters", "angles"), where)
        radius = radius_value(obj["fiber_radius"], where)
        sigma_a = finite_number(obj["sigma_a"], "sigma_a", where)
        if not isinstance(obj["parameters"], dict):
            raise PlotError(f"parameters must be an object ({where})")
        parameters = {name: finite_number(v, f"parameters.{name}", where)
                      for name, v in obj["parameters"].items()}
        raw = obj["angles"]
        if not isinstance(raw, list) or not raw:
            raise PlotError(f"angles must be a non-empty list ({where})")
        if mode == "per-angle" and len(raw) != 1:
            raise PlotError(f"a per-angle fit must have exactly one angle, got {len(raw)} "
                            f"({where})")
        angles = []
        for j, a in enumerate(raw):
            theta, rel, max_abs, curve = _parse_angle(a, f"{where}, angles[{j}]")
            sim = None
            if sims is not None:
                found = [r for r in sims[1] if same(r.fiber_radius, radius)
                         and same(r.sigma_a, sigma_a) and same(r.theta_i_deg, theta)]
                if not found:
                    raise PlotError(f"no simulated result for {describe(radius, sigma_a, theta)}"
                                    f" in {sims[0]} (the target of {path})")
                sim = found[0].intensity
                if len(sim) != len(curve):
                    raise PlotError(f"the curve of {describe(radius, sigma_a, theta)} has "
                                    f"{len(curve)} bins, its target in {sims[0]} {len(sim)} "
                                    f"({where})")
            angles.append(AngleFit(theta, rel, max_abs, curve, sim))
        fits.append(Fit(model=model, mode=mode, target=target, target_key=target_key,
                        fiber_radius=radius, sigma_a=sigma_a,
                        parameters=parameters, converged=obj.get("converged", True) is not False,
                        angles=angles, path=path, source=where))
    return fits, doc.get("complete", True) is not False, model, mode


def load(paths: list[str], with_targets: bool = True) -> FitSet:
    """Reads and merges the files; a (target, model, mode, radius, sigma_a, theta_i) present
    twice is an error."""
    fits: list[Fit] = []
    files = []
    complete = True
    targets = {} if with_targets else None
    seen: list[tuple[Fit, float]] = []
    for path in paths:
        file_fits, file_complete, model, mode = _read_fit_file(path, targets)
        complete &= file_complete
        files.append((path, model, mode))
        for fit in file_fits:
            for a in fit.angles:
                for other, theta in seen:
                    if (other.model == fit.model and other.mode == fit.mode
                            and other.target_key == fit.target_key
                            and same(other.fiber_radius, fit.fiber_radius)
                            and same(other.sigma_a, fit.sigma_a) and same(theta, a.theta_i_deg)):
                        raise PlotError(f"the {fit.model} {fit.mode} fit to {fit.target} of "
                                        f"{describe(fit.fiber_radius, fit.sigma_a, theta)} "
                                        f"appears twice ({other.source} and {fit.source})")
                seen.append((fit, a.theta_i_deg))
            fits.append(fit)
    return FitSet(fits=fits, complete=complete, files=files)


# ---------------------------------------------------------------------------------------
# Selecting


def models_in(fits: list[Fit]) -> list[str]:
    """The models among `fits`, in MODELS order."""
    return [m for m in MODELS if any(f.model == m for f in fits)]


def modes_in(fits: list[Fit]) -> list[str]:
    return [m for m in MODES if any(f.mode == m for f in fits)]


def filter_fits(fits: list[Fit], args, theta: bool = False) -> list[Fit]:
    """The fits --radius and --sigma-a (and --theta-i if `theta`) let through; angles that
    --theta-i leaves out are dropped."""
    if not fits:
        raise PlotError("no fits in the input files")
    if args.radius is not None:
        fits = [f for f in fits if same(f.fiber_radius, args.radius)]
        if not fits:
            raise PlotError(f"no fits with fiber_radius = {args.radius:g} in the input files")
    if args.sigma_a is not None:
        fits = [f for f in fits if same(f.sigma_a, args.sigma_a)]
        if not fits:
            raise PlotError(f"no fits with sigma_a = {args.sigma_a:g}"
                            + ("" if args.radius is None else f", fiber_radius = {args.radius:g}")
                            + " in the input files")
    if theta and args.theta_i is not None:
        kept = []
        for f in fits:
            angles = [a for a in f.angles if same(a.theta_i_deg, args.theta_i)]
            if angles:
                kept.append(replace(f, angles=angles))
        if not kept:
            raise PlotError(f"no fits with theta_i = {args.theta_i:g} among the selected fits")
        fits = kept
    return fits


def pick_group(fits: list[Fit], args, what: str) -> tuple[float | None, float]:
    """(fiber_radius, sigma_a) of one group: --radius / --sigma-a, else the smallest sigma_a
    and then the smallest radius among `fits`."""
    if not fits:
        raise PlotError(f"no {what} fits in the input files")
    candidates = filter_fits(fits, args)
    sigma_a = unique_sorted(f.sigma_a for f in candidates)[0]
    radius = unique_sorted(f.fiber_radius for f in candidates if same(f.sigma_a, sigma_a))[0]
    return radius, sigma_a


def in_group(f: Fit, radius: float | None, sigma_a: float) -> bool:
    return same(f.fiber_radius, radius) and same(f.sigma_a, sigma_a)


def angle_map(fits: list[Fit]) -> list[tuple[float, Fit, AngleFit]]:
    """(theta_i, fit, angle) for every angle of `fits` (of one model, mode and group), by
    theta_i; a theta_i fitted to two targets (a sweep and an angle series both hold theta_i =
    0, say) is ambiguous: a PlotError."""
    rows = sorted(((a.theta_i_deg, f, a) for f in fits for a in f.angles), key=lambda t: t[0])
    for (t0, f0, _), (t1, f1, _) in zip(rows, rows[1:]):
        if same(t0, t1):
            raise PlotError(f"the {f0.model} {f0.mode} fits of "
                            f"{describe(f0.fiber_radius, f0.sigma_a, t0)} are to two targets "
                            f"({f0.target} in {f0.path} and {f1.target} in {f1.path}); give "
                            "the fits of one target")
    return rows


def target_labels(fits: list[Fit]) -> dict[str, str]:
    """A short name per target (its file name, or the path as written where two share a
    name), by target_key."""
    keys = distinct(f.target_key for f in fits)
    written = {f.target_key: f.target for f in fits}
    names = {k: Path(written[k]).name for k in keys}
    clash = {n for n in names.values() if list(names.values()).count(n) > 1}
    return {k: written[k] if names[k] in clash else names[k] for k in keys}


# ---------------------------------------------------------------------------------------
# Drawing


def radius_text(radius: float | None) -> str:
    return "single circle" if radius is None else f"r = {radius:g}"


def group_text(radius: float | None, sigma_a: float, theta_i: float | None = None) -> str:
    """'r = 1, σa = 0.05, θi = 10°' for titles."""
    text = f"{radius_text(radius)}, {SIGMA_A} = {sigma_a:g}"
    return text if theta_i is None else f"{text}, {THETA_I} = {theta_i:g}°"


def axis_limits(sim: np.ndarray | None, models: list[np.ndarray], log: bool) -> tuple:
    """y limits for a panel: room for the simulation and the models (a wildly wrong model is
    cut at MODEL_CLIP x the simulation's peak on a linear axis); on a log axis down to the
    simulation's smallest positive value, but at least LOG_RANGE x the peak."""
    sim_peak = float(sim.max()) if sim is not None else 0.0
    model_peak = max((float(m.max()) for m in models), default=0.0)
    if sim_peak > 0:
        model_peak = min(model_peak, MODEL_CLIP * sim_peak)
    peak = max(sim_peak, model_peak)
    if peak <= 0:
        return (None, None)
    if not log:
        return (0.0, 1.05 * peak)
    positive = sim[sim > 0] if sim is not None else np.array([])
    low = 0.5 * float(positive.min()) if positive.size else LOG_RANGE * peak
    return (max(low, LOG_RANGE * peak), 1.4 * peak)


def style_phi_axis(ax, log: bool, limits: tuple) -> None:
    """x from -180 to 180 deg with 90 deg ticks; a log or linear y axis with these limits."""
    phi_grid(ax, 90, 30)
    ax.tick_params(labelsize=8)
    if log:
        ax.set_yscale("log")
    if limits[0] is not None:
        ax.set_ylim(*limits)
    if log:
        label_log_axis(ax)


def label_log_axis(ax) -> None:
    """Plain numbers on a log y axis: the decades, and when it spans under two decades (most
    fitted curves do: the default would label one or two ticks) the 2s and 5s between them, or
    finer steps when even those give fewer than three labels."""
    low, high = ax.get_ylim()
    ticks = None
    if low > 0 and math.log10(high / low) < 2:
        for mantissas in ((1, 2, 5), (1, 1.5, 2, 3, 4, 5, 6, 8)):
            decades = range(math.floor(math.log10(low)) - 1, math.ceil(math.log10(high)) + 1)
            ticks = [m * 10.0 ** k for k in decades for m in mantissas
                     if low <= m * 10.0 ** k <= high]
            if len(ticks) >= 3:
                break
    if ticks:
        ax.yaxis.set_major_locator(FixedLocator(ticks))
    else:
        ax.yaxis.set_major_locator(LogLocator(base=10))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda y, _: f"{y:g}"))
    ax.yaxis.set_minor_locator(LogLocator(base=10, subs=np.arange(2, 10)))
    ax.yaxis.set_minor_formatter(NullFormatter())


def error_box(ax, entries: list[tuple[str, AngleFit, bool]]) -> None:
    """The relative L2 errors of the models in a panel, as a small legend-like box where it
    hides the least of the curves: one entry per (model, angle, converged)."""
    if len(entries) == 1:
        model, a, converged = entries[0]
        handles = [Line2D([], [], linestyle="none")]
        labels = [f"rel. L2 {a.relative_l2:.3g}" + ("" if converged else "\n(not converged)")]
        box = ax.legend(handles, labels, loc="best", fontsize=8, handlelength=0,
                        handletextpad=0, borderpad=0.4, framealpha=0.85)
    else:
        handles = [Line2D([], [], **{**MODEL_STYLES[m], "linewidth": 1.6}) for m, _, _ in entries]
        labels = [f"{a.relative_l2:.3g}" + ("" if c else " (n.c.)") for _, a, c in entries]
        box = ax.legend(handles, labels, loc="best", fontsize=7.5, title="rel. L2",
                        title_fontsize=7.5, handlelength=1.6, borderpad=0.35,
                        labelspacing=0.25, framealpha=0.85)
    box.set_zorder(5)


def draw_panel(ax, panel: list[tuple[Fit, AngleFit]], log: bool) -> None:
    """The simulation and every model of `panel` (fits of one key), with their errors."""
    order = {m: i for i, m in enumerate(MODELS)}
    panel = sorted(panel, key=lambda fa: order[fa[0].model])
    sim = next((a.sim for _, a in panel if a.sim is not None), None)
    x = phi_deg(len(panel[0][1].curve))
    if sim is not None:
        draw(ax, x, sim, log, **SIM_STYLE)
    for fit, a in panel:
        draw(ax, phi_deg(len(a.curve)), a.curve, log, **MODEL_STYLES[fit.model])
    style_phi_axis(ax, log, axis_limits(sim, [a.curve for _, a in panel], log))
    error_box(ax, [(f.model, a, f.converged) for f, a in panel])


def legend_handles(models: list[str]) -> tuple[list, list[str]]:
    """Figure-legend entries: the simulation, then each model."""
    handles = [Line2D([], [], **SIM_STYLE)] + [Line2D([], [], **MODEL_STYLES[m]) for m in models]
    return handles, ["simulation"] + [f"{m} model" for m in models]


def legend_layout(models: list[str], width: float) -> tuple[int, float]:
    """(columns, height in inches) of the figure-wide legend of legend_handles(models), at
    10 pt, in a figure `width` inches wide."""
    return plot_common.legend_layout(legend_handles(models)[1], width, handle=0.8, char=0.085,
                                     margin=0.3, base=0.2, row=0.25)


def wrap_title(title: str, width: float) -> str:
    """`title` broken into lines that fit `width` inches at 13 pt: before its first " (" if
    that is enough, else between words (mathtext counted as the characters it shows)."""
    def shown(text: str) -> int:
        return len(text.replace(SIGMA_A, "σa").replace(THETA_I, "θi"))

    chars = max(20, int((width - 0.3) / 0.105))
    if "\n" in title or shown(title) <= chars:
        return title
    head, sep, tail = title.partition(" (")
    if sep and shown(head) <= chars and shown(tail) + 1 <= chars:
        return head + "\n(" + tail
    lines = [""]
    for word in title.split(" "):
        if lines[-1] and shown(lines[-1]) + 1 + shown(word) > chars:
            lines.append(word)
        else:
            lines[-1] = f"{lines[-1]} {word}" if lines[-1] else word
    return "\n".join(lines)


def finish(fig, fs: FitSet, title: str, legend_height: float = 0.0) -> None:
    """Tight layout between a figure-wide legend `legend_height` inches tall at the bottom and
    the title, marked when some input came from an interrupted run. The title is placed after
    the layout, in a band of its own (tight_layout packs the top row's panel titles right
    against a figure title it knows of)."""
    title = wrap_title(title + ("" if fs.complete else " (partial run)"), fig.get_figwidth())
    height = fig.get_figheight()
    lines = 1 + title.count("\n")
    fig.tight_layout(rect=(0, legend_height / height, 1, 1.0 - (0.2 + 0.26 * lines) / height))
    fig.suptitle(title, fontsize=13, y=1.0 - 0.1 / height, va="top")


def model_names(models: list[str]) -> str:
    return ", ".join(models[:-1]) + " and " + models[-1] if len(models) > 1 else models[0]


def plot_curves(fs: FitSet, args):
    """Every fit of the inputs: a panel per (mode, fiber_radius, sigma_a, theta_i), four per
    row, sorted by mode, sigma_a, radius and theta_i; every model of that key in it."""
    fits = filter_fits(fs.fits, args, theta=True)
    modes = modes_in(fits)
    models = models_in(fits)
    labels = target_labels(fits)
    target_order = list(labels)
    panels: list[tuple[tuple, list[tuple[Fit, AngleFit]]]] = []
    for f in fits:
        for a in f.angles:
            key = (f.target_key, f.mode, f.fiber_radius, f.sigma_a, a.theta_i_deg)
            for k, members in panels:
                if k[:2] == key[:2] and all(same(u, v) for u, v in zip(k[2:], key[2:])):
                    members.append((f, a))
                    break
            else:
                panels.append((key, [(f, a)]))
    panels.sort(key=lambda p: (target_order.index(p[0][0]), MODES.index(p[0][1]), p[0][3],
                               p[0][2] is not None, p[0][2] or 0.0, p[0][4]))
    n = len(panels)
    ncols = min(PANELS_PER_ROW, n)
    nrows = math.ceil(n / ncols)
    width, panel_height = (8.0, 4.6) if n == 1 else (3.9 * ncols + 0.6, 2.9)
    legend_ncol, legend_height = legend_layout(models, width)
    height = panel_height * nrows + 0.8 + legend_height
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), sharex=True, squeeze=False)
    for ax, ((target, mode, radius, sigma_a, theta), members) in zip(axes.flat, panels):
        draw_panel(ax, members, args.log)
        title = group_text(radius, sigma_a, theta)
        if len(modes) > 1:
            title = f"{mode}: {title}"
        if len(labels) > 1:
            title = f"{labels[target]}\n{title}"
        ax.set_title(title, fontsize=9.5)
    label_panel_grid(axes, n, ncols, Y_LABEL if n == 1 else "intensity (per rad per ray)",
                     fontsize=9)
    fig.legend(*legend_handles(models), loc="lower center", ncol=legend_ncol, frameon=False,
               fontsize=10)
    title = f"Fitted {model_names(models)} model{'s' if len(models) > 1 else ''} " \
            f"against the simulation ({' and '.join(modes)} fits)"
    finish(fig, fs, title, legend_height)
    return fig


def eq5(params: dict[str, float], c: np.ndarray) -> list[np.ndarray]:
    """lambda_0..2 of eq. 5 at c = cos(theta_i), negatives clamped to 0."""
    p = params
    with np.errstate(divide="ignore", invalid="ignore"):
        lambdas = [p["r0a"] * c * c + p["r0b"] * c + p["r0c"],
                   p["r1a"] * c,
                   1.0 / (p["r2a"] * c + p["r2b"]) + p["r2c"]]
    return [np.where(np.isfinite(l), np.maximum(l, 0.0), np.nan) for l in lambdas]


def need_parameters(fit: Fit, names: tuple[str, ...]) -> None:
    missing = [n for n in names if n not in fit.parameters]
    if missing:
        raise PlotError(f"the {fit.model} {fit.mode} fit lacks parameter"
                        f"{'s' if len(missing) > 1 else ''} {', '.join(missing)} ({fit.source})")


def plot_fig6(fs: FitSet, args):
    """The thread model's per-angle λ_p against cos θ_i for one group, with a joint thread
    fit's eq. 5 curves over them when given."""
    for path, model, mode in fs.files:
        if model != "thread":
            raise PlotError(f"fig6 shows thread fits only; {path} is a {model} {mode} fit")
    per_angle = [f for f in fs.fits if f.mode == "per-angle"]
    joint = [f for f in fs.fits if f.mode == "joint"]
    if not per_angle:
        raise PlotError("fig6 needs a per-angle thread fit file (mode \"per-angle\")")
    radius, sigma_a = pick_group(per_angle, args, "per-angle thread")
    group = [f for f in per_angle if in_group(f, radius, sigma_a)]
    rows = angle_map(group)
    for _, f, _ in rows:
        need_parameters(f, THREAD_PER_ANGLE)
    joint_fit = None
    if joint:
        matching = [f for f in joint if in_group(f, radius, sigma_a)]
        if not matching:
            raise PlotError(f"no joint thread fit for {describe(radius, sigma_a)} in the input "
                            "files")
        joint_fit = matching[0]
        need_parameters(joint_fit, THREAD_EQ5)
        if joint_fit.target_key not in {f.target_key for f in group}:
            print(f"plot: warning: the joint fit is to {joint_fit.target}, the per-angle fits "
                  f"to {', '.join(distinct(f.target for f in group))}", file=sys.stderr)

    fig, ax = plt.subplots(figsize=(7.5, 5.8))
    cos = np.array([math.cos(math.radians(t)) for t, _, _ in rows])
    c = np.linspace(0.0, 1.0, 201)
    curves = eq5(joint_fit.parameters, c) if joint_fit is not None else None
    for p in range(3):
        values = np.array([f.parameters[THREAD_PER_ANGLE[p]] for _, f, _ in rows])
        ax.plot(cos, values, linestyle="none", marker=LOBE_MARKERS[p], markersize=7,
                color=LOBE_COLORS[p], markeredgecolor="white", markeredgewidth=0.6, zorder=3,
                label=f"$\\lambda_{p}$ per-angle fits")
        if curves is not None:
            ax.plot(c, curves[p], color=LOBE_COLORS[p], linewidth=1.6, zorder=2,
                    label=f"$\\lambda_{p}$ eq. 5 (joint fit)")
    ax.set_xlim(-0.02, 1.02)
    # y up to the markers and the eq. 5 curves over the cos θ_i fitted (where the curves
    # run off to a pole near c = 0 they are cut at twice the markers' largest value)
    top = max(f.parameters[n] for _, f, _ in rows for n in THREAD_PER_ANGLE)
    if curves is not None:
        fitted = c >= cos.min() - 0.02
        curve_top = max(float(np.nanmax(np.where(fitted, y, np.nan))) for y in curves)
        top = max(top, min(curve_top, 2.0 * top) if top > 0 else curve_top)
    ax.set_ylim(0, 1.08 * top if top > 0 else 1)
    ax.set_xlabel(f"cos {THETA_I}")
    ax.set_ylabel(r"scale factor $\lambda_p$")
    ax.grid(True, color="0.9", linewidth=0.6)
    ax.set_axisbelow(True)
    degrees = ax.secondary_xaxis(
        "top", functions=(lambda x: np.degrees(np.arccos(np.clip(x, -1, 1))),
                          lambda d: np.cos(np.radians(d))))
    degrees.set_xticks([0, 30, 45, 60, 70, 80, 90])
    degrees.set_xticks([10, 20, 40, 50], minor=True)
    degrees.set_xlabel(f"{THETA_I} (deg)", fontsize=9)
    degrees.tick_params(labelsize=8)
    legend_height = 0.75 if curves is not None else 0.45
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=3, frameon=False,
               fontsize=9.5)
    finish(fig, fs, f"Thread scale factors against cos {THETA_I} "
                      f"({group_text(radius, sigma_a)})", legend_height)
    return fig


def single_model(fs: FitSet, kind: str) -> tuple[str, str]:
    """The one (model, mode) of the inputs, or a PlotError."""
    kinds = distinct((f.model, f.mode) for f in fs.fits)
    if not kinds:
        raise PlotError("no fits in the input files")
    if len(kinds) > 1:
        raise PlotError(f"{kind} shows one model and mode; the inputs hold "
                        + ", ".join(f"{m} {md}" for m, md in kinds))
    return kinds[0]


def distinct(items) -> list:
    """The distinct items, in order of first appearance."""
    out = []
    for p in items:
        if p not in out:
            out.append(p)
    return out


def plot_fig7(fs: FitSet, args):
    """A row per σa and a column per fiber radius: simulation against the model at θ_i."""
    model, mode = single_model(fs, "fig7")
    theta = args.theta_i
    fits = [f for f in fs.fits if any(same(a.theta_i_deg, theta) for a in f.angles)]
    if not fits:
        raise PlotError(f"no fits with theta_i = {theta:g} in the input files")
    sigmas = unique_sorted(f.sigma_a for f in fits)
    radii = unique_sorted(f.fiber_radius for f in fits)
    nrows, ncols = len(sigmas), len(radii)
    width = max(3.5 * ncols + 0.7, 6.5)
    legend_ncol, legend_height = legend_layout([model], width)
    height = 2.45 * nrows + 0.9 + legend_height
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), sharex=True, sharey="row",
                             squeeze=False)
    for i, sigma_a in enumerate(sigmas):
        row = []
        for j, radius in enumerate(radii):
            found = [(f, a) for t, f, a in angle_map([f for f in fits
                                                      if in_group(f, radius, sigma_a)])
                     if same(t, theta)]
            row.append(found[0] if found else None)
            if not found:
                warn_or_raise(fs.complete, f"no {model} fit for {describe(radius, sigma_a, theta)}")
        present = [fa for fa in row if fa is not None]
        sims = [a.sim for _, a in present if a.sim is not None]
        limits = axis_limits(np.concatenate(sims) if sims else None,
                             [a.curve for _, a in present], args.log)
        for j, (ax, fa) in enumerate(zip(axes[i], row)):
            if fa is None:
                ax.text(0.5, 0.5, "no fit", transform=ax.transAxes, ha="center",
                        va="center", color="0.5")
                style_phi_axis(ax, args.log, limits)
            else:
                draw_panel(ax, [fa], args.log)
                style_phi_axis(ax, args.log, limits)  # the row's shared limits
            ax.set_title(group_text(radii[j], sigma_a), fontsize=9.5)
            if j == 0:
                ax.set_ylabel(f"{SIGMA_A} = {sigma_a:g}\nintensity (per rad per ray)",
                              fontsize=9)
            if i == nrows - 1:
                ax.set_xlabel(X_LABEL, fontsize=9)
    fig.legend(*legend_handles([model]), loc="lower center", ncol=legend_ncol, frameon=False,
               fontsize=10)
    finish(fig, fs, f"Fitting multiple-fiber scattering with the {model} model "
                      f"({mode} fits, {THETA_I} = {theta:g}°)", legend_height)
    return fig


def plot_fig8(fs: FitSet, args):
    """Thread, zhu and zhu-improved against the simulation for one group: a column per θ_i,
    the per-angle fits first, then the joint fits when given."""
    by = {(m, md): [f for f in fs.fits if f.model == m and f.mode == md]
          for m in MODELS for md in MODES}
    modes = ["per-angle"] + (["joint"] if any(by[(m, "joint")] for m in MODELS) else [])
    for mode in modes:
        missing = [m for m in MODELS if not by[(m, mode)]]
        if missing:
            raise PlotError(f"fig8 needs {mode} fits of thread, zhu and zhu-improved; "
                            f"no {mode} {' or '.join(missing)} fit file among the inputs")
    radius, sigma_a = pick_group(by[("thread", "per-angle")], args, "per-angle thread")
    groups = {}
    for key, fits in by.items():
        if key[1] not in modes:
            continue
        group = [f for f in fits if in_group(f, radius, sigma_a)]
        if not group:
            raise PlotError(f"no {key[1]} {key[0]} fit for {describe(radius, sigma_a)} in the "
                            "input files")
        groups[key] = angle_map(group)
    used = target_labels([f for rows in groups.values() for _, f, _ in rows])
    if len(used) > 1:
        print(f"plot: warning: the fits are to different targets ({', '.join(used.values())}); "
              "each panel shows the simulation of its thread fit", file=sys.stderr)
    thetas = unique_sorted(t for rows in groups.values() for t, _, _ in rows)
    ncols = min(FIG8_COLUMNS, len(thetas))
    rows_per_mode = math.ceil(len(thetas) / ncols)
    nrows = rows_per_mode * len(modes)
    width = max(3.4 * ncols + 0.6, 6.5)
    legend_ncol, legend_height = legend_layout(list(MODELS), width)
    height = 2.7 * nrows + 0.8 + legend_height
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), sharex=True, squeeze=False)
    for m_index, mode in enumerate(modes):
        for k, theta in enumerate(thetas):
            ax = axes[m_index * rows_per_mode + k // ncols, k % ncols]
            panel = []
            for model in MODELS:
                found = [(f, a) for t, f, a in groups[(model, mode)] if same(t, theta)]
                if found:
                    panel.append(found[0])
                else:
                    warn_or_raise(fs.complete, f"no {mode} {model} fit for "
                                               f"{describe(radius, sigma_a, theta)}")
            if panel:
                draw_panel(ax, panel, args.log)
            ax.set_title(f"{mode}, {THETA_I} = {theta:g}°", fontsize=9.5)
            if k % ncols == 0:
                ax.set_ylabel(f"{mode} fits\nintensity (per rad per ray)", fontsize=9)
            last_row = (k // ncols == rows_per_mode - 1) or (k + ncols >= len(thetas))
            if m_index == len(modes) - 1 and last_row:
                ax.set_xlabel(X_LABEL, fontsize=9)
                ax.xaxis.set_tick_params(labelbottom=True)
        for k in range(len(thetas), rows_per_mode * ncols):
            axes[m_index * rows_per_mode + k // ncols, k % ncols].set_visible(False)
    fig.legend(*legend_handles(list(MODELS)), loc="lower center", ncol=legend_ncol,
               frameon=False, fontsize=10)
    finish(fig, fs, f"Thread model vs Zhu et al. and its improvement "
                      f"({group_text(radius, sigma_a)})", legend_height)
    return fig


# ---------------------------------------------------------------------------------------
# The table


def sig3(x: float) -> str:
    """A number to 3 significant digits."""
    return f"{x:.3g}"


def error_table(fs: FitSet, args) -> str:
    """The Markdown text of the `table` kind."""
    fits = filter_fits(fs.fits, args, theta=True)
    models = models_in(fits)
    labels = target_labels(fits)
    target_order = list(labels)
    errors: dict[tuple, dict[str, AngleFit]] = {}
    keys: list[tuple] = []  # (mode, fiber_radius, sigma_a, theta_i, target_key)
    for f in fits:
        for a in f.angles:
            key = next((k for k in keys if k[0] == f.mode and k[4] == f.target_key
                        and same(k[1], f.fiber_radius) and same(k[2], f.sigma_a)
                        and same(k[3], a.theta_i_deg)), None)
            if key is None:
                key = (f.mode, f.fiber_radius, f.sigma_a, a.theta_i_deg, f.target_key)
                keys.append(key)
                errors[key] = {}
            errors[key][f.model] = a
    keys.sort(key=lambda k: (target_order.index(k[4]), MODES.index(k[0]), k[1] is not None,
                             k[1] or 0.0, k[2], k[3]))
    with_target = len(labels) > 1  # a target column only when the rows come from several

    def row(cells: list[str]) -> str:
        return "| " + " | ".join(cells) + " |"

    lines = ["# Fit errors", ""]
    lines += ["Inputs: " + "; ".join(f"`{p}` ({m}, {md})" for p, m, md in fs.files)
              + ("" if fs.complete else " (partial run)") + ".", ""]
    lines.append("Relative L2 = ‖model − simulation‖₂ / ‖simulation‖₂; max abs = the largest "
                 "|model − simulation| (per radian per incident ray).")
    lines.append("")
    header = (["target"] if with_target else []) + ["fiber radius", "σ_a", "θ_i (deg)", "mode"]
    for m in models:
        header += [f"{m} rel. L2", f"{m} max abs"]
    lines.append(row(header))
    lines.append(row([":---"] * with_target + ["---:", "---:", "---:", ":---"]
                     + ["---:"] * (2 * len(models))))
    for key in keys:
        mode, radius, sigma_a, theta, target = key
        cells = [f"`{labels[target]}`"] * with_target
        cells += ["single" if radius is None else f"{radius:g}", f"{sigma_a:g}", f"{theta:g}",
                  mode]
        for m in models:
            a = errors[key].get(m)
            cells += ["—", "—"] if a is None else [sig3(a.relative_l2), sig3(a.max_abs)]
        lines.append(row(cells))
    lines += ["", row(["model", "mode", "fits", "mean rel. L2", "thread lower"]),
              row([":---", ":---", "---:", "---:", "---:"])]
    for m in models:
        for mode in MODES:
            mine = [errors[k][m] for k in keys if k[0] == mode and m in errors[k]]
            if not mine:
                continue
            mean = sum(a.relative_l2 for a in mine) / len(mine)
            if m == "thread":
                lower = "—"
            else:
                both = [k for k in keys if k[0] == mode and m in errors[k]
                        and "thread" in errors[k]]
                wins = sum(errors[k]["thread"].relative_l2 < errors[k][m].relative_l2
                           for k in both)
                lower = f"{wins} of {len(both)}" if both else "—"
            lines.append(row([m, mode, str(len(mine)), sig3(mean), lower]))
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------
# Writing and the command line


PLOTS = {"curves": plot_curves, "fig6": plot_fig6, "fig7": plot_fig7, "fig8": plot_fig8}
KINDS = list(PLOTS) + ["table"]
OPTIONS = {  # which options each kind takes
    "curves": {"sigma_a", "radius", "theta_i", "log"},
    "fig6": {"sigma_a", "radius"},
    "fig7": {"theta_i", "log"},
    "fig8": {"sigma_a", "radius", "log"},
    "table": {"sigma_a", "radius", "theta_i"},
}


def parse_args(argv: list[str]):
    parser = new_parser(
        description="Plot loom.fit/1 results as PNG figures (Figs. 6-8 of the Xia et al. "
                    "supplement, or every fit of a run) or tabulate their errors as Markdown.",
        kinds=KINDS,
        kind_help="curves (every fit, one panel each), fig6 (thread scale factors against cos "
                  "theta_i), fig7 (sigma_a x fiber radius grid at one theta_i), fig8 (thread vs "
                  "zhu vs zhu-improved per theta_i), table (Markdown table of the errors)",
        out_metavar="OUT", out_help="the PNG (table: the Markdown file) to write",
        inputs_help="loom.fit/1 files; their fits are merged")
    parser.add_argument("--sigma-a", type=float, metavar="X",
                        help="simulated sigma_a of the group (fig6/fig8; default: the smallest "
                             "present); curves/table: show only this sigma_a")
    parser.add_argument("--radius", type=float, metavar="R",
                        help="fiber radius of the group (fig6/fig8; default: the smallest "
                             "present); curves/table: show only this radius")
    parser.add_argument("--theta-i", type=float, metavar="X",
                        help="fig7: incidence angle theta_i in degrees (default 0); "
                             "curves/table: show only this theta_i")
    parser.add_argument("--log", action="store_true",
                        help="curves/fig7/fig8: log intensity axis")
    args = parser.parse_args(argv)
    for name in ("sigma_a", "radius", "theta_i"):
        value = getattr(args, name)
        if value is not None and not math.isfinite(value):
            parser.error(f"--{name.replace('_', '-')} must be a finite number")
        if value is not None and name not in OPTIONS[args.kind]:
            parser.error(f"--{name.replace('_', '-')} does not apply to {args.kind}")
    if args.log and "log" not in OPTIONS[args.kind]:
        parser.error(f"--log does not apply to {args.kind}")
    if args.kind == "fig7" and args.theta_i is None:
        args.theta_i = 0.0
    return args


def write_output(args) -> None:
    if any(os.path.realpath(args.out) == os.path.realpath(p) for p in args.inputs):
        raise PlotError(f"the output {args.out} is one of the input files")
    if args.kind == "table":
        text = error_table(load(args.inputs, with_targets=False), args)
        save_text(text, args.out)
        sys.stdout.write(text)
    else:
        save_png(PLOTS[args.kind](load(args.inputs), args), args.out, DPI)


def main(argv: list[str]) -> int:
    return run(write_output, parse_args(argv))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
