"""Plots of seatmj results.  Each ``plot_*`` function takes ``ax=None`` (or
``axes=None``) and returns the axes it drew on; with None it draws on a new pyplot
figure.  The ``*_figure`` functions draw a result file's figure on a new
:class:`matplotlib.figure.Figure` (no pyplot, no backend to select): the writers
in :mod:`seatmj.io` save them.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import (
    FixedLocator,
    FuncFormatter,
    NullFormatter,
    ScalarFormatter,
)
from scipy.signal import welch

from .units import G

SWEEP_FIGSIZE = (7, 4.5)
"""Size of ``sweep.png`` [in]."""
CRASH_FIGSIZE = (7, 7.5)
"""Size of ``crash.png`` [in]."""
RIDE_FIGSIZE = (7, 7)
"""Size of ``ride.png`` [in]."""


def _pyplot_axes(nrows: int = 1, figsize=None, sharex: bool = False):
    """Axes on a new pyplot figure (pyplot imported only when a plot is asked for
    without axes: it selects a backend)."""
    import matplotlib.pyplot as plt

    _, axes = plt.subplots(nrows, 1, figsize=figsize, sharex=sharex)
    return axes


def _axes(ax):
    return _pyplot_axes() if ax is None else ax


_TICKS_HZ = (1, 2, 3, 4, 5, 7, 10, 15, 20, 30, 40, 50, 70, 100)


def _frequency_axis(ax, frequency_hz) -> None:
    """Plain-number frequency ticks on a log axis (no overlapping 10^x labels)."""
    lo, hi = float(np.min(frequency_hz)), float(np.max(frequency_hz))
    ax.xaxis.set_major_locator(FixedLocator([t for t in _TICKS_HZ if lo * 0.95 <= t <= hi * 1.05]))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("frequency [Hz]")


def plot_transmissibility(result, ax=None, channels=None, label_prefix: str = "", **style):
    """Log-log |T| against frequency for each channel of a :class:`SweepResult`."""
    ax = _axes(ax)
    names = channels or [c for c in result.transmissibility if c != "base_z"]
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


def plot_sweep(result, ax=None):
    """``sweep.png``'s plot of a :class:`~seatmj.sweep.SweepResult`: |T| of every
    channel, the run in the title, unconverged points marked with a red x, the
    notes (:meth:`~seatmj.sweep.SweepResult.notes`) and suspect findings
    (:meth:`~seatmj.sweep.SweepResult.suspect`) written on the axes.  Returns the axes."""
    ax = _axes(ax)
    plot_transmissibility(result, ax=ax)
    names = list(result.transmissibility)
    suspect = result.suspect()
    c = result.config
    who = c.get("occupant") or f"{c.get('mass_kg')} kg"
    ax.set_title(
        f"{c.get('seat', '')} seat, {c.get('control', '')}, {who}, {c.get('amplitude_g', '')} g",
        fontsize=9,
    )
    bad = [i for i, p in enumerate(result.points) if not p.converged]
    for name in [n for n in names if n != "base_z"]:
        ax.plot(
            result.frequency_hz[bad],
            result.transmissibility[name][bad],
            "x",
            color="red",
            ms=9,
            mew=2,
            label="suspect point" if name == names[0] else None,
        )
    for k, note in enumerate(result.notes()):
        ax.text(
            0.01,
            0.99 - 0.05 * k,
            "NOTE: " + note.split(":")[0],
            transform=ax.transAxes,
            fontsize=7,
            color="0.3",
            va="top",
        )
    if suspect:
        ax.legend()
        ax.text(
            0.01,
            0.01,
            "SUSPECT (details in sweep.json 'suspect'):\n" + _short_sweep_suspect(result),
            transform=ax.transAxes,
            fontsize=7,
            color="red",
            va="bottom",
        )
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


def plot_crash(result, axes=None):
    """Stroke, forces and accelerations of a crash drop against time (3 stacked axes).

    The title gives the peak load factor and the DRI; suspect findings
    (:meth:`seatmj.crash.CrashSummary.suspect`) are written in red on the top axes.
    Returns the axes.
    """
    s = result.series
    summary = result.summary
    if axes is None:
        axes = _pyplot_axes(3, CRASH_FIGSIZE, sharex=True)
    t = 1e3 * s["time_s"]
    axes[0].plot(t, 1e3 * s["stroke_m"], label="stroke")
    if "spring_cap_travel_m" in s:
        axes[0].plot(t, 1e3 * s["spring_cap_travel_m"], label="spring-cap travel")
    avail = summary.available_stroke_m
    if avail:
        axes[0].axhline(1e3 * avail, color="0.5", ls="--", lw=0.8, label="available")
    axes[0].set_ylabel("stroke [mm]")
    axes[1].plot(t, 1e-3 * s["damper_force_n"], label="stroking force")
    axes[1].plot(t, 1e-3 * s["desired_force_n"], ls="--", label="desired")
    if np.any(s["lumbar_load_n"]):
        axes[1].plot(t, 1e-3 * s["lumbar_load_n"], label="lumbar load")
    axes[1].set_ylabel("force [kN]")
    axes[2].plot(t, s["floor_accel_m_s2"] / G, label="floor")
    axes[2].plot(t, s["seat_accel_m_s2"] / G, label="seat", lw=0.8)
    axes[2].set_ylabel("acceleration [g]")
    axes[2].set_xlabel("time [ms]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    load = summary.peak_load_factor_g
    peak = "end stop exhausted" if load is None else f"peak {load:.1f} g"
    axes[0].set_title(
        f"{result.config.get('seat')} seat, {result.config.get('control')}, "
        f"{result.config.get('occupant')}: {peak}, DRI {summary.dri:.1f}",
        fontsize=9,
    )
    suspect = summary.suspect()
    if suspect:
        axes[0].text(
            0.01,
            0.01,
            "SUSPECT (details in crash.json 'suspect'):\n"
            + "\n".join(n.split(":")[0] for n in suspect),
            transform=axes[0].transAxes,
            fontsize=7,
            color="red",
            va="bottom",
        )
    return axes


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
    matplotlib format string; default a solid line).  Returns the axes."""
    ax = _axes(ax)
    styles = styles or {}
    for label, result in results.items():
        s = result.series
        ax.plot(1e3 * s["time_s"], scale * s[column], styles.get(label, "-"), label=label)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel(ylabel or column)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend_fontsize)
    return ax


