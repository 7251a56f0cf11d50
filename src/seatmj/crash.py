"""Crash drops: pulses, the MREA seat with the biodynamic occupant, the crash runner.

Pulses are the floor's upward acceleration (its deceleration while it is being
stopped); everything starts moving down at the sink rate with the floor, so in
the floor frame every body starts at rest and the pulse is the only input.
"""

from __future__ import annotations

import csv
import math
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import mujoco
import numpy as np

from . import kernel, laws
from .controllers import (
    ALPHA_VLEA,
    CRASH_CONTROLLERS,
    Cla,
    Controller,
    Passive,
    StrokeTarget,
)
from .criteria import PULSE_CFC, cfc_filter, dri, far_lumbar_pass
from .damper import MREA
from .errors import ParameterError, SeatmjError
from .excitation import HalfSinePulse, TabulatedPulse, TrapezoidalPulse, TriangularPulse
from .kernel import KernelPorts
from .models import Channel, Plant, compile_spec, load_spec, model_file
from .occupants import CUSHION_N_PER_M, CUSHION_N_S_PER_M, SEAT_STROKING_MASS_KG, get_occupant
from .simulation import Simulation, Trace
from .units import FT_PER_S, MM, N_S_PER_MM, G

AVAILABLE_STROKE_M = 292 * MM
"""Available crash stroke of the SH-60 seat: 11.5 in [m] (docs/physics.md 1)."""

FAR_TEST1_DELTA_V_M_S = 30.0 * FT_PER_S
"""14 CFR 27.562(b)(1) / 29.562(b)(1), test 1: velocity change of at least 30 ft/s [m/s]."""
FAR_TEST1_PEAK_TIME_S = 0.031
"""Test 1: the peak floor deceleration is reached within 0.031 s [s] (and is >= 30 g)."""
FAR_TEST1_STROKE_AXIS_DEG = 30.0
"""Test 1 cants the rotorcraft's longitudinal axis 60 deg to the impact velocity: the
velocity is 30 deg off the seat's vertical (stroke) axis [deg]."""
_FAR_AXIS = math.cos(math.radians(FAR_TEST1_STROKE_AXIS_DEG))

PULSES = {
    # name: (sink rate [m/s], peak [g]) -- docs/physics.md 6
    "severe": (12.8, 51.0),
    "medium": (30.0 * FT_PER_S, 30.0),
    "minor": (21.0 * FT_PER_S, 20.0),
    # the stroke-axis component of FAR test 1 (symmetric triangle, peak at 0.031 s:
    # 30.07 g along the impact vector, 30 ft/s), times cos 30 deg; see crash_pulse
    "far-29.562-test1": (
        FAR_TEST1_DELTA_V_M_S * _FAR_AXIS,
        FAR_TEST1_DELTA_V_M_S / FAR_TEST1_PEAK_TIME_S / G * _FAR_AXIS,
    ),
}

SHAPES = ("triangle", "half-sine", "trapezoid")
"""Shapes of a user pulse given by its sink rate and peak."""


def crash_pulse(name: str) -> TriangularPulse:
    """A preset triangular pulse (``severe``, ``medium``, ``minor``, ``far-29.562-test1``).

    ``far-29.562-test1`` is the component along the seat's stroke axis of the
    14 CFR 27.562 / 29.562 test 1 floor pulse, simplified: the regulation's minimum
    pulse (30 ft/s, peak reached at 0.031 s, at least 30 g) as a symmetric triangle
    with its peak at 0.031 s (30.07 g along the impact vector), times cos 30 deg =
    0.866 for the 60 deg cant (25.98 ft/s, 26.0 g along the stroke).  The
    longitudinal component (0.5 of the pulse) is not modelled, nor is the seat's
    attitude: the MREA seat's equations carry no gravity and the SH-60 seats keep
    1 g along the stroke (cos 30 deg g in the test).
    """
    try:
        sink, peak_g = PULSES[name]
    except KeyError:
        raise ParameterError(f"unknown pulse {name!r}; choose one of {', '.join(PULSES)}") from None
    return TriangularPulse(sink, peak_g * G)


MAX_PULSE_S = 2.0
"""Longest crash pulse accepted [s] (the presets last 51-64 ms): a duration and memory
budget (a drop holds ~1 MB of step data per simulated 10 ms)."""


def pulse_from_csv(path: Path, dt: float, cfc: float | None = PULSE_CFC) -> TabulatedPulse:
    """Read a pulse CSV with header ``time_s,accel_g`` (floor upward acceleration in g).

    A measured pulse carries noise: unless ``cfc`` is None the samples are filtered
    with the SAE J211 channel-frequency-class filter (default CFC 60, -3 dB at
    100 Hz; :func:`seatmj.criteria.cfc_filter`), which needs uniformly spaced times
    (to 0.1 % of the step) and at least 10 samples per 1.667 CFC period.  The
    filtered samples are then resampled linearly onto the run's step ``dt`` [s].
    """
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"pulse file not found: {path}")
    try:
        with path.open(newline="", encoding="utf-8-sig") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(f"cannot read pulse file {path}: {exc}") from None
    if not rows or [c.strip() for c in rows[0]] != ["time_s", "accel_g"]:
        raise ParameterError(f"pulse file {path} must start with the header 'time_s,accel_g'")
    try:
        data = np.array([[float(a), float(b)] for a, b in (r for r in rows[1:] if r)])
    except ValueError:
        raise ParameterError(f"pulse file {path} has a row that is not two numbers") from None
    if data.ndim != 2 or data.shape[0] < 2:
        raise ParameterError(f"pulse file {path} needs at least two data rows")
    if not np.all(np.isfinite(data)):
        raise ParameterError(f"pulse file {path} has non-finite values")
    time_s, accel = data[:, 0], data[:, 1] * G
    if np.any(np.diff(time_s) <= 0):
        raise ParameterError(f"pulse file {path}: times must increase strictly")
    span = float(np.ptp(time_s))
    if span > MAX_PULSE_S:
        raise ParameterError(f"pulse file {path} lasts {span:.3g} s; at most {MAX_PULSE_S:g} s")
    if cfc is not None:
        step = np.diff(time_s)
        if np.ptp(step) > 1e-3 * np.mean(step):
            raise ParameterError(
                f"pulse file {path} is not uniformly sampled: the CFC {cfc:g} filter needs "
                "equal time steps (or turn filtering off)"
            )
        try:
            accel = cfc_filter(accel, 1.0 / float(np.mean(step)), cfc)
        except ParameterError as exc:
            raise ParameterError(f"pulse file {path}: {exc}") from None
    return TabulatedPulse(time_s, accel, dt)


# --- biodynamic occupant (Table 1.1) -------------------------------------------

TABLE_1_1_BODY_MASS_KG = 88.9
"""Body mass the Table 1.1 segment masses represent (63.1 kg = 71 %) [kg]."""
TORSO_EQUIPMENT_KG = 11.0
HELMET_KG = 2.25


