"""Published numbers seatmj is held against (docs/physics.md; Hiemenz 2007).

Each constant names the dissertation's figure, table or section.  Fractions
are reductions ``1 - T / T_reference``.
"""

ROTOR_1P_HZ = 4.3
"""SH-60 main rotor 1P [Hz] (docs/physics.md 4)."""
ROTOR_BLADES = 4
"""Main rotor blades: the blade-passage harmonic is 4P (docs/physics.md 4)."""
ROTOR_4P_HZ = ROTOR_BLADES * ROTOR_1P_HZ
"""4P [Hz]."""
ROTOR_8P_HZ = 2 * ROTOR_4P_HZ
"""8P [Hz]."""

# --- SDOF design (Chapter 2, docs/physics.md 4) ---
SDOF_95M_RESONANCE_HZ = 4.4
SDOF_PEAK_T = {0.15: 3.51, 1.0: 1.16}
"""Peak transmissibility at off-state damping ratio zeta."""

FIG_2_4_REDUCTION_4P = {
    # zeta: (no friction, 80 N friction); 95th male, 0.2 g, 17.2 Hz
    0.0: (0.93, 0.60),
    0.15: (0.89, 0.53),
    0.20: (0.86, 0.50),
    0.50: (0.71, 0.35),
    1.0: (0.45, 0.08),
}
FIG_2_4_FRICTION_N = 80.0

FIG_4_7_REDUCTION = {"4p": 0.77, "8p": 0.91}
"""SDOF skyhook prediction, 50th male, measured damper parameters (Fig. 4.7)."""

# --- Multibody vibration (Chapter 4, calibration case 50th male 0.2 g) ---
TABLE_4_1_CALIBRATION = {
    "4p_vertical": 0.61,
    "rocking_longitudinal": 0.85,
    "rocking_vertical": 0.80,
    "1p_vertical": -0.08,
    "skyhook_4p_attenuation": 0.77,
}

# --- Crash (Chapter 3, docs/physics.md 7) ---
VLEA_PEAK_LUMBAR_N = {"95m": 7570.0, "50m": 6405.0, "5f": 4137.0}
"""VLEA, no lag, severe pulse, the full available stroke: peak lumbar loads."""
LUMBAR_LIMIT_N = {"95m": 11271.0, "50m": 7161.0, "5f": 5698.0}
CONSTANT_YIELD_95M_SEVERE = {"stroke_m": 0.290, "peak_force_n": 13.3e3, "peak_lumbar_n": 6.7e3}
VPEA_STROKE_SAVING_M = 0.025
"""VPEA uses about 25 mm less stroke than VLEA for nearly the same lumbar loads."""
