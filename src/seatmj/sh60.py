"""The SH-60 multibody seat: parameters, building the variants, static equilibrium.

One frozen parameter set (:data:`CALIBRATED`) serves every occupant,
amplitude and cushion condition.  Each value says where it comes from:
*published* (seat-physics.md), *derived* (computed from published values),
*estimate* (engineering judgement of the hardware, not fitted) or
*calibrated* (chosen so the calibration case, 50th male at 0.2 g with no
cushion, reproduces a measured behaviour, and then frozen).  The occupant
preset changes the occupant's mass (and the inertia of the same-shaped dead
weight) and nothing else; ``cushion`` adds the cushion and nothing else.

The MJCF files in ``mjcf/`` carry the same values (``tests/test_sh60.py``
checks that they agree); parameters are applied to them through ``MjSpec``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path

import mujoco
import numpy as np

from .errors import ParameterError
from .kernel import KernelPorts
from .models import Channel, Plant, compile_spec, load_spec, model_file
from .occupants import CUSHION_N_PER_M, CUSHION_N_S_PER_M, SEAT_STROKING_MASS_KG, get_occupant
from .units import N_PER_MM, G

VARIANTS = ("unmodified", "retrofit")
"""Multibody seat variants (one MJCF file each)."""

CALIBRATION_OCCUPANT = "50m"
CALIBRATION_SEAT_MASS_KG = SEAT_STROKING_MASS_KG + 68.5
"""Effective occupied seat mass of the calibration case [kg]: 11.5 kg seat +
68.5 kg dead weight of the 50th male (seat-physics.md 1, 6)."""

VLEA_LOAD_FACTOR = 14.5
"""FLEA/VLEA stroking load in g of the effective seat mass (seat-physics.md 1, 3)."""

HANDOVER_FLOOR_G = 2.0
"""Floor input at which the spring cap bottoms (seat-physics.md 1)."""

_ROLLERS = tuple(
    f"roller_{side}_{level}_{face}"
    for side in ("left", "right")
    for level in ("upper", "lower")
    for face in ("front", "rear")
)

COLUMN_HALF_DEPTH_M = 0.025
ROLLER_RADIUS_M = 0.02


@dataclass(frozen=True)
class SeatParameters:
    """Physical parameters of the SH-60 multibody seat (SI units).

    Attributes:
        cg_offset_m: occupant CG forward of the column line, d [m]
            (calibrated: the 4P isolation of the calibration case; the pan
            hinge is 0.08 m forward of the columns).
        occupant_height_m: occupant CG above the pan [m] (estimate).
        roller_clearance_m: gap between each roller and its column face at
            zero load [m] (calibrated: the ~6 Hz rocking's amplitude
            dependence; "large clearances", seat-physics.md 1).
        roller_stiffness_n_per_m: mounting stiffness of each roller [N/m]
            (calibrated: rigid-body rocking near 6 Hz, seat-physics.md 1).
        roller_damping_n_s_per_m: mounting damping of each roller [N s/m]
            (calibrated: height of the rocking peaks).
        flexure_stiffness_n_m_per_rad: seat-pan flexure [N m/rad]
            (calibrated: pan-bending mode higher in the 6-11 Hz band).
        flexure_damping_n_m_s_per_rad: flexure damping [N m s/rad] (calibrated).
        flexure_preload_nm: moment at which the pan is level [N m] (derived:
            the calibration occupant's static moment about the flexure).
        suspension_stiffness_n_per_m: retrofit coil springs, both columns
            [N/m] (published: 70 N/mm).
        spring_cap_mass_kg: spring caps + crossbeam [kg] (estimate).
        handover_travel_m: spring-cap travel from the unloaded spring to the
            column-top stop [m] (derived: calibration seat mass x (g + 2 g) / K).
        flea_load_n: FLEA stroking load [N] (derived: 14.5 g x 80.0 kg).
        cushion_stiffness_n_per_m: soft cushion [N/m] (published: Table 1.1 K2c).
        cushion_damping_n_s_per_m: cushion damping [N s/m] (published: Table 1.1 C2c).
        timestep_s: integration step [s].
    """

    cg_offset_m: float = 0.188
    occupant_height_m: float = 0.10
    roller_clearance_m: float = 1.54e-3
    roller_stiffness_n_per_m: float = 166e3
    roller_damping_n_s_per_m: float = 638.0
    flexure_stiffness_n_m_per_rad: float = 14700.0
    flexure_damping_n_m_s_per_rad: float = 19.2
    flexure_preload_nm: float | None = None
    suspension_stiffness_n_per_m: float = 70.0 * N_PER_MM
    spring_cap_mass_kg: float = 1.0
    handover_travel_m: float | None = None
    flea_load_n: float = VLEA_LOAD_FACTOR * G * CALIBRATION_SEAT_MASS_KG
    cushion_stiffness_n_per_m: float = CUSHION_N_PER_M
    cushion_damping_n_s_per_m: float = CUSHION_N_S_PER_M
    timestep_s: float = 1e-4
    provenance: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "provenance" or value is None:
                continue
            if f.name in ("cg_offset_m", "roller_clearance_m", "occupant_height_m"):
                ok = value >= 0
            else:
                ok = value > 0
            if not ok:
                raise ParameterError(f"seat parameter {f.name} must be positive, got {value}")

    @property
    def handover_travel(self) -> float:
        if self.handover_travel_m is not None:
            return self.handover_travel_m
        return (
            CALIBRATION_SEAT_MASS_KG
            * (G + HANDOVER_FLOOR_G * G)
            / self.suspension_stiffness_n_per_m
        )


PROVENANCE = {
    "cg_offset_m": "calibrated: 4P isolation and 1P, 50th male 0.2 g (experiments/calibrate_sh60.py)",
    "occupant_height_m": "estimate (dead-weight stack on the pan)",
    "roller_clearance_m": "calibrated: rocking amplitude dependence, 50th male 0.2 g",
    "roller_stiffness_n_per_m": "calibrated: rigid-body rocking mode near 6 Hz",
    "roller_damping_n_s_per_m": "calibrated: rocking peak heights, 50th male 0.2 g",
    "flexure_stiffness_n_m_per_rad": "calibrated: pan-bending mode in 6-11 Hz",
    "flexure_damping_n_m_s_per_rad": "calibrated: pan-bending peak, 50th male 0.2 g",
    "flexure_preload_nm": "derived: 50th male static moment about the flexure",
    "suspension_stiffness_n_per_m": "published: 70 N/mm (seat-physics.md 1)",
    "spring_cap_mass_kg": "estimate",
    "handover_travel_m": "derived: 80.0 kg x 3 g / K (2 g handover, seat-physics.md 1)",
    "flea_load_n": "derived: 14.5 g x 80.0 kg (seat-physics.md 1)",
    "cushion_stiffness_n_per_m": "published: Table 1.1 K2c",
    "cushion_damping_n_s_per_m": "published: Table 1.1 C2c",
    "timestep_s": "numerical: 0.1 ms; at 0.2 ms the stiff roller contacts sustain a numerical limit cycle at rest",
}

CALIBRATED = SeatParameters(provenance=PROVENANCE)
"""The one frozen parameter set used for every condition."""


def _occupant_mass(occupant: str | None, mass_kg: float | None) -> float:
    if mass_kg is not None:
        if not mass_kg > 0:
            raise ParameterError(f"occupant mass must be positive, got {mass_kg} kg")
        return float(mass_kg)
    return get_occupant(occupant or CALIBRATION_OCCUPANT).dead_weight_kg


@dataclass(frozen=True)
class SH60Seat:
    """An SH-60 multibody seat to build.

    Attributes:
        variant: ``unmodified`` or ``retrofit``.
        occupant: occupant preset (test-stand dead weight), or None with ``occupant_mass_kg``.
        occupant_mass_kg: explicit occupant mass on the pan [kg].
        cushion: put the soft cushion between occupant and pan.
        params: the physical parameters (default: the calibrated set).
    """

    variant: str = "retrofit"
    occupant: str | None = CALIBRATION_OCCUPANT
    occupant_mass_kg: float | None = None
    cushion: bool = False
    params: SeatParameters = CALIBRATED

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise ParameterError(
                f"unknown seat variant {self.variant!r}; choose one of {', '.join(VARIANTS)}"
            )
        _occupant_mass(self.occupant, self.occupant_mass_kg)

    @property
    def occupant_mass(self) -> float:
        return _occupant_mass(self.occupant, self.occupant_mass_kg)

    @property
    def supported_mass_kg(self) -> float:
        """Mass carried by the suspension spring (or the FLEA) [kg]."""
        cap = self.params.spring_cap_mass_kg if self.variant == "retrofit" else 0.0
        return SEAT_STROKING_MASS_KG + self.occupant_mass + cap

    def spec(self) -> mujoco.MjSpec:
        """The variant's ``MjSpec`` with every parameter applied."""
        path = model_file(f"sh60_{self.variant}.xml")
        spec = load_spec(path)
        apply_parameters(spec, self.params, self.occupant_mass, self.cushion, self.variant)
        return spec

    def build(self) -> Plant:
        path = model_file(f"sh60_{self.variant}.xml")
        return self.plant(compile_spec(self.spec(), path))

    def plant(self, model: mujoco.MjModel, qpos0: np.ndarray | None = None) -> Plant:
        """The runners' interface to a compiled model of this seat (``spec()``, possibly
        edited); ``qpos0`` defaults to the model's static equilibrium."""
        retrofit = self.variant == "retrofit"
        flea = model.joint("flea_stroke")
        if retrofit:  # the FLEA in series adds its rate to the seat's
            ports = KernelPorts.on_joint(
                model, "suspension_stroke", "mr_damper", seat_dof2=int(flea.dofadr[0])
            )
        else:
            ports = KernelPorts.on_joint(model, "flea_stroke")
        channels = (
            Channel("rear_pan_z", "rear_pan_acc", 2, absolute=True),
            Channel("front_pan_z", "front_pan_acc", 2, absolute=True),
            Channel("seat_top_x", "seat_top_acc", 0, absolute=False),
            Channel("base_z", "base_acc", 2, absolute=True),
        )
        return Plant(
            name=self.variant,
            model=model,
            model_file=model_file(f"sh60_{self.variant}.xml"),
            ports=ports,
            channels=channels,
            supported_mass_kg=self.supported_mass_kg,
            stiffness_n_per_m=self.params.suspension_stiffness_n_per_m,
            qpos0=static_equilibrium(model) if qpos0 is None else qpos0,
        )


def apply_parameters(
    spec: mujoco.MjSpec, p: SeatParameters, occupant_mass: float, cushion: bool, variant: str
) -> None:
    """Write a parameter set into an SH-60 seat spec (either variant)."""
    spec.option.timestep = p.timestep_s
    spec.option.gravity = [0.0, 0.0, -G]
    # occupant: mass, same-shaped dead weight (inertia scales with mass), CG offset
    occ = spec.body("occupant")
    pan = spec.body("seat_pan")
    ref_mass = get_occupant(CALIBRATION_OCCUPANT).dead_weight_kg
    base_inertia = np.array([1.2, 1.3, 1.1]) * occupant_mass / ref_mass
    occ.mass = occupant_mass
    occ.inertia = base_inertia
    occ.pos = [p.cg_offset_m - pan.pos[0], 0.0, p.occupant_height_m]
    # rollers: mounting spring and damper, clearance to the column faces
    x_roller = COLUMN_HALF_DEPTH_M + ROLLER_RADIUS_M + p.roller_clearance_m
    for name in _ROLLERS:
        body = spec.body(name)
        body.pos = [x_roller if name.endswith("front") else -x_roller, body.pos[1], body.pos[2]]
        joint = spec.joint(name)
        joint.stiffness[0] = p.roller_stiffness_n_per_m
        joint.damping[0] = p.roller_damping_n_s_per_m
    # pan flexure: level under the calibration occupant's static moment
    flex = spec.joint("pan_flexure")
    flex.stiffness[0] = p.flexure_stiffness_n_m_per_rad
    flex.damping[0] = p.flexure_damping_n_m_s_per_rad
    preload = p.flexure_preload_nm
    if preload is None:
        preload = flexure_static_moment(p, ref_mass, pan)
    flex.springref = -preload / p.flexure_stiffness_n_m_per_rad
    spec.joint("flea_stroke").frictionloss = p.flea_load_n
    if variant == "retrofit":
        susp = spec.joint("suspension_stroke")
        susp.stiffness[0] = p.suspension_stiffness_n_per_m
        susp.range = [-p.handover_travel, susp.range[1]]
        spec.body("spring_cap").mass = p.spring_cap_mass_kg
    if cushion:
        occ.add_joint(
            name="cushion",
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=[0.0, 0.0, 1.0],
            stiffness=[p.cushion_stiffness_n_per_m, 0.0, 0.0],
            damping=[p.cushion_damping_n_s_per_m, 0.0, 0.0],
            # the cushion's free height: it compresses by m g / k under the occupant
            springref=occupant_mass * G / p.cushion_stiffness_n_per_m,
        )


def flexure_static_moment(p: SeatParameters, occupant_mass: float, pan_body) -> float:
    """Static gravity moment about the flexure of pan + occupant [N m] (nose-down +)."""
    pan_mass = pan_body.mass
    pan_com_x = pan_body.ipos[0]
    occ_arm = p.cg_offset_m - pan_body.pos[0]
    return G * (occupant_mass * occ_arm + pan_mass * pan_com_x)


def static_equilibrium(
    model: mujoco.MjModel, seconds: float = 3.0, ports=None, extra: dict | None = None
) -> np.ndarray:
    """Rest configuration under gravity: step a heavily damped copy until still.

    Damping does not move an equilibrium; it only gets there sooner.  With
    ``extra`` (callback-applied forces such as the biodynamic occupant's) the
    copy steps under the control callback with the floor at rest.
    ``tests/test_sh60.py`` checks the residual accelerations.
    """
    damped = _copy_with_damping(model)
    nstep = round(seconds / damped.opt.timestep)
    if not extra:
        data = mujoco.MjData(damped)
        mujoco.mj_step(damped, data, nstep=nstep)
        return data.qpos.copy()
    from .models import Plant
    from .simulation import Simulation

    plant = Plant("settle", damped, Path("."), ports, (), 1.0, 1.0, damped.qpos0.copy(), extra)
    sim = Simulation(plant)
    for _ in range(max(1, nstep // 5000)):
        sim.step(5000)
    return sim.data.qpos.copy()


def _copy_with_damping(model: mujoco.MjModel) -> mujoco.MjModel:
    """A copy with extra joint damping, capped at c dt / M = 0.5 per dof: stiffer
    damping on the light rollers against their contacts sustains a limit cycle."""
    m = model.__copy__()
    for dof in range(model.nv):
        cap = 0.5 * model.dof_M0[dof] / model.opt.timestep
        m.dof_damping[dof] = min(max(model.dof_damping[dof], 50.0) * 20.0, cap)
    return m