@dataclass(frozen=True)
class BiodynamicOccupant:
    """Lumped biodynamic occupant of Eqs. 1.5-1.14 with Table 1.1's values (SI).

    Masses M2-M5 (pelvis, upper torso, viscera, head) scale with body mass /
    88.9 kg; 11 kg of equipment ride the upper torso and a 2.25 kg helmet the
    head; stiffnesses do not scale (docs/physics.md 5).
    """

    body_mass_kg: float = TABLE_1_1_BODY_MASS_KG
    torso_equipment_kg: float = TORSO_EQUIPMENT_KG
    helmet_kg: float = HELMET_KG
    k2c: float = CUSHION_N_PER_M  # cushion [N/m]
    c2c: float = CUSHION_N_S_PER_M  # cushion [N s/m]
    k4: float = 2.84e3  # torso-viscera [N/m]
    k5: float = 202.3e3  # torso-head [N/m]
    zeta: tuple[float, float, float, float] = (0.25, 0.11, 0.5, 0.1)  # zeta2..zeta5
    k2_coef: float = 8.1075e7  # K2 = coef (z2 - z1)^2 [N/m^3]
    k3_poly: tuple[float, float, float] = (3.78e6, 1.09e7, -2.69e7)  # K3(d3) [N/m]
    k3_limit_m: float = 0.04
    k3_beyond: float = 77044.0
    unilateral: bool = True  # seat-occupant interface in compression only (lifts off)

    def __post_init__(self) -> None:
        if not self.body_mass_kg > 0:
            raise ParameterError(f"body mass must be positive, got {self.body_mass_kg} kg")
        if not self.k2c > 0:
            raise ParameterError(f"cushion stiffness must be positive, got {self.k2c} N/m")
        if not self.c2c > 0:
            raise ParameterError(f"cushion damping must be positive, got {self.c2c} N s/m")

    @property
    def masses(self) -> tuple[float, float, float, float]:
        s = self.body_mass_kg / TABLE_1_1_BODY_MASS_KG
        return (29.0 * s, 21.8 * s + self.torso_equipment_kg, 6.8 * s, 5.5 * s + self.helmet_kg)

    def userdata(self, dofs: tuple[int, int, int, int]) -> dict[int, float]:
        ud = {kernel.BIO: 1.0}
        for i, (dof, m) in enumerate(zip(dofs, self.masses, strict=True)):
            ud[kernel.BIO_DOF + i] = dof
            ud[kernel.BIO_M + i] = m
        ud.update({kernel.BIO_K2C: self.k2c, kernel.BIO_C2C: self.c2c})
        ud.update({kernel.BIO_K4: self.k4, kernel.BIO_K5: self.k5})
        for i, z in enumerate(self.zeta):
            ud[kernel.BIO_ZETA + i] = z
        ud[kernel.BIO_K2_COEF] = self.k2_coef
        for i, c in enumerate(self.k3_poly):
            ud[kernel.BIO_K3 + i] = c
        ud[kernel.BIO_K3_LIMIT] = self.k3_limit_m
        ud[kernel.BIO_K3_BEYOND] = self.k3_beyond
        ud[kernel.BIO_UNILATERAL] = 1.0 if self.unilateral else 0.0
        return ud


def interface_force_n(z1, w1, z2, w2, m2, k2c, c2c, k2_coef, zeta2) -> np.ndarray:
    """Force of the seat-pelvis element (tissue ``K2 = k2_coef d^2`` in series with
    the cushion ``k2c, c2c``) on the seat [N], compression negative, two-sided as
    Eq. 1.6 prints it: the readable twin of the kernel's, before the unilateral clip.
    ``z``/``w`` seat (1) and pelvis (2) positions [m] and velocities [m/s]."""
    d = np.asarray(z2, dtype=float) - np.asarray(z1, dtype=float)
    k2 = k2_coef * d * d
    c2 = 2.0 * zeta2 * np.sqrt(m2 * k2)
    k2t = np.divide(k2 * k2c, k2 + k2c, out=np.zeros_like(k2), where=k2 > 0)
    c2t = np.divide(c2 * c2c, c2 + c2c, out=np.zeros_like(c2), where=c2 > 0)
    return k2t * d + c2t * (np.asarray(w2) - np.asarray(w1))


@dataclass(frozen=True)
class EndStop:
    """Stroke end stop (Eq. 1.15): ``F = 8e4 d + 3.4e8 d^3`` beyond ``stroke_m``."""

    stroke_m: float = AVAILABLE_STROKE_M
    k1: float = 8.0e4
    k3: float = 3.4e8

    def __post_init__(self) -> None:
        if not self.stroke_m > 0:
            raise ParameterError(f"available stroke must be positive, got {self.stroke_m} m")

    def userdata(self) -> dict[int, float]:
        return {kernel.STOP_Z: self.stroke_m, kernel.STOP_K1: self.k1, kernel.STOP_K3: self.k3}

    def on_joint(self, model: mujoco.MjModel, joint: str, sign: float = -1.0) -> dict[int, float]:
        """The stop on its own slide ``joint`` (not the piston): stroke = ``sign`` x qpos."""
        j = model.joint(joint)
        ud = self.userdata()
        ud.update(
            {
                kernel.STOP_QPOS: float(j.qposadr[0]),
                kernel.STOP_DOF: float(j.dofadr[0]),
                kernel.STOP_REF: 0.0,
                kernel.STOP_SIGN: sign,
            }
        )
        return ud

    def force(self, over_m):
        """Stop force [N] at ``over_m`` [m] beyond the stroke (0 before it)."""
        d = np.maximum(np.asarray(over_m, dtype=float), 0.0)
        return self.k1 * d + self.k3 * d**3


END_STOP_BACKUP_M = 0.1
"""Beyond the Eq. 1.15 buffer the SH-60 FLEA keeps a rigid limit this far past the stroke
[m] (the buffer then carries ~350 kN: never reached by a crash pulse; if it is, the
summary says ``end_stop_exhausted`` and gives no load factor)."""


OCCUPANT_MODELS = ("biodynamic", "lumped")


def _or(value, default):
    """``value`` unless None (a job field left at its default), else ``default``."""
    return default if value is None else value


