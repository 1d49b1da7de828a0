"""Tasks: the reset distribution, the reward terms and the push schedule.

One task class serves every body it makes sense for.  Rewards are
dm_control-style tolerance terms in [0, 1] and the success term, weighted to
sum to at most 1 per step (:mod:`bipeds.envs.rewards`); success and falling
are defined once, in :mod:`bipeds.envs.posture`.

* ``drop`` (thesis 6.1): released above the ground; scenarios ``"thesis"``
  (Tables 6.2, 6.4, 6.6: launched at 2 m/s forward, 5 m/s up), ``"still"``
  (the thesis pose, no velocity, 0.5 m higher) and ``"random"`` (seeded:
  the upright pose with every joint angle perturbed by up to
  ``reset_noise_scale``, pad clearance ``drop_height``, velocities
  ``vx_range`` / ``vz_range``).
* ``balance`` (6.2): standing on the foot near equilibrium; scenario
  ``"random"`` perturbs every link angle and rate by ``reset_noise_scale`` and
  pushes the body link with a horizontal impulse drawn from ``push_impulse``
  (N s, random sign) at a time drawn from ``push_time``; ``"still"`` stands
  exactly upright, unpushed.  A biped stands on both feet
  (``support="double"``) or on its left foot with the right one lifted
  (``"single"``, 6.2.1-6.2.3 "one foot touching").  The frontal bf2d-3link
  balances on its left leg about eq 5.26's tilted equilibrium (6.2.4, its
  ``single_support_pose``); ``"thesis"`` starts it off that equilibrium by
  Table 6.14's offsets and rates.
* ``slope_drop`` (6.1): ``drop`` onto a slope (``slope_deg`` defaults to 5);
  the monopeds' and bipeds' ``incline`` is a hop or walk up or down it
  (:mod:`bipeds.envs.hopping`, :mod:`bipeds.envs.walking`).

A spatial body drops and balances the same way in 3D: its random poses perturb
the base's roll, pitch and yaw as well as the joints, a drop adds ``vy_range``
(m/s, default -1 .. 1) to its launch, a balance's push is horizontal in the
direction ``push_direction_deg`` (a number or a range, 0 = +x, 90 = +y; default:
any direction), and it balances on all its feet.  b3d-3link's ``"thesis"`` drop
is Table 6.22's and its ``"twisted"`` drop Table 6.23's, whose frontal twist
(theta_1, rad) ``twist`` replaces.
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.checks import checked_choice, checked_number, checked_range
from bipeds.envs import posture
from bipeds.envs.rewards import tolerance, with_success
from bipeds.urdf.bodies import RECORDS, record
from bipeds.urdf.dh import BASE_ROWS, rotation_of
from bipeds.urdf.model import FREE_BASE_VELOCITIES
from bipeds.urdf.parameters import GRAVITY, PAD_STIFFNESS, BodyParameters
from bipeds.urdf.poses import free_leg_pose, level_extensions

REWARD_WEIGHTS = with_success({"upright": 0.35, "over_support": 0.30, "still": 0.20, "effort": 0.15})
PUSH_DURATION = 0.1  # s over which a push impulse is spread
STILL_DROP_RAISE = 0.5  # m the "still" drop is raised above the thesis height
BEARING_TOLERANCE = 1e-3  # m: a standing body's pads this close to its lowest one share its weight


def reward_terms(state: posture.Posture, action: np.ndarray) -> dict[str, float]:
    """Unweighted shaping terms in [0, 1] for balancing (all tasks here; the environment adds ``success``).

    They reward what success asks for (:mod:`~bipeds.envs.posture`): the centre
    of mass over a pad *on the ground* (in the air it earns nothing, so hopping
    in place does not pay), and both the centre of mass and the body link still.
    """
    effort = math.sqrt(float(action @ action) / len(action)) if len(action) else 0.0
    return {
        "upright": tolerance(state.upright_error, (0.0, 0.05), margin=0.5),
        "over_support": tolerance(state.cg_offset, (0.0, 0.02), margin=0.3) if state.supported else 0.0,
        "still": (tolerance(state.speed, (0.0, 0.05), margin=1.0)
                  * tolerance(state.rate, (0.0, 0.1), margin=2.0)),
        "effort": tolerance(effort, (0.0, 0.0), margin=1.0),
    }


def lateral_offset(displacement: np.ndarray, heading: float) -> float:
    """The horizontal component (m) of a world ``displacement`` to the left of ``heading`` (rad from +x)."""
    return float(displacement[1] * math.cos(heading) - displacement[0] * math.sin(heading))


class Task:
    """Base task; subclasses define ``scenarios`` and ``initial_state``.

    The environment asks a task for the reset state, the external push, the
    shaping terms of each step (``reward_terms``; with the environment's
    ``success`` term weighted by ``reward_weights``), the task's own ``info`` entries (``measure``) and
    success (``succeeded``: by default balanced and still for
    ``posture.SETTLE_TIME``).
    """

    name = ""
    scenarios: tuple[str, ...] = ()
    walks = False  # a walk on its terrain (the walking state machine's task), or a landing and balance
    reference = "balance"  # the reference policy family: "balance" (landing + LQR), "walking" or "hopping"
    duration = 5.0  # s, the registered time limit
    default_slope_deg = 0.0
    reward_weights = REWARD_WEIGHTS
    body_goal = math.pi / 2  # rad, the body link's balanced angle (posture.assess): upright
    heading = 0.0  # rad from +x toward +y: the direction a spatial body's task faces (info["lateral_drift"])

    @classmethod
    def named_scenarios(cls, body) -> tuple[str, ...]:
        """The named (unrandomised) scenarios of the task on ``body`` (a record), the thesis' first."""
        return ("still",)

    def bind(self, params) -> None:
        """Check the task's parameters against the body it will run on."""

    def terrain_features(self) -> dict:
        """Extra :class:`~bipeds.envs.terrain.Terrain` arguments (stairs)."""
        return {}

    def reward_terms(self, state: posture.Posture, reading, action: np.ndarray) -> dict[str, float]:
        return reward_terms(state, action)

    def start(self, reading) -> None:
        """Called after every reset with the first reading."""

    def measure(self, reading, state: posture.Posture | None, time: float) -> dict:
        """The task's own ``info`` entries after a step."""
        return {}

    def succeeded(self, balanced_time: float) -> bool:
        return balanced_time >= posture.SETTLE_TIME - 1e-9

    def __init__(self, scenario: str = "random", reset_noise_scale: float = 0.05):
        self.scenario = checked_choice(f"scenario (task {self.name!r})", scenario, self.scenarios)
        self.reset_noise_scale = checked_number("reset_noise_scale", reset_noise_scale, 0.0, 0.5)
        self.push_force = 0.0
        self.push_window = (math.inf, math.inf)
        self.push_direction = 0.0  # rad from +x toward +y: a spatial body's push (a planar one's is signed)

    def external_force(self, t: float) -> float:
        """Horizontal force (N) on the body link's centre of mass at time ``t``."""
        start, end = self.push_window
        return self.push_force if start <= t < end else 0.0

    def initial_state(self, body, terrain, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    @staticmethod
    def _spatial_keywords(params, **given) -> None:
        """Refuse a spatial body's keywords (given not ``None``) on a planar body."""
        if isinstance(params, BodyParameters):
            for name, value in given.items():
                if value is not None:
                    raise ValueError(f"{name} is a spatial body's keyword; {params.key} moves in one plane")

    def _perturbed_pose(self, body, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """A floating body upright with every joint and the base's roll, pitch and yaw perturbed by up to
        ``reset_noise_scale`` (rad), at rest."""
        noise = self.reset_noise_scale
        rotation = rotation_of(rng.uniform(-noise, noise, 3))
        joints = {name: rng.uniform(-noise, noise) for name, revolute in zip(body.joint_names, body.revolute_mask)
                  if revolute}
        q = body.pose_vector((0.0, 0.0, 3.0), rotation, joints)
        return q, np.zeros(len(body.velocity_names))

    @staticmethod
    def _place(body, terrain, q: np.ndarray, qd: np.ndarray, clearance: float) -> tuple[np.ndarray, np.ndarray]:
        """Shift ``q`` vertically so the lowest pad is ``clearance`` above the ground."""
        body.set_state(q, qd)
        q = q.copy()
        q[2 if body.floating else 1] += clearance - body.pad_clearances(terrain.height).min()
        return q, qd

    @staticmethod
    def _stand(body, terrain, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Shift ``q`` vertically so the body stands on its lowest pads, sunk by their static
        deflection under its weight (shared equally; ``PAD_STIFFNESS``).

        The ground then carries the body from the first step.  Placed just touching, it first
        falls onto its pads while the stance torques push sideways on a half-loaded foot: on one
        foot it slipped, and bf2d-3link fell in 12 of 30 seeded balances (0 of 30 sunk).
        """
        body.set_state(q, qd)
        clearances = body.pad_clearances(terrain.height)
        bearing = np.count_nonzero(clearances < clearances.min() + BEARING_TOLERANCE)
        return Task._place(body, terrain, q, qd, -body.total_mass * GRAVITY / (PAD_STIFFNESS * bearing))


class Drop(Task):
    """Released in the air; lands and must hold a balanced posture (6.1)."""

    name = "drop"
    scenarios = ("random", "thesis", "still", "twisted")

    @classmethod
    def named_scenarios(cls, body) -> tuple[str, ...]:
        return ("thesis", "still") * bool(body.drop) + ("twisted",) * bool(body.twisted_drop)

    def bind(self, params) -> None:
        body = record(params.key)
        if self.scenario == "twisted" and body.twisted_drop is None:
            raise ValueError(f"scenario 'twisted' starts from the thesis' twisted drop (Table 6.23), which only "
                             f"{sorted(k for k, r in RECORDS.items() if r.twisted_drop)} have; use 'random'")
        if self.scenario != "random" and body.drop is None:
            raise ValueError(f"scenario {self.scenario!r} starts from the thesis' drop of the body, and the thesis "
                             f"gives none for {params.key}; use 'random'")
        if self.twist is not None and self.scenario != "twisted":
            raise ValueError(f"twist sets the frontal twist of scenario 'twisted'; scenario is {self.scenario!r}")
        self._spatial_keywords(params, vy_range=self.vy_range)
        self.vy_range = self.vy_range or (-1.0, 1.0)

    def __init__(self, scenario: str = "random", drop_height=(0.05, 0.5), vx_range=(-1.0, 1.0),
                 vz_range=(-1.0, 2.0), reset_noise_scale: float = 0.1, vy_range=None, twist=None):
        super().__init__(scenario, reset_noise_scale)
        self.drop_height = checked_range("drop_height", drop_height, 0.0, 3.0)
        self.vx_range = checked_range("vx_range", vx_range, -3.0, 3.0)
        self.vz_range = checked_range("vz_range", vz_range, -5.0, 6.0)
        self.vy_range = None if vy_range is None else checked_range("vy_range", vy_range, -3.0, 3.0)
        self.twist = None if twist is None else checked_number("twist", twist, -1.0, 1.0)

    def initial_state(self, body, terrain, rng):
        if body.floating:
            return self._spatial_state(body, terrain, rng)
        thesis = record(body.params.key).drop
        if self.scenario == "random":
            q = body.joint_vector(0.0, 3.0, {}, extensions=level_extensions(body.params))
            revolute = np.flatnonzero(body.revolute_mask)
            q[revolute] += rng.uniform(-1, 1, len(revolute)) * self.reset_noise_scale
            qd = np.zeros_like(q)
            qd[0], qd[1] = rng.uniform(*self.vx_range), rng.uniform(*self.vz_range)
            return self._place(body, terrain, q, qd, rng.uniform(*self.drop_height))
        raise_by = STILL_DROP_RAISE if self.scenario == "still" else 0.0
        q = body.joint_vector(thesis.x, thesis.z + raise_by + terrain.height(thesis.x), thesis.angles)
        qd = np.zeros_like(q)
        if self.scenario == "thesis":
            qd[0], qd[1] = thesis.xd, thesis.zd
        return q, qd


    def _spatial_state(self, body, terrain, rng):
        if self.scenario == "random":
            q, qd = self._perturbed_pose(body, rng)
            qd[:3] = rng.uniform(*self.vx_range), rng.uniform(*self.vy_range), rng.uniform(*self.vz_range)
            return self._place(body, terrain, q, qd, rng.uniform(*self.drop_height))
        thesis = record(body.params.key).twisted_drop if self.scenario == "twisted" else record(body.params.key).drop
        base = dict(thesis.base)
        if self.twist is not None:
            base["base_theta_1"] = self.twist
        if self.scenario == "still":
            base["base_z"] += STILL_DROP_RAISE
        frame = body.params.frames(base)[body.params.rows[BASE_ROWS - 1].frame]
        position = frame[:3, 3] + (0.0, 0.0, terrain.height(float(frame[0, 3])))
        q = body.pose_vector(position, frame[:3, :3] @ body.params.rest_rotation.T, thesis.joints)
        return q, np.zeros(len(body.velocity_names))


class SlopeDrop(Drop):
    """A drop onto a slope (6.1: "dropping onto an inclined surface")."""

    name = "slope_drop"
    default_slope_deg = 5.0


def thesis_balance_state(body, angles: dict) -> tuple[np.ndarray, np.ndarray]:
    """The joint state of a thesis balancing test case: the one-leg equilibrium (``angles`` with
    the stance leg leaned until the centre of mass is over its foot, eq 5.26) plus the table's
    offsets and rates, the stance foot at rest."""
    params, kin = body.params, body.kinematics
    offsets = record(params.key).balance_case.offsets
    pin = params.pin_point()
    angles = dict(angles)
    angles[pin[0]] += kin.balancing_lean(angles, (pin[0],), pin)
    angles = {n: a + offsets.get(n, (0.0, 0.0))[0] for n, a in angles.items()}
    q = kin.joint_vector(0.0, 3.0, angles)
    rates = {n: rate for n, (_, rate) in offsets.items()}
    qd = np.zeros(len(q))
    for seg in params.segments:  # absolute rates -> joint rates
        if seg.parent is None:
            qd[body.joint_names.index("root_pitch")] = rates.get(seg.name, 0.0)
        elif seg.joint:
            qd[body.joint_names.index(seg.joint)] = rates.get(seg.name, 0.0) - rates.get(seg.parent, 0.0)
    foot = kin.point(kin.frames(q, qd), *pin)
    qd[0], qd[1] = -foot[2], -foot[3]  # the hip moves so that the foot stays put
    return q, qd


class Balance(Task):
    """Standing near equilibrium, perturbed and pushed (6.2)."""

    name = "balance"
    scenarios = ("random", "still", "thesis")  # thesis: the test case of a body that has one (Table 6.14)

    @classmethod
    def named_scenarios(cls, body) -> tuple[str, ...]:
        return ("still", "thesis") if body.balance_case else ("still",)

    def __init__(self, scenario: str = "random", push_impulse=(0.1, 0.4), push_time=(1.0, 2.0),
                 reset_noise_scale: float = 0.01, support: str | None = None, push_direction_deg=None):
        super().__init__(scenario, reset_noise_scale)
        self.push_impulse = checked_range("push_impulse", push_impulse, 0.0, 20.0)
        self.push_time = checked_range("push_time", push_time, 0.0, self.duration)
        self.support = None if support is None else checked_choice("support", support, ("double", "single"))
        self.push_direction_deg = (None if push_direction_deg is None
                                   else checked_range("push_direction_deg", push_direction_deg, -360.0, 360.0))

    def bind(self, params) -> None:
        if not isinstance(params, BodyParameters):
            if self.support == "single":
                raise ValueError(f"support: {params.key} balances on both feet here; leave support unset or 'double'")
            if self.scenario == "thesis":
                raise ValueError(f"scenario 'thesis': the thesis gives no balancing test case for {params.key}; "
                                 "use 'random' or 'still'")
            self.support = "double"
            return
        self._spatial_keywords(params, push_direction_deg=self.push_direction_deg)
        if not params.legs:
            if self.support is not None:
                raise ValueError(f"support: {params.key} is a monoped (one foot); leave support unset")
            self.support = "single"
        elif self.support is None:
            self.support = "single" if params.plane == "frontal" else "double"
        elif params.plane == "frontal" and self.support != "single":
            raise ValueError(f"support: {params.key} balances on one leg (6.2.4); leave support unset or 'single'")
        if self.support == "single":  # a body's own one-leg equilibrium may tilt it (eq 5.26)
            self.body_goal = dict(params.single_support_pose).get("torso", math.pi / 2)
        if self.scenario == "thesis" and record(params.key).balance_case is None:
            raise ValueError(f"scenario 'thesis': the thesis gives a balancing test case only for "
                             f"{sorted(k for k, r in RECORDS.items() if r.balance_case)}, not {params.key}; "
                             "use 'random' or 'still'")

    def _push(self, rng) -> None:
        """Draw this episode's push (``"random"``) or none."""
        if self.scenario != "random":
            self.push_force, self.push_window, self.push_direction = 0.0, (math.inf, math.inf), 0.0
            return
        impulse = rng.uniform(*self.push_impulse)
        start = rng.uniform(*self.push_time)
        self.push_force, self.push_window = impulse / PUSH_DURATION, (start, start + PUSH_DURATION)
        if self.push_direction_deg is None:
            self.push_direction = rng.uniform(0.0, 2.0 * math.pi)
        else:
            self.push_direction = math.radians(rng.uniform(*self.push_direction_deg))

    def initial_state(self, body, terrain, rng):
        if body.floating:
            q, qd = self._perturbed_pose(body, rng) if self.scenario == "random" else (
                body.pose_vector((0.0, 0.0, 3.0), np.eye(3)), np.zeros(len(body.velocity_names)))
            if self.scenario == "random":
                noise = self.reset_noise_scale
                qd[FREE_BASE_VELOCITIES:][body.revolute_mask] += rng.uniform(-noise, noise, int(body.revolute_mask.sum()))
            self._push(rng)
            return self._stand(body, terrain, q, qd)
        if self.support == "double":
            angles, extensions = {}, level_extensions(body.params)
        else:
            angles, extensions = free_leg_pose(body.params) if body.params.legs else ({}, {})
        if self.scenario == "thesis":
            return self._stand(body, terrain, *thesis_balance_state(body, angles))
        q = body.joint_vector(0.0, 3.0, angles, extensions=extensions)
        qd = np.zeros_like(q)
        if self.scenario == "random":
            revolute = np.flatnonzero(body.revolute_mask)
            q[revolute] += rng.uniform(-1, 1, len(revolute)) * self.reset_noise_scale
            qd[revolute] += rng.uniform(-1, 1, len(revolute)) * self.reset_noise_scale
            impulse = rng.uniform(*self.push_impulse) * rng.choice((-1.0, 1.0))
            start = rng.uniform(*self.push_time)
            self.push_force, self.push_window = impulse / PUSH_DURATION, (start, start + PUSH_DURATION)
        else:
            self.push_force, self.push_window = 0.0, (math.inf, math.inf)
        return self._stand(body, terrain, q, qd)


TASKS: dict[str, type[Task]] = {t.name: t for t in (Drop, Balance, SlopeDrop)}
