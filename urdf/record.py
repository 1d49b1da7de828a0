"""The record of a body: everything the suite knows about it, in one place.

Each body of Table 4.1 has one :class:`BodyRecord` in its own module of
:mod:`bipeds.urdf.bodies`: its link table (a planar absolute-angle table or a
spatial D-H table), the tasks it has, the thesis' named scenarios, the LQR
weights of its balance design, the monoped whose design its virtual leg uses
and its walking tuning.  The registry, the reference policies and the report
read these records; none keeps a table of its own.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from bipeds.urdf.model import BodyModel
from bipeds.urdf.parameters import BodyParameters
from bipeds.urdf.planar import planar_model

# the task classes a body's task names stand for (bipeds.envs' classes of these names)
MONOPED_TASKS = {"drop": "Drop", "balance": "Balance", "slope_drop": "SlopeDrop", "walk": "Hop",
                 "incline": "InclineHop", "stairs": "StairsHop"}
SAGITTAL_BIPED_TASKS = {"drop": "Drop", "balance": "Balance", "walk": "Walk", "incline": "InclineWalk",
                        "stairs": "StairsWalk"}
# the physics step (s) of the spatial bipeds on feet (b3d-7link and the pelvis bodies): their 0.2 kg feet and
# 0.5 kg pelvis, between the ankles', hips' and waist's derived limits, whip to hundreds of rad/s under full-scale
# random torques, and PyBullet's integration of the airborne body then runs away at 1/240 s (uniform random
# actions on their balance: b3d-7link 4 of 1 000 episodes, b3d-10link 17 of 100; at 1/480 s none of 1 000)
FOOTED_PHYSICS_DT = 1.0 / 480.0
SPATIAL_TASKS = {"drop": "Drop", "balance": "Balance"}
SPATIAL_BIPED_TASKS = {**SPATIAL_TASKS, "walk": "Walk", "incline": "InclineWalk", "stairs": "StairsWalk"}
SPATIAL_MONOPED_TASKS = {**SPATIAL_TASKS, "walk": "Hop", "incline": "InclineHop", "stairs": "StairsHop"}


@dataclass(frozen=True)
class InitialCondition:
    """A thesis drop: hip position / velocity and absolute link angles (rad) and rates.

    x, z of the thesis' planar tables are the hip (its y is height, here z); a biped's
    theta_2.. are leg 1 then leg 2 (4.2.2), leg 1 being ``left``.
    """

    source: str
    x: float
    xd: float
    z: float
    zd: float
    angles: dict = field(default_factory=dict)
    rates: dict = field(default_factory=dict)


@dataclass(frozen=True)
class SpatialDrop:
    """A thesis drop of a spatial body (Tables 6.22, 6.23): the D-H table's base variables (translations
    x, y, z of the base frame in m, rotations theta_1-theta_3 in rad) and joint angles (rad) by joint
    name, at rest."""

    source: str
    base: dict
    joints: dict = field(default_factory=dict)


@dataclass(frozen=True)
class SagittalTwin:
    """The planar body (and variant) whose sagittal controller a spatial body uses, with the spatial
    body's own masses and lengths (6.4.1: b3d-3link balanced by the 3-link planar biped's)."""

    source: str
    body: str
    variant: str | None = None


@dataclass(frozen=True)
class BalanceCase:
    """A thesis balancing test case, relative to the linearised equilibrium: link -> (angle offset, rate)."""

    source: str
    offsets: dict


@dataclass(frozen=True)
class LqrWeights:
    """The thesis' diagonal Q and R (5.2.1) as printed: the state links in the printed order
    (angle, rate of each), the inputs in order."""

    source: str
    links: tuple[str, ...]
    q_diag: tuple[float, ...]
    inputs: tuple[str, ...]
    r_diag: tuple[float, ...]


@dataclass(frozen=True)
class WalkingTuning:
    """Where a body's walking departs from the state machine's shared constants (the thesis, too,
    tuned its walking gains per body, Tables 6.15-6.19); ``None`` keeps the shared value."""

    brake_gain: float | None = None  # s, the speed gain when too fast
    stairs_yield: float | None = None
    # outside the integration band the speed integral runs back toward zero (at the band's rate) when the
    # error opposes it, instead of being held
    unwinds: bool = False
    # downhill the body leans back as it leans forward uphill; if not, by no more than foothold noise reads
    # as a slope; on stairs it leans to the flight either way
    leans_back: bool = True


@dataclass(frozen=True)
class BodyRecord:
    """One body of the thesis (see module docstring).

    ``parameters`` is its default link table; ``variants`` the documented alternatives by name
    (b2d-3link: Tables 6.7 and 6.16); ``tasks`` maps each task name to the task class it stands
    for, ``task_variants`` a task to the variant it runs on.
    """

    parameters: BodyParameters | object
    tasks: dict = field(default_factory=dict)
    variants: dict = field(default_factory=dict)
    task_variants: dict = field(default_factory=dict)
    drop: InitialCondition | SpatialDrop | None = None
    twisted_drop: SpatialDrop | None = None  # a spatial body's drop with a frontal twist (Table 6.23)
    sagittal_twin: SagittalTwin | None = None
    balance_case: BalanceCase | None = None
    lqr_weights: LqrWeights | None = None
    matching_monoped: str | None = None
    walking: WalkingTuning = WalkingTuning()
    physics_dt: float = 1.0 / 240.0  # the env's default physics step (s); the control step stays 1/120 s

    @property
    def key(self) -> str:
        return self.parameters.key

    @property
    def thesis(self) -> str:
        """Where the thesis describes the body (its default table's sections and tables)."""
        return self.parameters.thesis

    @property
    def parameter_sets(self) -> tuple:
        """Every shipped link table of the body: its variants, or its one table."""
        return tuple(self.variants.values()) or (self.parameters,)

    @cached_property
    def models(self) -> tuple[BodyModel, ...]:
        """The link tree of each parameter set, as its URDF is written."""
        return tuple(model_of(params) for params in self.parameter_sets)


def model_of(params) -> BodyModel:
    """The link tree of a planar parameter set or a spatial D-H body."""
    return planar_model(params) if isinstance(params, BodyParameters) else params.model()