@dataclass(frozen=True)
class MreaSeat:
    """The MREA crash seat of Chapter 3.

    Attributes:
        occupant: occupant preset (sets the body mass for the M2-M5 scaling).
        occupant_model: ``biodynamic`` (five masses) or ``lumped`` (one rigid mass).
        stroke_m: available stroke [m] (end stop position).
        timestep_s: integration step [s].
        equipment: carry the 11 kg torso equipment and 2.25 kg helmet
            (docs/physics.md 5); False gives Table 1.1's bare body masses.
        body_mass_kg: body mass [kg] replacing the preset's (None: the preset's).
        cushion_n_per_m, cushion_n_s_per_m: the occupant's cushion K2c [N/m] and
            C2c [N s/m] (default Table 1.1's).  The stroke-target law keeps
            assuming Table 1.1's cushion: the seat cannot measure it.
        unilateral_cushion: the seat-occupant interface carries compression only
            (the occupant can lift off); False: the two-sided element as printed.
    """

    occupant: str = "50m"
    occupant_model: str = "biodynamic"
    stroke_m: float = AVAILABLE_STROKE_M
    timestep_s: float = 2e-5
    equipment: bool = True
    body_mass_kg: float | None = None
    cushion_n_per_m: float = CUSHION_N_PER_M
    cushion_n_s_per_m: float = CUSHION_N_S_PER_M
    unilateral_cushion: bool = True

    def __post_init__(self) -> None:
        get_occupant(self.occupant)
        _ = self.body  # validates the cushion
        if self.occupant_model not in OCCUPANT_MODELS:
            raise ParameterError(
                f"unknown occupant model {self.occupant_model!r}; choose one of {', '.join(OCCUPANT_MODELS)}"
            )
        if not self.stroke_m > 0:
            raise ParameterError(f"available stroke must be positive, got {self.stroke_m} m")
        if not self.timestep_s > 0:
            raise ParameterError(f"timestep must be positive, got {self.timestep_s} s")
        if self.body_mass_kg is not None and not self.body_mass_kg > 0:
            raise ParameterError(f"body mass must be positive, got {self.body_mass_kg} kg")
        if not self.cushion_n_per_m > 0:
            raise ParameterError(
                f"cushion stiffness must be positive, got {self.cushion_n_per_m} N/m"
            )
        if not self.cushion_n_s_per_m >= 0:
            raise ParameterError(
                f"cushion damping must be >= 0, got {self.cushion_n_s_per_m} N s/m"
            )

    @property
    def body(self) -> BiodynamicOccupant:
        mass = self.body_mass_kg or get_occupant(self.occupant).body_mass_kg
        torso, helmet = (TORSO_EQUIPMENT_KG, HELMET_KG) if self.equipment else (0.0, 0.0)
        return BiodynamicOccupant(
            mass,
            torso,
            helmet,
            k2c=self.cushion_n_per_m,
            c2c=self.cushion_n_s_per_m,
            unilateral=self.unilateral_cushion,
        )

    @property
    def seat_mass_kg(self) -> float:
        """Effective occupied seat mass M (seat + the four body masses) [kg]."""
        return SEAT_STROKING_MASS_KG + sum(self.body.masses)

    def build(self) -> Plant:
        path = model_file("mrea_seat.xml")
        spec = load_spec(path)
        spec.option.timestep = self.timestep_s
        names = ("pelvis", "upper_torso", "viscera", "head")
        if self.occupant_model == "biodynamic":
            for name, mass in zip(names, self.body.masses, strict=True):
                spec.body(name).mass = mass
        else:
            for name in names:
                spec.delete(spec.body(name))
            spec.body("seat").mass = self.seat_mass_kg
        model = compile_spec(spec, path)
        ports = KernelPorts.on_joint(model, "mrea_stroke", "mrea", stroke_sign=-1.0)
        extra = EndStop(self.stroke_m).userdata()
        if self.occupant_model == "biodynamic":
            dofs = tuple(
                int(model.joint(j).dofadr[0])
                for j in ("pelvis_z", "torso_z", "viscera_z", "head_z")
            )
            extra.update(self.body.userdata(dofs))
        return Plant(
            name="mrea",
            model=model,
            model_file=path,
            ports=ports,
            channels=(Channel("seat_z", "seat_acc", 2, absolute=True),),
            supported_mass_kg=self.seat_mass_kg,
            stiffness_n_per_m=1.0,
            qpos0=model.qpos0.copy(),
            userdata_extra=extra,
        )


# --- the SH-60 multibody seats under crash ------------------------------------------

HANDOVER_TOLERANCE_M = 0.5 * MM
"""The spring cap counts as bottomed within 0.5 mm of its stop."""


_BIO_SEGMENTS = (
    # name, joint, parent, position in the parent [m] (pelvis: relative to the CG
    # offset on the pan), half size of its visual box [m]
    ("pelvis", "pelvis_z", "seat_pan", (0.0, 0.0, 0.06), (0.12, 0.17, 0.06)),
    ("upper_torso", "torso_z", "pelvis", (0.0, 0.0, 0.26), (0.1, 0.18, 0.18)),
    ("viscera", "viscera_z", "upper_torso", (0.09, 0.0, -0.04), (0.04, 0.12, 0.1)),
    ("head", "head_z", "upper_torso", (0.0, 0.0, 0.32), (0.09, 0.08, 0.1)),
)


def _add_biodynamic_occupant(
    spec: mujoco.MjSpec, body: BiodynamicOccupant, cg_offset_x: float
) -> None:
    """Replace the lumped dead weight by the five-mass occupant on relative vertical slides."""
    spec.delete(spec.body("occupant"))
    for (name, joint, parent, pos, half), mass in zip(_BIO_SEGMENTS, body.masses, strict=True):
        p = list(pos)
        if name == "pelvis":
            p[0] += cg_offset_x
        b = spec.body(parent).add_body(name=name, pos=p, mass=mass, inertia=[0.05 * mass / 10] * 3)
        b.explicitinertial = True
        b.add_joint(name=joint, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0])
        b.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=list(half),
            contype=0,
            conaffinity=0,
            group=1,
            rgba=[0.75, 0.6, 0.45, 1.0],
        )


CRASH_HELD_JOINTS = ("seat_x", "seat_pitch", "crossbeam_pitch")
"""Vibration-model joints a drop holds fixed (see :func:`sh60_crash_plant`)."""


def sh60_crash_plant(
    variant: str,
    occupant: str = "50m",
    stroke_m: float | None = None,
    occupant_model: str = "lumped",
    params=None,
    gravity: bool = True,
) -> Plant:
    """The vibration model's seat (same MJCF) set up for a drop: the FLEA is the stroke.

    ``stroke_m`` moves the FLEA's end of stroke (default 292 mm, the file's).
    ``occupant_model='biodynamic'`` replaces the dead weight by the five-mass
    occupant (Eqs. 1.5-1.14) on a chain of relative slides from the seat pan.
    ``params`` overrides the seat's parameter set; ``gravity=False`` matches the
    gravity-free crash equations (tests).  The FLEA's stroke ends on the Eq. 1.15
    buffer (:class:`EndStop`), its rigid limit moved ``END_STOP_BACKUP_M`` beyond.
    """
    from .sh60 import SH60Seat, static_equilibrium

    if occupant_model not in OCCUPANT_MODELS:
        raise ParameterError(
            f"unknown occupant model {occupant_model!r}; choose one of {', '.join(OCCUPANT_MODELS)}"
        )
    from .sh60 import CALIBRATED, frictionless

    # issue 9: the rollers' Coulomb friction is a vibration-calibrated effective
    # coefficient; under crash loads it would add ~2 kN to the FLEA-dof reading
    # (qfrc_constraint) and is not validated there, so crash plants keep
    # frictionless rollers (the crash code's owner to revisit)
    seat = SH60Seat(variant, occupant=occupant, params=frictionless(params or CALIBRATED))
    spec = seat.spec()
    if not gravity:
        spec.option.gravity = [0.0, 0.0, 0.0]
    # A drop is the vertical problem of Chapter 3: the seat strokes on the FLEA.  The
    # fore-aft, pitch and crossbeam dofs of the vibration model are held (their joints
    # removed, so those bodies move with their parents): the roller mounts and the
    # crossbeam stiffness are estimates sized for vibration (128 kN/m, 4 mm of travel;
    # 20 kN m/rad), and under crash loads the CG-offset moment of a 10-20 kN stroking
    # force overwhelms them (seen: the seat ran 0.44 m forward and pitched 0.44 rad on
    # the severe pulse, with the rollers off the columns).  Crash rocking is not
    # modelled.
    for sensor in [s for s in spec.sensors if s.objname in CRASH_HELD_JOINTS]:
        spec.delete(sensor)  # their joint sensors go with them
    for name in CRASH_HELD_JOINTS:
        joint = spec.joint(name)
        if joint is not None:
            spec.delete(joint)
    flea = spec.joint("flea_stroke")
    if stroke_m is None:
        stroke_m = -float(flea.range[0])  # the file's end of stroke
    if not stroke_m > 0:
        raise ParameterError(f"available stroke must be positive, got {stroke_m} m")
    # the end of stroke is the Eq. 1.15 buffer (applied by the kernel), not a rigid
    # limit: the limit moves END_STOP_BACKUP_M beyond it
    flea.range = [-(stroke_m + END_STOP_BACKUP_M), flea.range[1]]
    bio = BiodynamicOccupant(get_occupant(occupant).body_mass_kg)
    if occupant_model == "biodynamic":
        offset = spec.body("occupant").pos[0]
        _add_biodynamic_occupant(spec, bio, offset)
    model = compile_spec(spec, model_file(f"sh60_{variant}.xml"))
    flea = model.joint("flea_stroke")
    # the ports of *this* model: the biodynamic occupant adds joints
    base = seat.plant(model, qpos0=model.qpos0.copy())
    ports = replace(base.ports, stroke_sign=-1.0, logged_dof=int(flea.dofadr[0]))
    mass = SEAT_STROKING_MASS_KG + seat.occupant_mass
    extra = EndStop(stroke_m).on_joint(model, "flea_stroke", sign=-1.0)
    if occupant_model == "biodynamic":
        dofs = tuple(
            int(model.joint(j).dofadr[0]) for j in ("pelvis_z", "torso_z", "viscera_z", "head_z")
        )
        extra.update(bio.userdata(dofs))
        extra[kernel.BIO] = kernel.BIO_CHAIN
        mass = SEAT_STROKING_MASS_KG + sum(bio.masses)
        qpos0 = static_equilibrium(model, ports=ports, extra=extra)
    else:
        qpos0 = static_equilibrium(model)
    return replace(base, ports=ports, supported_mass_kg=mass, qpos0=qpos0, userdata_extra=extra)


