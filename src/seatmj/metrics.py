"""Vibration metrics: single-bin DFT, transmissibility, analytic SDOF references."""

from __future__ import annotations

import numpy as np

from .errors import ParameterError


def single_bin_dft(x: np.ndarray, t: np.ndarray, frequency: float):
    """Complex amplitude of ``x`` at ``frequency`` [Hz] over the samples ``t`` [s].

    ``X = (2/N) sum_n (x_n - mean(x)) exp(-i 2 pi f t_n)``.  For a window of
    whole periods of a sine ``A sin(2 pi f t + p)``, ``|X| = A`` exactly; the
    mean is removed so a constant offset (gravity in a floor-frame
    accelerometer) cannot leak into the bin when the window is a fraction of
    a step away from whole periods.  ``x`` of shape ``(N,)`` gives a complex;
    ``(N, k)`` the ``k`` columns' amplitudes (one phase vector for all).
    """
    x = np.asarray(x, dtype=float)
    if x.shape[0] < 2:
        raise ParameterError("a DFT needs at least two samples")
    phase = np.exp(-2j * np.pi * frequency * np.asarray(t, dtype=float))
    if x.ndim == 1:
        return complex(2.0 / x.size * np.sum((x - x.mean()) * phase))
    return (2.0 / x.shape[0]) * np.einsum("i,ij->j", phase, x - x.mean(axis=0))


def sdof_transmissibility(frequency, natural_frequency: float, zeta: float):
    """Acceleration transmissibility of a linear viscous SDOF on a moving base.

    ``|T| = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2))``,
    ``r = f / f_n`` (e.g. Rao, *Mechanical Vibrations*, base excitation).
    """
    r = np.asarray(frequency, dtype=float) / natural_frequency
    num = 1.0 + (2.0 * zeta * r) ** 2
    return np.sqrt(num / ((1.0 - r * r) ** 2 + (2.0 * zeta * r) ** 2))


def sdof_peak_transmissibility(zeta: float) -> tuple[float, float]:
    """Peak of :func:`sdof_transmissibility` and its frequency ratio r.

    Closed form: ``r_peak^2 = (sqrt(1 + 8 zeta^2) - 1) / (4 zeta^2)``.
    """
    if not zeta > 0:
        raise ParameterError(f"zeta must be positive, got {zeta}")
    r = np.sqrt((np.sqrt(1.0 + 8.0 * zeta**2) - 1.0) / (4.0 * zeta**2))
    return float(sdof_transmissibility(r, 1.0, zeta)), float(r)


def reduction(value, reference):
    """Fractional reduction ``1 - value / reference`` (positive: better)."""
    return 1.0 - np.asarray(value, dtype=float) / np.asarray(reference, dtype=float)