def plot_load_stroke(results, ax=None, legend_fontsize="small"):
    """Load-stroke profiles of several drops: the stroking force (damper and end
    stop) [kN] against the stroke [mm] of each :class:`~seatmj.crash.CrashResult`
    in ``results`` (label -> result).  Returns the axes."""
    ax = _axes(ax)
    for label, result in results.items():
        s = result.series
        ax.plot(1e3 * s["stroke_m"], 1e-3 * (s["damper_force_n"] + s["stop_force_n"]), label=label)
    ax.set_xlabel("stroke [mm]")
    ax.set_ylabel("stroking force [kN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend_fontsize)
    return ax


def plot_ride(result, axes=None, seat_channel: str | None = None):
    """A ride: floor and seat weighted accelerations against time, and their PSDs.

    Top: ``a_w(t)`` of the floor and of the seat channel over the assessed
    window.  Bottom: Welch PSDs (Hann, 50 % overlap, 0.25 Hz resolution or the
    window's) of the unweighted floor and seat accelerations, log-log.
    """
    if axes is None:
        axes = _pyplot_axes(2, RIDE_FIGSIZE)
    seat = seat_channel or result.summary["seat_channel"]
    w = result.assessed
    t = result.time_s[w]
    step = max(1, round(result.sample_rate_hz / 1000.0))  # draw at ~1 kHz
    for name, label in (("floor_z", "floor"), (seat, seat)):
        m = result.metrics[name]
        axes[0].plot(
            t[::step],
            result.weighted[name][w][::step],
            lw=0.6,
            label=f"{label} ({m['weighting']}): a_w = {m['a_w_m_s2']:.3f} m/s$^2$",
        )
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel("weighted acceleration [m/s$^2$]")
    fs = result.sample_rate_hz
    nper = min(t.size, round(4.0 * fs))
    top = 0.0
    for name, label in (("floor_z", "floor"), (seat, seat)):
        f, p = welch(result.accel[name][w], fs=fs, nperseg=nper)
        keep = (f >= 0.5) & (f <= 200.0)
        axes[1].loglog(f[keep], p[keep], lw=0.8, label=label)
        top = max(top, float(p[keep].max()))
    axes[1].set_ylim(top * 1e-7, top * 3)
    axes[1].xaxis.set_major_locator(FixedLocator([0.5, 1, 2, 5, 10, 20, 50, 100, 200]))
    axes[1].xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axes[1].xaxis.set_minor_formatter(NullFormatter())
    axes[1].set_xlabel("frequency [Hz]")
    axes[1].set_ylabel(f"PSD, Welch {fs / nper:g} Hz [(m/s$^2$)$^2$/Hz]")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
    c = result.config
    who = c.get("occupant") or f"{c.get('mass_kg')} kg"
    axes[0].set_title(
        f"{c.get('seat')} seat, {c.get('control')}, {who}, {c['excitation']['name']}: "
        f"SEAT {result.summary['seat_percent']:.0f} %, A(8) {result.summary['a8_m_s2']:.2f} m/s$^2$",
        fontsize=9,
    )
    return axes


def sweep_figure(result) -> Figure:
    """``sweep.png``: :func:`plot_sweep` on a new figure (no pyplot)."""
    fig = Figure(figsize=SWEEP_FIGSIZE)
    plot_sweep(result, ax=fig.subplots())
    return fig


def crash_figure(result) -> Figure:
    """``crash.png``: :func:`plot_crash` on a new figure (no pyplot)."""
    fig = Figure(figsize=CRASH_FIGSIZE)
    plot_crash(result, axes=fig.subplots(3, 1, sharex=True))
    return fig


def ride_figure(result) -> Figure:
    """``ride.png``: :func:`plot_ride` on a new figure (no pyplot)."""
    fig = Figure(figsize=RIDE_FIGSIZE)
    plot_ride(result, axes=fig.subplots(2, 1))
    return fig