# --- crash controllers by name ----------------------------------------------------

CONSTANT_YIELD_N = laws.load_limiting.CONSTANT_YIELD_N


def build_crash_controller(
    name: str, seat: MreaSeat, cla_z: float | None = None, params=()
) -> Controller:
    """A Chapter 3 law (or the stroke-target law) by name for ``seat``, or a user's
    ``path/to/file.py:function`` with its ``(name, value)`` parameters."""
    if laws.is_custom_spec(name):
        return laws.custom(name, family=laws.CRASH, params=params)
    return laws.get(name, laws.CRASH).for_seat(seat, cla_z=cla_z)


STROKE_TARGET_FRACTION = laws.stroke_target.STROKE_TARGET_FRACTION


def stroke_target_for(
    seat: MreaSeat,
    fraction: float = STROKE_TARGET_FRACTION,
    weight_error: float = 0.0,
    cushion: tuple[float, float] | None = None,
) -> StrokeTarget:
    """The stroke-target law for ``seat`` (:meth:`seatmj.laws.StrokeTarget.for_seat`)."""
    return StrokeTarget.for_seat(
        seat, fraction=fraction, weight_error=weight_error, cushion=cushion
    )


# --- running a drop -----------------------------------------------------------------


@dataclass
class CrashResult:
    """A crash drop: per-step time series and the summary of the crash contract."""

    config: dict
    series: dict[str, np.ndarray] = field(repr=False)
    summary: dict
    stats: dict
    trace: Trace | None = field(default=None, repr=False)
    plant: Plant | None = field(default=None, repr=False)


def injury_risk(load_factor_g: float) -> float:
    """Spinal-injury risk from the stroking load factor [g] (fraction).

    Linear through the two anchor points the dissertation gives for U.S. Army
    aviators (docs/physics.md 7): about 0 % at 10 g and 20 % at 14.5 g,
    continued at the same slope and clipped to [0, 1].  An interpolation of
    two published points, not a validated injury model.
    """
    return float(np.clip(0.20 * (load_factor_g - 10.0) / (ALPHA_VLEA - 10.0), 0.0, 1.0))


def run_crash(
    plant: Plant,
    pulse,
    controller: Controller,
    damper: MREA,
    config: dict | None = None,
    settle_s: float = 0.15,
    max_extra_s: float = 1.0,
    faults=(),
    sensors=None,
) -> CrashResult:
    """Drop ``plant`` through ``pulse``: step until the pulse is over and the stroke has stopped.

    ``faults`` (seatmj.faults) and ``sensors`` (seatmj.sensors) act in the run; the
    summary lists every fault and fallback with its time.
    """
    sim = Simulation(plant, pulse, controller, damper, faults=faults, sensors=sensors)
    m = plant.model
    dt = m.opt.timestep
    chunk = max(1, round(0.01 / dt))
    traces: list[Trace] = []
    end = pulse.end_time
    t_start = sim.time
    t_wall = time.perf_counter()
    while True:
        traces.append(sim.step(chunk))
        t = sim.time
        dof = plant.ports.logged_dof if plant.ports.logged_dof >= 0 else plant.ports.piston_dof
        rate = sim.data.qvel[dof]
        if t > end + settle_s and abs(rate) < 0.01:
            break
        if t > end + max_extra_s:
            break
    wall = time.perf_counter() - t_wall
    trace = _concat(traces)
    series = crash_series(plant, trace)
    summary = summarize(plant, series, controller, pulse, trace)
    summary.update(sim.fault_report())
    stats = {
        "steps": sim.steps,
        "wall_s": sim.wall_s,
        "run_wall_s": wall,
        "timestep_s": dt,
        "model_file": str(plant.model_file),
        "simulated_s": sim.time - t_start,
    }
    return CrashResult(
        config=dict(config or {}),
        series=series,
        summary=summary,
        stats=stats,
        trace=trace,
        plant=plant,
    )


def _concat(traces: list[Trace]) -> Trace:
    return Trace(
        time=np.concatenate([t.time for t in traces]),
        qpos=np.concatenate([t.qpos for t in traces]),
        qvel=np.concatenate([t.qvel for t in traces]),
        sensordata=np.concatenate([t.sensordata for t in traces]),
        log=np.concatenate([t.log for t in traces]),
    )


def crash_series(plant: Plant, trace: Trace) -> dict[str, np.ndarray]:
    """The crash CSV's columns from a trace (SI; accelerations absolute)."""
    if plant.name in ("unmodified", "retrofit"):
        return _sh60_series(plant, trace)
    p = plant.ports
    a0 = trace.column("floor_accel")
    seat_acc = trace.sensordata[:, plant.channel_index(plant.channels[0])] + a0
    stroke = p.stroke_sign * trace.qpos[:, p.piston_qpos]
    rate = p.stroke_sign * trace.qvel[:, p.piston_dof]
    damper = trace.column("damper_force")
    stop = trace.column("stop_force")
    desired = trace.column("desired_force")
    return {
        "time_s": trace.time,
        "floor_accel_m_s2": a0,
        "floor_vel_m_s": trace.column("floor_vel"),
        "seat_accel_m_s2": seat_acc,
        "stroke_m": stroke,
        "stroke_rate_m_s": rate,
        # stroking force: what resists the compression (damper + end stop), >= 0
        "damper_force_n": p.stroke_sign * damper,
        "desired_force_n": np.abs(desired),
        "yield_force_n": trace.column("current"),
        "stop_force_n": stop,
        "lumbar_load_n": trace.column("lumbar_load"),
    }


