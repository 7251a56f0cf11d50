"""Plots of seatmj results.  Each ``plot_*`` function takes ``ax=None`` (or
``axes=None``) and returns the axes it drew on; with None it draws on a new pyplot
figure.  The ``*_figure`` functions draw a result file's figure on a new
:class:`matplotlib.figure.Figure` (no pyplot, no backend to select): the writers
in :mod:`seatmj.io` save them.
"""

from __future__ import annotations

import math
import textwrap

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import (
    FixedLocator,
    FuncFormatter,
    NullFormatter,
)
from matplotlib.transforms import blended_transform_factory
from scipy.signal import welch

from .criteria import FAR_LUMBAR_LIMIT_N
from .units import G

SWEEP_FIGSIZE = (7, 4.5)
"""Size of ``sweep.png`` [in]."""
CRASH_FIGSIZE = (9, 7.5)
"""Size of ``crash.png`` [in] (its legends are right of the axes)."""
RIDE_FIGSIZE = (9, 7)
"""Size of ``ride.png`` [in] (its legends are right of the axes)."""
NOTE_FONTSIZE = 7
"""Font size of the notes and suspect findings written beside the plots [pt]."""


def _pyplot_axes(nrows: int = 1, figsize=None, sharex: bool = False):
    """Axes on a new pyplot figure (pyplot imported only when a plot is asked for
    without axes: it selects a backend).  The figure's layout is constrained, so
    the notes and legends the plots put outside the axes stay on it."""
    import matplotlib.pyplot as plt

    _, axes = plt.subplots(nrows, 1, figsize=figsize, sharex=sharex, layout="constrained")
    return axes


def _wrap(text: str, ax, fontsize: float = NOTE_FONTSIZE) -> str:
    """``text`` wrapped (paragraph by paragraph) to the width of ``ax``: a line
    starting at the axes' left edge ends within the figure."""
    width_pt = 72.0 * ax.bbox.width / ax.figure.dpi
    chars = max(20, int(width_pt / (0.62 * fontsize)))  # DejaVu Sans: ~0.55 em a character
    return "\n".join(textwrap.fill(line, chars) if line else line for line in text.split("\n"))


def _note(ax, text: str, anchor, above: bool, color: str, fontsize: float):
    """``text`` wrapped to the axes' width, just above or below the artist ``anchor``
    (outside the data area, in the figure's layout); returns the text artist."""
    return ax.annotate(
        _wrap(text, ax, fontsize),
        xy=(0.0, 1.0 if above else 0.0),
        xycoords=("axes fraction", anchor),
        xytext=(0.0, 4.0 if above else -4.0),
        textcoords="offset points",
        ha="left",
        va="bottom" if above else "top",
        fontsize=fontsize,
        color=color,
        annotation_clip=False,
    )


def _note_below(ax, text: str, color: str = "0.3", under=None, fontsize: float = NOTE_FONTSIZE):
    """``text`` under the artist ``under`` (default: the x-axis label)."""
    return _note(ax, text, ax.xaxis.label if under is None else under, False, color, fontsize)


def _note_above(ax, text: str, color: str = "red", fontsize: float = NOTE_FONTSIZE):
    """``text`` above the axes' title."""
    return _note(ax, text, ax.title, True, color, fontsize)


def _axes(ax):
    return _pyplot_axes() if ax is None else ax


_TICKS_HZ = (1, 2, 3, 4, 5, 7, 10, 15, 20, 30, 40, 50, 70, 100)


MIN_FREQUENCY_SPAN = 1.7
"""Narrowest frequency axis [ratio of its ends]: a sweep of one or a few close
frequencies gets this range about them (with tick labels) [-]."""


