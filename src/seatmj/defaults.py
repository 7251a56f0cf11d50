"""What a run uses unless told: the defaults the jobs and the CLI share, written once.

A light module (no MuJoCo, no numba) so that the CLI can build its parser from it.
"""

from __future__ import annotations

OCCUPANT = "50m"
"""Occupant preset of a run that names none: the 50th-percentile male, the
dissertation's calibration occupant (docs/physics.md 6)."""

SWEEP_AMPLITUDE_G = 0.2
"""Floor acceleration amplitude of a sweep [g]: the Table 4.1 calibration case's."""

TEST_STAND_CURRENT_A = 0.5
"""The constant-current law's coil current: the test stand's 0.5 A (docs/physics.md 4) [A]."""

HOOK_ZETA = 1.0
"""Damping ratio of the skyhook and groundhook gains, ``C = 2 zeta omega_n M`` (Eq. 4.5):
the dissertation's zeta_sky = 1 [-]."""

RIDE_DURATION_S = 60.0
"""Assessed duration of a ride run [s]."""

RIDE_SETTLE_S = 2.0
"""Unassessed start of a ride run (the seat's transient from rest) [s]."""

RIDE_EXPOSURE_H = 8.0
"""Daily exposure of A(8) and the daily VDV [h]: ISO 2631-1's reference day."""

RIDE_CSV_RATE_HZ = 1000.0
"""Sample rate of ride.csv [Hz]."""

CRASH_LAG_MS = 0.0
"""Lag on a crash law's desired force [ms]: none (Chapter 3's ideal device)."""