def _sh60_series(plant: Plant, trace: Trace) -> dict[str, np.ndarray]:
    m = plant.model
    a0 = trace.column("floor_accel")
    flea = m.joint("flea_stroke")
    stroke = -(trace.qpos[:, flea.qposadr[0]] - plant.qpos0[flea.qposadr[0]])
    rate = -trace.qvel[:, flea.dofadr[0]]
    # the FLEA's force: its friction + limit rows; the log holds the previous step's
    flea_force = np.empty_like(a0)
    flea_force[:-1] = trace.column("constraint_force")[1:]
    flea_force[-1] = flea_force[-2]
    series = {
        "time_s": trace.time,
        "floor_accel_m_s2": a0,
        "floor_vel_m_s": trace.column("floor_vel"),
        "seat_accel_m_s2": trace.sensordata[:, m.sensor("rear_pan_acc").adr[0] + 2] + a0,
        "stroke_m": stroke,
        "stroke_rate_m_s": rate,
        "damper_force_n": flea_force,  # the FLEA carries the stroking load
        "desired_force_n": np.full_like(a0, m.dof_frictionloss[flea.dofadr[0]]),
        "stop_force_n": trace.column("stop_force"),
        "lumbar_load_n": trace.column("lumbar_load"),
        "mr_damper_force_n": -trace.column("damper_force"),
    }
    if plant.name == "retrofit":
        cap = m.joint("suspension_stroke")
        q = trace.qpos[:, cap.qposadr[0]]
        series["spring_cap_travel_m"] = -(q - plant.qpos0[cap.qposadr[0]])
        series["spring_cap_rate_m_s"] = -trace.qvel[:, cap.dofadr[0]]
        series["spring_cap_bottomed"] = (q <= m.jnt_range[cap.id][0] + HANDOVER_TOLERANCE_M).astype(
            float
        )
    return series


def seat_crash_accel(plant: Plant, s: dict[str, np.ndarray]) -> np.ndarray:
    """The seat pan's vertical acceleration due to the crash [m/s^2]: the series' value
    less the +1 g an accelerometer reads at rest when the model carries gravity."""
    return s["seat_accel_m_s2"] + plant.model.opt.gravity[2]


def interface_force(plant: Plant, trace: Trace) -> np.ndarray | None:
    """Two-sided force of the seat-occupant element on the seat [N] (compression < 0)
    from a trace of a biodynamic plant; None without the biodynamic occupant."""
    ud = plant.userdata_extra
    if ud.get(kernel.BIO, 0.0) <= 0:
        return None
    coef = (ud[kernel.BIO_M], ud[kernel.BIO_K2C], ud[kernel.BIO_C2C])
    coef += (ud[kernel.BIO_K2_COEF], ud[kernel.BIO_ZETA])
    pelvis = int(ud[kernel.BIO_DOF])  # slide dofs: qpos and qvel share the index
    z2, w2 = trace.qpos[:, pelvis], trace.qvel[:, pelvis]
    if ud[kernel.BIO] == kernel.BIO_CHAIN:  # the pelvis slides on the seat pan
        return interface_force_n(0.0, 0.0, z2, w2, *coef)
    p = plant.ports
    z1, w1 = trace.qpos[:, p.piston_qpos], trace.qvel[:, p.piston_dof]
    return interface_force_n(z1, w1, z2, w2, *coef)


def summarize(
    plant: Plant, s: dict[str, np.ndarray], controller: Controller, pulse, trace=None
) -> dict:
    mass = plant.supported_mass_kg
    stroking_force = s["damper_force_n"] + s["stop_force_n"]
    stroke_used = float(np.max(s["stroke_m"]))
    stop_z = float(plant.userdata_extra.get(kernel.STOP_Z, math.nan))
    exhausted = False
    if plant.name in ("unmodified", "retrofit"):
        flea = plant.model.joint("flea_stroke")
        q0 = plant.qpos0[flea.qposadr[0]]
        available = float(stop_z + q0)  # the FLEA's stroke is counted from the rest
        limit = float(-plant.model.jnt_range[flea.id][0] + q0)
        exhausted = bool(stroke_used >= limit - HANDOVER_TOLERANCE_M)
    else:
        available = stop_z
    on_stop = np.flatnonzero(s["stop_force_n"] > 0.0)
    bottomed = bool(on_stop.size)
    # the stroking rate as the seat reaches the buffer (the step before it touches)
    bottoming_speed = float(s["stroke_rate_m_s"][max(on_stop[0] - 1, 0)]) if bottomed else None
    peak_force = float(np.max(stroking_force))
    # past the buffer a rigid limit would make an impulse, not a load: no load factor
    load_factor = None if exhausted else peak_force / (mass * G)
    bio = plant.userdata_extra.get(kernel.BIO, 0.0) > 0
    lumbar = float(np.max(s["lumbar_load_n"])) if bio else None
    t = s["time_s"]
    iface = interface_force(plant, trace) if (bio and trace is not None) else None
    unilateral = bio and plant.userdata_extra.get(kernel.BIO_UNILATERAL, 0.0) > 0
    summary = {
        "stroke_used_m": stroke_used,
        "available_stroke_m": available,
        "bottomed_out": bottomed,
        "bottoming_speed_m_s": bottoming_speed,
        "end_stop_exhausted": exhausted,
        "peak_load_factor_g": load_factor,
        "peak_seat_accel_g": float(np.max(np.abs(s["seat_accel_m_s2"])) / G),
        "dri": dri(t, seat_crash_accel(plant, s)),
        "peak_lumbar_load_n": lumbar,
        "far_lumbar_pass": far_lumbar_pass(lumbar),
        "peak_lumbar_tension_n": max(0.0, -float(np.min(s["lumbar_load_n"]))) if bio else None,
        # the seat-occupant interface: 0 when it carries compression only
        "peak_interface_tension_n": (
            None if iface is None else (0.0 if unilateral else max(0.0, float(np.max(iface))))
        ),
        "peak_damper_force_n": float(np.max(np.abs(s["damper_force_n"]))),
        "peak_tracking_error": None,
        "rms_tracking_error": None,
        "handover_time_s": None,
        "handover_floor_accel_g": None,
        "handover_speed_m_s": None,
        "injury_risk": None if load_factor is None else injury_risk(load_factor),
        "effective_seat_mass_kg": mass,
        "pulse": {
            "sink_rate_m_s": pulse.sink_rate,
            "peak_g": pulse.peak / G,
            "end_time_s": pulse.end_time,
        },
    }
    if "spring_cap_bottomed" in s:
        hit = np.flatnonzero(s["spring_cap_bottomed"] > 0)
        if hit.size:
            summary["handover_time_s"] = float(s["time_s"][hit[0]])
            summary["handover_floor_accel_g"] = float(s["floor_accel_m_s2"][hit[0]] / G)
            # the caps' speed towards the column tops as they arrive (the step before)
            summary["handover_speed_m_s"] = float(s["spring_cap_rate_m_s"][max(hit[0] - 1, 0)])
    if controller.name in ("vlea", "vpea", "cla", "stroke-target"):
        window = s["stroke_rate_m_s"] > 0.05  # stroking
        want = s["desired_force_n"][window]
        got = s["damper_force_n"][window]
        if want.size and np.max(want) > 0:
            # fractions of the law's peak desired load: VLEA's constant load limit (the
            # published lag figures), and no division by a near-zero demand (a law that
            # asks for nothing while the MREA's viscous floor acts)
            err = (got - want) / np.max(want)
            summary["peak_tracking_error"] = float(np.max(np.abs(err)))
            summary["rms_tracking_error"] = float(np.sqrt(np.mean(err**2)))
    return summary