def _frequency_axis(ax, frequency_hz) -> tuple[float, float]:
    """Plain-number frequency ticks on a log axis (no overlapping 10^x labels) over
    the swept range and 5 % beyond it, at least ``MIN_FREQUENCY_SPAN`` wide; where
    fewer than two of the usual ticks fall in it (one frequency, a narrow band), the
    swept frequencies are ticks too.  Returns the axis' limits [Hz]."""
    lo, hi = float(np.min(frequency_hz)), float(np.max(frequency_hz))
    pad = max(1.05, math.sqrt(MIN_FREQUENCY_SPAN * lo / hi))
    xlim = (lo / pad, hi * pad)
    ticks = [t for t in _TICKS_HZ if xlim[0] <= t <= xlim[1]]
    swept = sorted({float(f) for f in np.asarray(frequency_hz)})
    if len(ticks) < 2 or len(swept) == 1:
        ticks = sorted(set(ticks) | set(swept[:: max(1, len(swept) // 4)]))
    ax.set_xlim(*xlim)
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("frequency [Hz]")
    return xlim


def plot_transmissibility(result, ax=None, channels=None, label_prefix: str = "", **style):
    """Log-log |T| against frequency for each channel of a :class:`SweepResult`, a
    marker at each swept frequency (the lines between them are not measured)."""
    ax = _axes(ax)
    names = channels or [c for c in result.transmissibility if c != "base_z"]
    style = {"marker": "o", "ms": 3.5, **style}
    for name in names:
        ax.loglog(
            result.frequency_hz,
            result.transmissibility[name],
            label=f"{label_prefix}{name}",
            **style,
        )
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    _frequency_axis(ax, result.frequency_hz)
    ax.set_ylabel("acceleration transmissibility [-]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax


def _short_sweep_suspect(result) -> str:
    """The suspect findings of a sweep in a few words per kind (for the figure)."""
    parts = []
    for word, bad in (("did not settle", [p for p in result.points if not p.converged]),):
        if bad:
            parts.append(f"{word} at " + ", ".join(f"{p.frequency_hz:g}" for p in bad) + " Hz")
    if result.stats.get("limits_at_rest"):
        parts.append("seat on joint limits at rest: " + ", ".join(result.stats["limits_at_rest"]))
    return "\n".join(parts)


HARMONIC_LINE_PT = 8.5
"""Line pitch of the rotor-harmonic labels [pt]."""
LAYOUT_SHRINK = 0.8
"""The sweep plot's axes after the constrained layout (legend right of them, notes
under them), a fraction of their size when the harmonic labels are laid out [-]."""


def _sweep_ylim(ax, values, label_pt: float) -> None:
    """Log y limits holding every |T| and 1 (the rigid seat), at least a factor 4
    high (so the log axis has labelled ticks), with the top ``label_pt`` points of
    the axes (the harmonic labels) free of data."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    lo, hi = (min(float(v.min()), 1.0), max(float(v.max()), 1.0)) if v.size else (0.1, 10.0)
    widen = math.sqrt(max(1.0, 4.0 * lo / hi))
    lo, hi = lo / widen / 1.15, hi * widen * 1.15
    if label_pt:
        height_pt = LAYOUT_SHRINK * 72.0 * ax.bbox.height / ax.figure.dpi
        free = min(0.45, (label_pt + 6.0) / height_pt)
        hi = math.exp(math.log(lo) + math.log(hi / lo) / (1.0 - free))
    ax.set_ylim(lo, hi)
    _plain_log_ticks(ax.yaxis)


def _plain_log_ticks(axis) -> None:
    """Plain-number labels on a log axis (0.5, not 5x10^-1); within a decade or
    two, the minor ticks are labelled too, so a narrow range has labels."""

    def minor(value, _):
        lo, hi = sorted(axis.get_view_interval())
        decades = math.log10(hi / lo) if lo > 0 else math.inf
        if value <= 0 or decades > 1.2:
            return ""
        digit = round(value / 10.0 ** math.floor(math.log10(value)))
        return f"{value:g}" if digit in ((2, 3, 5) if decades > 0.5 else range(2, 10)) else ""

    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(FuncFormatter(minor))


def _harmonic_labels(result, names, xlim, width_pt: float) -> list[dict]:
    """The rotor-harmonic labels of a sweep plot laid out along the top of the axes:
    each harmonic inside the swept range (:meth:`~seatmj.sweep.SweepResult.harmonics`)
    with its rows (name and frequency, then the reduction 1-|T| of each channel),
    placed right of its line, or left of it where it would leave the axes, and
    moved down under a label it would overlap."""
    span = math.log(xlim[1] / xlim[0])
    placed = []
    for harmonic, h in result.harmonics().items():
        f = h["frequency_hz"]
        rows = [(f"{harmonic} {f:g} Hz" + ("*" if h["interpolated"] else ""), "0.1")]
        rows.append(("1-|T|:", "0.35"))
        rows += [(f"{100 * h['reduction'][ch]:.0f} %", ch) for ch in names]
        w = max(len(text) for text, _ in rows) * 0.62 * NOTE_FONTSIZE + 3.0  # [pt]
        x = math.log(f / xlim[0]) / span * width_pt
        right = x + w <= width_pt
        left_pt, right_pt = (x, x + w) if right else (x - w, x)
        down = 0
        for other in placed:
            if left_pt < other["right_pt"] + 2.0 and other["left_pt"] < right_pt + 2.0:
                down = max(down, other["down"] + len(other["rows"]))
        placed.append(
            {
                "harmonic": harmonic,
                "frequency_hz": f,
                "interpolated": h["interpolated"],
                "rows": rows,
                "right": right,
                "left_pt": left_pt,
                "right_pt": right_pt,
                "down": down,
            }
        )
    return placed


def _mark_harmonics(ax, labels) -> list:
    """A vertical line at each harmonic of ``labels`` (:func:`_harmonic_labels`) and
    its label at the top of the axes, each channel's reduction in the channel's
    colour.  Returns the label texts."""
    colors = {line.get_label(): line.get_color() for line in ax.lines}
    top = blended_transform_factory(ax.transData, ax.transAxes)
    texts = []
    for label in labels:
        f = label["frequency_hz"]
        ax.axvline(f, color="0.25", lw=0.9, ls="--", zorder=1.5)
        for k, (text, color) in enumerate(label["rows"]):
            texts.append(
                ax.annotate(
                    text,
                    xy=(f, 1.0),
                    xycoords=top,
                    xytext=(
                        3.0 if label["right"] else -3.0,
                        -3.0 - HARMONIC_LINE_PT * (label["down"] + k),
                    ),
                    textcoords="offset points",
                    ha="left" if label["right"] else "right",
                    va="top",
                    fontsize=NOTE_FONTSIZE,
                    color=colors.get(color, color),
                    fontweight="bold" if k == 0 else "normal",
                )
            )
    return texts


def plot_sweep(result, ax=None):
    """``sweep.png``'s plot of a :class:`~seatmj.sweep.SweepResult`: |T| of every
    channel (a marker per swept frequency), the run in the title, unconverged points
    marked with a red x, the rotor harmonics inside the swept range marked with the
    reduction 1-|T| per channel (:meth:`~seatmj.sweep.SweepResult.harmonics`), the
    legend right of the axes, and the notes (:meth:`~seatmj.sweep.SweepResult.notes`)
    and suspect findings (:meth:`~seatmj.sweep.SweepResult.suspect`) written,
    wrapped, under the axes.  Returns the axes."""
    ax = _axes(ax)
    plot_transmissibility(result, ax=ax)
    names = [n for n in result.transmissibility if n != "base_z"]
    suspect = result.suspect()
    c = result.config
    who = c.get("occupant") or f"{c.get('mass_kg')} kg"
    ax.set_title(
        f"{c.get('seat', '')} seat, {c.get('control', '')}, {who}, {c.get('amplitude_g', '')} g",
        fontsize=9,
    )
    bad = [i for i, p in enumerate(result.points) if not p.converged]
    if bad:
        for k, name in enumerate(names):
            ax.plot(
                result.frequency_hz[bad],
                result.transmissibility[name][bad],
                "x",
                color="red",
                ms=9,
                mew=2,
                label="suspect point" if k == 0 else None,
            )
    # the legend right of the axes and the notes under them shrink the axes when the
    # layout is drawn: lay the harmonic labels out in LAYOUT_SHRINK of their size now
    width_pt = LAYOUT_SHRINK * 72.0 * ax.bbox.width / ax.figure.dpi
    labels = _harmonic_labels(result, names, ax.get_xlim(), width_pt)
    rows = max((label["down"] + len(label["rows"]) for label in labels), default=0)
    _sweep_ylim(
        ax,
        np.concatenate([np.asarray(result.transmissibility[n], dtype=float) for n in names]),
        HARMONIC_LINE_PT * rows,
    )
    _mark_harmonics(ax, labels)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    captions = []  # under the axes, in this order
    if suspect:
        text = "SUSPECT (details in sweep.json 'suspect'): " + _short_sweep_suspect(result)
        captions.append((text, "red"))
    captions += [("NOTE: " + note, "0.3") for note in result.notes()]
    if labels:
        star = any(label["interpolated"] for label in labels)
        captions.append(
            (
                "Dashed lines: the SH-60 rotor harmonics, with the reduction 1-|T| of each "
                "channel in its colour (< 0: amplified)"
                + ("; * between swept frequencies, |T| interpolated in log f." if star else "."),
                "0.3",
            )
        )
    under = None
    for text, color in captions:
        under = _note_below(ax, text, color=color, under=under)
    return ax


def plot_curves(frequency_hz, curves: dict[str, np.ndarray], ax=None, title: str = ""):
    """Log-log plot of several named transmissibility curves over one frequency axis."""
    ax = _axes(ax)
    for label, values in curves.items():
        ax.loglog(frequency_hz, values, label=label)
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    _frequency_axis(ax, frequency_hz)
    ax.set_ylabel("transmissibility [-]")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax


SPRING_CAP_LABEL = "spring-cap travel\n(< 0: caps above\ntheir static rest)"
"""Legend label of the retrofit's spring-cap travel in ``crash.png``: the series
``spring_cap_travel_m`` is measured from the caps' static rest, positive down
toward the handover stop (compressing the springs), so negative travel is the caps
riding above their rest, the springs extending."""


def _far_lumbar(result) -> str:
    """The FAR lumbar check of a drop in words (``summary.far_lumbar_pass``)."""
    summary = result.summary
    limit = f"FAR {FAR_LUMBAR_LIMIT_N:,.0f} N"
    if summary.far_lumbar_pass is None:
        lumped = result.config.get("occupant_model") == "lumped"
        return f"{limit} lumbar check: n/a (no lumbar load{': lumped occupant' if lumped else ''})"
    verdict = "PASS" if summary.far_lumbar_pass else "FAIL"
    return f"{limit}: {verdict} (peak lumbar {summary.peak_lumbar_load_n:,.0f} N)"


def plot_crash(result, axes=None):
    """Stroke, forces and accelerations of a crash drop against time (3 stacked axes).

    The title gives the peak load factor, the DRI and the FAR lumbar check; the
    force axes draw the FAR 6,672 N lumbar limit (with PASS/FAIL from the summary's
    ``far_lumbar_pass``) when the occupant has a lumbar load; the retrofit's
    spring-cap travel is signed (positive down, from the static rest) and the
    spring-cap handover marked; suspect findings
    (:meth:`seatmj.crash.CrashSummary.suspect`) are written in red above the title,
    off the data; legends are right of the axes.  Returns the axes.
    """
    s = result.series
    summary = result.summary
    if axes is None:
        axes = _pyplot_axes(3, CRASH_FIGSIZE, sharex=True)
    t = 1e3 * s["time_s"]
    axes[0].plot(t, 1e3 * s["stroke_m"], label="stroke")
    if "spring_cap_travel_m" in s:
        axes[0].plot(t, 1e3 * s["spring_cap_travel_m"], label=SPRING_CAP_LABEL)
    avail = summary.available_stroke_m
    if avail:
        axes[0].axhline(1e3 * avail, color="0.5", ls="--", lw=0.8, label="available stroke")
    if summary.handover_time_s is not None:
        axes[0].axvline(
            1e3 * summary.handover_time_s,
            color="0.4",
            ls=":",
            lw=0.9,
            label=f"spring-cap handover {1e3 * summary.handover_time_s:.1f} ms",
        )
    axes[0].set_ylabel("stroke from rest [mm]\n(+ compression)")
    axes[1].plot(t, 1e-3 * s["damper_force_n"], label="stroking force")
    axes[1].plot(t, 1e-3 * s["desired_force_n"], ls="--", label="desired")
    if "lumbar_load_n" in s and np.any(s["lumbar_load_n"]):  # none: lumped occupant
        axes[1].plot(t, 1e-3 * s["lumbar_load_n"], label="lumbar load")
    if summary.far_lumbar_pass is not None:
        axes[1].axhline(
            1e-3 * FAR_LUMBAR_LIMIT_N,
            color="tab:green" if summary.far_lumbar_pass else "red",
            ls="-.",
            lw=1.0,
            label=f"FAR {FAR_LUMBAR_LIMIT_N:,.0f} N: "
            + ("PASS" if summary.far_lumbar_pass else "FAIL"),
        )
    axes[1].set_ylabel("force [kN]")
    axes[2].plot(t, s["floor_accel_m_s2"] / G, label="floor")
    axes[2].plot(t, s["seat_accel_m_s2"] / G, label="seat", lw=0.8)
    axes[2].set_ylabel("acceleration [g]")
    axes[2].set_xlabel("time [ms]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    load = summary.peak_load_factor_g
    peak = "end stop exhausted" if load is None else f"peak load factor {load:.1f} g"
    axes[0].set_title(
        f"{result.config.get('seat')} seat, {result.config.get('control')}, "
        f"{result.config.get('occupant')}: {peak}, DRI {summary.dri:.1f}\n{_far_lumbar(result)}",
        fontsize=9,
    )
    suspect = summary.suspect()
    if suspect:
        _note_above(
            axes[0],
            "SUSPECT (details in crash.json 'suspect'):\n"
            + "\n".join(n.split(":")[0] for n in suspect),
        )
    return axes


def _line_style(styles, label) -> tuple[tuple, dict]:
    """``ax.plot``'s format argument and keywords for ``styles[label]``: a matplotlib
    format string, or a dict of line properties (default: a solid line)."""
    style = (styles or {}).get(label, "-")
    return ((style,), {}) if isinstance(style, str) else ((), dict(style))


def plot_drops(
    results,
    column: str,
    ax=None,
    scale: float = 1.0,
    ylabel: str = "",
    styles=None,
    legend_fontsize="small",
):
    """One time series of several drops against time [ms]: ``scale`` x
    ``result.series[column]`` of each :class:`~seatmj.crash.CrashResult` in
    ``results`` (a mapping label -> result), drawn with ``styles[label]`` (a
    matplotlib format string or a dict of line properties; default a solid line).
    Returns the axes."""
    ax = _axes(ax)
    for label, result in results.items():
        s = result.series
        fmt, kw = _line_style(styles, label)
        ax.plot(1e3 * s["time_s"], scale * s[column], *fmt, label=label, **kw)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel(ylabel or column)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend_fontsize)
    return ax


def plot_load_stroke(results, ax=None, legend_fontsize="small", styles=None):
    """Load-stroke profiles of several drops: the stroking force (damper and end
    stop) [kN] against the stroke [mm] of each :class:`~seatmj.crash.CrashResult`
    in ``results`` (label -> result), drawn with ``styles[label]`` as
    :func:`plot_drops` draws them.  Returns the axes."""
    ax = _axes(ax)
    for label, result in results.items():
        s = result.series
        fmt, kw = _line_style(styles, label)
        ax.plot(
            1e3 * s["stroke_m"],
            1e-3 * (s["damper_force_n"] + s["stop_force_n"]),
            *fmt,
            label=label,
            **kw,
        )
    ax.set_xlabel("stroke [mm]")
    ax.set_ylabel("stroking force [kN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend_fontsize)
    return ax


def _ride_label(result, name: str) -> str:
    """A ride channel's legend label: its weighting, a_w and, for a seat channel
    weighted as the floor is, its SEAT value."""
    m = result.metrics[name]
    label = f"{name} ({m['weighting']}): a_w = {m['a_w_m_s2']:.3f} m/s$^2$"
    if "seat_percent" in m:
        label += f", SEAT {m['seat_percent']:.0f} %"
    return label


def plot_ride(result, axes=None, seat_channel: str | None = None, channels=None):
    """A ride: weighted accelerations of every channel against time, and their
    unweighted PSDs.

    Top: ``a_w(t)`` (the ISO 2631-1 frequency-weighted acceleration, each channel's
    own weighting) of the floor and of every seat channel (``channels``, default all
    of ``result.metrics``) over the assessed window.  Bottom: Welch PSDs (Hann, 50 %
    overlap, 0.25 Hz resolution or the window's) of the same channels' *unweighted*
    accelerations, log-log.  The title names ``seat_channel`` (default the summary's)
    for SEAT and A(8), and its line is drawn thicker; legends are right of the
    axes.  Returns the axes.
    """
    if axes is None:
        axes = _pyplot_axes(2, RIDE_FIGSIZE)
    seat = seat_channel or result.summary["seat_channel"]
    names = list(channels or result.metrics)
    w = result.assessed
    t = result.time_s[w]
    step = max(1, round(result.sample_rate_hz / 1000.0))  # draw at ~1 kHz
    from .ride import FLOOR_CHANNEL  # the floor: grey, the reference

    seats = iter(range(10))
    colors = {name: "0.55" if name == FLOOR_CHANNEL else f"C{next(seats)}" for name in names}
    for name in names:
        axes[0].plot(
            t[::step],
            result.weighted[name][w][::step],
            lw=0.9 if name == seat else 0.5,
            color=colors[name],
            zorder=2.5 if name == seat else 2.0,  # the assessed seat channel on top
            label=_ride_label(result, name),
        )
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel("weighted acceleration a$_w$ [m/s$^2$]")
    fs = result.sample_rate_hz
    nper = min(t.size, round(4.0 * fs))
    top = 0.0
    for name in names:
        f, p = welch(result.accel[name][w], fs=fs, nperseg=nper)
        keep = (f >= 0.5) & (f <= 200.0)
        axes[1].loglog(
            f[keep],
            p[keep],
            lw=1.0 if name == seat else 0.7,
            color=colors[name],
            zorder=2.5 if name == seat else 2.0,
            label=name,
        )
        top = max(top, float(p[keep].max()))
    axes[1].set_ylim(top * 1e-7, top * 3)
    axes[1].xaxis.set_major_locator(FixedLocator([0.5, 1, 2, 5, 10, 20, 50, 100, 200]))
    axes[1].xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axes[1].xaxis.set_minor_formatter(NullFormatter())
    axes[1].set_xlabel("frequency [Hz]")
    axes[1].set_ylabel("PSD of the unweighted\nacceleration [(m/s$^2$)$^2$/Hz]")
    axes[1].set_title(
        f"unweighted acceleration PSDs (Welch, Hann, {fs / nper:g} Hz resolution)", fontsize=9
    )
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    c = result.config
    who = c.get("occupant") or f"{c.get('mass_kg')} kg"
    m = result.metrics[seat]
    seat_value = f"SEAT {m['seat_percent']:.0f} %, " if "seat_percent" in m else ""
    axes[0].set_title(
        f"{c.get('seat')} seat, {c.get('control')}, {who}, {c['excitation']['name']}\n"
        f"{seat}: {seat_value}A(8) {m['a8_m_s2']:.2f} m/s$^2$",
        fontsize=9,
    )
    return axes


def sweep_figure(result) -> Figure:
    """``sweep.png``: :func:`plot_sweep` on a new figure (no pyplot)."""
    fig = Figure(figsize=SWEEP_FIGSIZE, layout="constrained")
    plot_sweep(result, ax=fig.subplots())
    return fig


def crash_figure(result) -> Figure:
    """``crash.png``: :func:`plot_crash` on a new figure (no pyplot)."""
    fig = Figure(figsize=CRASH_FIGSIZE, layout="constrained")
    plot_crash(result, axes=fig.subplots(3, 1, sharex=True))
    return fig


def ride_figure(result) -> Figure:
    """``ride.png``: :func:`plot_ride` on a new figure (no pyplot)."""
    fig = Figure(figsize=RIDE_FIGSIZE, layout="constrained")
    plot_ride(result, axes=fig.subplots(2, 1))
    return fig