def crash_config(seat: MreaSeat, controller: Controller, damper: MREA, pulse_desc: dict) -> dict:
    return {
        "seat": "mrea",
        "occupant": seat.occupant,
        "occupant_model": seat.occupant_model,
        "available_stroke_m": seat.stroke_m,
        "control": controller.name,
        "controller_params": list(controller.params()),
        "damper": {
            k: (None if isinstance(v, float) and math.isinf(v) else v)
            for k, v in asdict(damper).items()
        },
        "pulse": pulse_desc,
        "timestep_s": seat.timestep_s,
    }


def tune_cla_gain(
    seat: MreaSeat,
    damper: MREA,
    pulse: TriangularPulse | None = None,
    target_fraction: float = 0.95,
) -> float:
    """Z [1/m] so the CLA seat uses ``target_fraction`` of the stroke on ``pulse`` (severe).

    Stroke decreases monotonically with Z; found by bracketing and bisection
    on the simulated stroke (each evaluation is one drop).
    """
    from scipy.optimize import brentq

    pulse = pulse or crash_pulse("severe")
    plant = seat.build()
    target = target_fraction * seat.stroke_m

    def excess(log_z: float) -> float:
        ctl = Cla.for_mass(seat.seat_mass_kg, math.exp(log_z))
        return run_crash(plant, pulse, ctl, damper).summary["stroke_used_m"] - target

    lo, hi = math.log(0.5), math.log(200.0)
    f_lo, f_hi = excess(lo), excess(hi)
    if f_lo < 0:
        return math.exp(lo)  # even a tiny gain uses less than the target
    if f_hi > 0:
        raise SeatmjError("no CLA gain up to Z = 200 /m keeps the stroke below the target")
    return math.exp(brentq(excess, lo, hi, xtol=1e-3))


# --- the job the CLI and experiments describe ----------------------------------------

SEATS = ("mrea", "retrofit", "unmodified")


@dataclass(frozen=True)
class CrashJob:
    """A crash drop as the user describes it (SI, published units converted at the edge).

    Attributes:
        seat: ``mrea``, ``retrofit`` or ``unmodified``.
        control: crash law for the MREA (``CRASH_CONTROLLERS``), or a vibration
            law for the retrofit's MR damper (``off`` default); none for the
            unmodified seat.
        occupant: occupant preset.
        occupant_model: ``biodynamic`` or ``lumped`` (default: biodynamic on the
            MREA seat, lumped on the SH-60 seats).
        pulse: preset name, or None with ``sink_rate``/``peak_g`` or ``pulse_file``.
        sink_rate: user pulse sink rate [m/s].
        peak_g: user pulse peak [g].
        pulse_file: CSV with ``time_s,accel_g``.
        shape: shape of a ``sink_rate``/``peak_g`` pulse (``SHAPES``).
        pulse_cfc: SAE J211 filter class applied to a pulse file (None: unfiltered).
        tau_ms: lag on the desired force [ms].
        stroke_m: available stroke [m].
        cla_z: CLA gain Z [1/m]; None: tuned so the severe pulse uses 95 % of the stroke.
        control_params: a user's law's ``(name, value)`` parameters, in order.
        faults: :class:`seatmj.faults.Fault` s of the drop.
        sensors: ``ideal`` or ``realistic`` (seatmj.sensors).
        sensor_seed: noise seed of the realistic sensors.
        body_mass_kg: MREA seat: body mass [kg] replacing the preset's (the
            preset then only names the case); None: the preset's.
        mrea_cp_n_s_per_mm: MREA seat: the MREA's post-yield (viscous) damping
            for the seat [N s/mm]; None: 2.5 (docs/physics.md 1).
        mrea_fy_max_n: MREA seat: the largest yield force [N]; None: ``MREA``'s
            default (20 kN).
        cushion_n_per_m, cushion_n_s_per_m: MREA seat, biodynamic occupant:
            the cushion K2c [N/m], C2c [N s/m]; None: Table 1.1's.
    """

    seat: str = "mrea"
    control: str | None = None
    occupant: str = "50m"
    occupant_model: str | None = None
    pulse: str | None = "severe"
    sink_rate: float | None = None
    peak_g: float | None = None
    pulse_file: str | None = None
    shape: str | None = None
    pulse_cfc: float | None = PULSE_CFC
    tau_ms: float = 0.0
    stroke_m: float = AVAILABLE_STROKE_M
    cla_z: float | None = None
    control_params: tuple = ()
    faults: tuple = ()
    sensors: str = "ideal"
    sensor_seed: int = 0
    body_mass_kg: float | None = None
    mrea_cp_n_s_per_mm: float | None = None
    mrea_fy_max_n: float | None = None
    cushion_n_per_m: float | None = None
    cushion_n_s_per_m: float | None = None

    def __post_init__(self) -> None:
        from .faults import check_faults
        from .sensors import sensor_model

        check_faults(self.faults)
        sensor_model(self.sensors, self.sensor_seed)
        for name in ("sink_rate", "peak_g", "tau_ms", "stroke_m", "cla_z"):
            value = getattr(self, name)
            if value is not None and not math.isfinite(value):
                raise ParameterError(f"{name} must be finite, got {value}")
        if self.sink_rate is not None and self.peak_g is not None and self.peak_g > 0:
            duration = 2.0 * self.sink_rate / (self.peak_g * G)
            if duration > MAX_PULSE_S:
                raise ParameterError(
                    f"a {self.sink_rate:g} m/s, {self.peak_g:g} g pulse lasts {duration:.3g} s; "
                    f"at most {MAX_PULSE_S:g} s"
                )
        if self.seat not in SEATS:
            raise ParameterError(f"unknown seat {self.seat!r}; choose one of {', '.join(SEATS)}")
        get_occupant(self.occupant)
        model = self.occupant_model or ("biodynamic" if self.seat == "mrea" else "lumped")
        if model not in OCCUPANT_MODELS:
            raise ParameterError(
                f"unknown occupant model {model!r}; choose one of {', '.join(OCCUPANT_MODELS)}"
            )
        sources = sum(x is not None for x in (self.pulse, self.pulse_file)) + (
            self.sink_rate is not None or self.peak_g is not None
        )
        if sources != 1:
            raise ParameterError(
                "give exactly one pulse: a preset, --sink-rate with --peak-g, or --pulse-file"
            )
        if self.pulse is not None and self.pulse not in PULSES:
            raise ParameterError(f"unknown pulse {self.pulse!r}; choose one of {', '.join(PULSES)}")
        if (self.sink_rate is None) != (self.peak_g is None):
            raise ParameterError("a user pulse needs both --sink-rate and --peak-g")
        if self.sink_rate is not None and not self.sink_rate > 0:
            raise ParameterError(f"sink rate must be positive, got {self.sink_rate} m/s")
        if self.peak_g is not None and not self.peak_g > 0:
            raise ParameterError(f"pulse peak must be positive, got {self.peak_g} g")
        if self.shape is not None:
            if self.shape not in SHAPES:
                raise ParameterError(
                    f"unknown pulse shape {self.shape!r}; choose one of {', '.join(SHAPES)}"
                )
            if self.sink_rate is None:
                raise ParameterError("--shape applies to a --sink-rate/--peak-g pulse only")
        if self.pulse_cfc is not None and not self.pulse_cfc > 0:
            raise ParameterError(f"pulse CFC must be positive, got {self.pulse_cfc}")
        if not self.tau_ms >= 0:
            raise ParameterError(f"lag tau must be >= 0 ms, got {self.tau_ms}")
        if not self.stroke_m > 0:
            raise ParameterError(f"available stroke must be positive, got {self.stroke_m} m")
        from .controllers import VIBRATION_CONTROLLERS

        if laws.is_custom_spec(self.control) and self.seat != "unmodified":
            family = laws.CRASH if self.seat == "mrea" else laws.VIBRATION
            laws.custom(self.control, family=family, params=self.control_params)
        elif self.control_params:
            raise ParameterError(
                "--control-param applies only to a user's law (--control path/to/file.py:function)"
            )
        elif self.seat == "mrea" and self.control not in (None, *CRASH_CONTROLLERS):
            raise ParameterError(
                f"unknown crash control {self.control!r}; choose one of {', '.join(CRASH_CONTROLLERS)}"
            )
        elif self.seat == "retrofit" and self.control not in (None, *VIBRATION_CONTROLLERS):
            raise ParameterError(
                f"the retrofit's MR damper takes {', '.join(VIBRATION_CONTROLLERS)}; "
                "the crash laws drive the MREA seat (--seat mrea)"
            )
        if self.seat == "unmodified" and self.control is not None:
            raise ParameterError(
                "the unmodified seat has no controllable damper: it takes no --control"
            )
        if self.cla_z is not None and not self.cla_z > 0:
            raise ParameterError(f"CLA gain Z must be positive, got {self.cla_z}")
        mrea_only = ("body_mass_kg", "mrea_cp_n_s_per_mm", "mrea_fy_max_n")
        mrea_only += ("cushion_n_per_m", "cushion_n_s_per_m")
        for name in mrea_only:
            value = getattr(self, name)
            if value is None:
                continue
            if self.seat != "mrea":
                raise ParameterError(f"{name} applies to the MREA seat only (--seat mrea)")
            if not (
                value >= 0 if name in ("mrea_cp_n_s_per_mm", "cushion_n_s_per_m") else value > 0
            ):
                raise ParameterError(f"{name} must be positive, got {value}")

    @property
    def model(self) -> str:
        return self.occupant_model or ("biodynamic" if self.seat == "mrea" else "lumped")

    @property
    def control_name(self) -> str:
        if self.seat == "mrea":
            return self.control or "vlea"
        return self.control or "off"


def make_pulse(job: CrashJob, dt: float):
    if job.pulse is not None:
        return crash_pulse(job.pulse), {
            "preset": job.pulse,
            **dict(zip(("sink_rate_m_s", "peak_g"), PULSES[job.pulse], strict=True)),
        }
    if job.pulse_file is not None:
        pulse = pulse_from_csv(Path(job.pulse_file), dt, job.pulse_cfc)
        return pulse, {"file": str(job.pulse_file), "cfc": job.pulse_cfc}
    desc = {"sink_rate_m_s": job.sink_rate, "peak_g": job.peak_g, "shape": job.shape or "triangle"}
    return shaped_pulse(job.shape or "triangle", job.sink_rate, job.peak_g * G, dt), desc


def shaped_pulse(shape: str, sink_rate: float, peak: float, dt: float):
    """A pulse of ``shape`` (``SHAPES``) stopping ``sink_rate`` [m/s] at peak ``peak``
    [m/s^2]; the sampled shapes are sampled every ``dt`` [s]."""
    if shape == "triangle":
        return TriangularPulse(sink_rate, peak)
    if shape == "half-sine":
        return HalfSinePulse(sink_rate, peak, dt)
    if shape == "trapezoid":
        return TrapezoidalPulse(sink_rate, peak, dt)
    raise ParameterError(f"unknown pulse shape {shape!r}; choose one of {', '.join(SHAPES)}")


def run_crash_job(job: CrashJob, plants: dict | None = None) -> CrashResult:
    """Build the seat, pulse, controller and damper of ``job`` and drop it.

    ``plants``: a cache of built seats keyed by their build inputs (a study's
    worker reuses its seats across cases; a run never changes its plant).
    """
    from .controllers import FieldOff
    from .damper import MRDamper
    from .runners import build_controller

    def plant_for(key, build):
        if plants is None:
            return build()
        if key not in plants:
            plants[key] = build()
        return plants[key]

    tau = job.tau_ms * 1e-3
    if job.seat == "mrea":
        seat = MreaSeat(
            job.occupant,
            job.model,
            job.stroke_m,
            body_mass_kg=job.body_mass_kg,
            cushion_n_per_m=_or(job.cushion_n_per_m, CUSHION_N_PER_M),
            cushion_n_s_per_m=_or(job.cushion_n_s_per_m, CUSHION_N_S_PER_M),
        )
        plant = plant_for(seat, seat.build)
        mrea = {"tau_s": tau}
        if job.mrea_cp_n_s_per_mm is not None:
            mrea["cp"] = job.mrea_cp_n_s_per_mm * N_S_PER_MM
        if job.mrea_fy_max_n is not None:
            mrea["fy_max_n"] = job.mrea_fy_max_n
        damper = MREA(**mrea)
        pulse, desc = make_pulse(job, plant.model.opt.timestep)
        z = job.cla_z
        if job.control_name == "cla" and z is None:
            z = tune_cla_gain(seat, damper)
        controller = build_crash_controller(job.control_name, seat, z, job.control_params)
        config = crash_config(seat, controller, damper, desc)
        config["body_mass_kg"] = seat.body.body_mass_kg
        config["cushion"] = {"k2c_n_per_m": seat.body.k2c, "c2c_n_s_per_m": seat.body.c2c}
        if z is not None:
            config["cla_z"] = z
    else:
        plant = plant_for(
            (job.seat, job.occupant, job.stroke_m, job.model),
            lambda: sh60_crash_plant(job.seat, job.occupant, job.stroke_m, job.model),
        )
        damper = MRDamper(tau_s=tau)
        pulse, desc = make_pulse(job, plant.model.opt.timestep)
        controller = (
            FieldOff()
            if job.seat == "unmodified"
            else build_controller(job.control_name, plant, params=job.control_params)
        )
        config = {
            "seat": job.seat,
            "occupant": job.occupant,
            "occupant_model": job.model,
            "available_stroke_m": job.stroke_m,
            "control": controller.name,
            "pulse": desc,
            "timestep_s": plant.model.opt.timestep,
            "flea_load_n": float(
                plant.model.dof_frictionloss[plant.model.joint("flea_stroke").dofadr[0]]
            ),
        }
    if job.control_params:
        config["controller_params"] = [v for _, v in job.control_params]
        config["controller_param_names"] = [n for n, _ in job.control_params]
    config["tau_ms"] = job.tau_ms
    from .sensors import sensor_model

    sensors = sensor_model(job.sensors, job.sensor_seed)
    config["faults"] = [f.to_dict() for f in job.faults]
    config["sensors"] = sensors.to_dict()
    return run_crash(
        plant, pulse, controller, damper, config=config, faults=job.faults, sensors=sensors
    )


def write_crash(result: CrashResult, out_dir: Path, plot: bool = True) -> dict[str, Path]:
    """Write ``crash.csv``, ``crash.png`` and, last, ``crash.json``."""
    from .io import prepare_output_dir, save_figure, write_csv, write_json

    out = prepare_output_dir(out_dir, "crash.json")
    names = list(result.series)
    paths = {"csv": write_csv(out / "crash.csv", names, [result.series[n] for n in names])}
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from .plotting import plot_crash

        fig = plot_crash(result)
        paths["png"] = save_figure(fig, out / "crash.png")
        plt.close(fig)
    payload = {"config": result.config, **result.summary, "stats": result.stats}
    paths["json"] = write_json(out / "crash.json", payload)
    return paths


# --- the stroke-target law off its design point --------------------------------------

NOISE_SAMPLE_RATE_HZ = 10_000.0
"""Sample rate of the synthetic noisy pulse (a typical crash-test record) [Hz]."""
NOISE_RMS_FRACTION = 0.2
"""White-noise RMS of the synthetic noisy pulse, as a fraction of its peak."""

PERTURBATIONS = (
    "half-sine",
    "trapezoid",
    "noisy",
    "weight+10%",
    "weight-10%",
    "cushion x2",
    "cushion x0.5",
)
"""Off-design conditions of the stroke-target robustness grid (one at a time)."""


def noisy_triangle_pulse(
    sink_rate: float,
    peak: float,
    dt: float,
    rms_fraction: float = NOISE_RMS_FRACTION,
    seed: int = 0,
    cfc: float | None = PULSE_CFC,
) -> TabulatedPulse:
    """A triangular pulse (``sink_rate`` [m/s], ``peak`` [m/s^2]) sampled at 10 kHz with
    white noise of ``rms_fraction`` x peak (seeded), then read as a pulse file is:
    CFC-filtered (default CFC 60) and resampled onto ``dt`` [s]."""
    from .excitation import triangular_pulse_acceleration

    duration = 2.0 * sink_rate / peak
    t = np.arange(-0.01, duration + 0.05, 1.0 / NOISE_SAMPLE_RATE_HZ)
    rng = np.random.default_rng(seed)
    a = triangular_pulse_acceleration(t, peak, duration) + rng.normal(
        0.0, rms_fraction * peak, t.size
    )
    if cfc is not None:
        a = cfc_filter(a, NOISE_SAMPLE_RATE_HZ, cfc)
    return TabulatedPulse(t, a, dt)


@dataclass(frozen=True)
class RobustnessCase:
    """One stroke-target drop off its design point, beside the unpowered MREA's."""

    occupant: str
    pulse: str
    perturbation: str
    stroke_m: float
    bottomed: bool
    open_stroke_m: float
    passive_bottomed: bool
    peak_lumbar_n: float
    dri: float
    bottoming_speed_m_s: float | None = None

    @property
    def stroke_fraction(self) -> float:
        """Stroke used over the stroke open to the law (the unpowered MREA's, at most the
        available stroke)."""
        return self.stroke_m / self.open_stroke_m

    @property
    def passes(self) -> bool:
        """Never bottoms where the unpowered MREA does not; uses >= 85 % of the open stroke."""
        return (self.passive_bottomed or not self.bottomed) and self.stroke_fraction >= 0.85


PULSE_VARIANTS = ("triangle", "half-sine", "trapezoid", "noisy")
"""Pulses of the off-design drops: the design triangle, two other shapes, a noisy triangle."""


def stroke_target_off_design(
    occupant: str,
    pulse_name: str,
    pulse_variant: str = "triangle",
    weight_error: float = 0.0,
    cushion_scale: float = 1.0,
    damper: MREA | None = None,
) -> RobustnessCase:
    """Drop the MREA seat with the stroke-target law off its design point, beside the
    unpowered MREA on the same drop.

    ``pulse_variant`` (``PULSE_VARIANTS``) reshapes the preset ``pulse_name`` (same
    sink rate and peak) or makes it noisy (:func:`noisy_triangle_pulse`);
    ``weight_error`` is the law's weight estimate's relative error; ``cushion_scale``
    scales the seat's real cushion (stiffness and damping) while the law keeps
    Table 1.1's.
    """
    if pulse_variant not in PULSE_VARIANTS:
        raise ParameterError(
            f"unknown pulse variant {pulse_variant!r}; choose one of {', '.join(PULSE_VARIANTS)}"
        )
    if not cushion_scale > 0:
        raise ParameterError(f"cushion scale must be positive, got {cushion_scale}")
    damper = damper or MREA()
    nominal = MreaSeat(occupant)
    seat = MreaSeat(
        occupant,
        cushion_n_per_m=cushion_scale * nominal.cushion_n_per_m,
        cushion_n_s_per_m=cushion_scale * nominal.cushion_n_s_per_m,
    )
    sink, peak_g = PULSES[pulse_name]
    dt = seat.timestep_s
    if pulse_variant == "noisy":
        pulse = noisy_triangle_pulse(sink, peak_g * G, dt)
    else:
        pulse = shaped_pulse(pulse_variant, sink, peak_g * G, dt)
    law = stroke_target_for(
        seat,
        weight_error=weight_error,
        cushion=(nominal.cushion_n_per_m, nominal.cushion_n_s_per_m),
    )
    plant = seat.build()
    r = run_crash(plant, pulse, law, damper).summary
    passive = run_crash(plant, pulse, Passive(), damper).summary
    label = f"{pulse_variant}, weight {100 * weight_error:+.0f} %, cushion x{cushion_scale:g}"
    return RobustnessCase(
        occupant,
        pulse_name,
        label,
        r["stroke_used_m"],
        r["bottomed_out"],
        min(seat.stroke_m, passive["stroke_used_m"]),
        passive["bottomed_out"],
        r["peak_lumbar_load_n"],
        r["dri"],
        r["bottoming_speed_m_s"],
    )


_PERTURBATION_ARGS = {
    "half-sine": ("half-sine", 0.0, 1.0),
    "trapezoid": ("trapezoid", 0.0, 1.0),
    "noisy": ("noisy", 0.0, 1.0),
    "weight+10%": ("triangle", 0.1, 1.0),
    "weight-10%": ("triangle", -0.1, 1.0),
    "cushion x2": ("triangle", 0.0, 2.0),
    "cushion x0.5": ("triangle", 0.0, 0.5),
}


def stroke_target_robustness(
    occupant: str, pulse_name: str, perturbation: str, damper: MREA | None = None
) -> RobustnessCase:
    """:func:`stroke_target_off_design` under one ``perturbation`` (``PERTURBATIONS``):
    the pulse's shape (same sink rate and peak), a noisy pulse, the weight estimate
    off by 10 %, or the seat's real cushion (stiffness and damping) twice or half the
    one the law assumes."""
    if perturbation not in PERTURBATIONS:
        raise ParameterError(
            f"unknown perturbation {perturbation!r}; choose one of {', '.join(PERTURBATIONS)}"
        )
    variant, error, scale = _PERTURBATION_ARGS[perturbation]
    case = stroke_target_off_design(occupant, pulse_name, variant, error, scale, damper)
    return replace(case, perturbation=perturbation)
