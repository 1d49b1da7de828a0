"""The environment: one body, one task and one terrain in a private PyBullet client."""

from __future__ import annotations

import functools
import inspect
import math
import os
import sys
import tempfile
import warnings

import gymnasium as gym
import numpy as np
import pybullet as p
from gymnasium import spaces

from bipeds.checks import checked_bool, checked_choice, checked_integer, checked_mapping, checked_number
from bipeds.console import quiet_client
from bipeds.envs import posture
from bipeds.envs.contact import CONTACT_MODELS, SpatialThesisPads, ThesisPads
from bipeds.envs.registry import DEFAULT_DT, register_all, task_class, task_variant
from bipeds.envs.tasks import lateral_offset
from bipeds.envs.terrain import Terrain
from bipeds.urdf.actuators import speed_envelope
from bipeds.urdf.bodies import body_parameters, record
from bipeds.urdf.generate import body_urdf, urdf_path
from bipeds.urdf.parameters import (EXTENSION_FORCE, EXTENSION_RANGE, GRAVITY, PAD_DAMPING, PAD_STIFFNESS,
                                    pad_torsion_lever)
from bipeds.urdf.physics import Body
from bipeds.urdf.rotations import yaw_of

# the follow camera: its eye just above the ground under the body, so the ground is an edge the pads stand on,
# looking up at a point CAMERA_HEIGHT above it from CAMERA_DISTANCE away (a 3 m body fills about half the frame)
CAMERA_DISTANCE, CAMERA_HEIGHT, CAMERA_EYE_HEIGHT = 5.0, 1.4, 0.02  # m
# a spatial body is seen obliquely from the front and from above, both legs and the ground's plane in view
CAMERA_SPATIAL_YAW, CAMERA_SPATIAL_PITCH = 120.0, -20.0  # deg round from the planar side view, and downward
CAMERA_PITCH = math.degrees(math.asin((CAMERA_HEIGHT - CAMERA_EYE_HEIGHT) / CAMERA_DISTANCE))  # deg, upward
MAX_RATE = 1000.0  # m/s or rad/s: a state faster than this has run away (PyBullet's integration diverges
# a step after a light link passes a few hundred rad/s)
# PyBullet's own clamp on joint speeds (its default, 100 rad/s, is reached by a light foot flailing): above
# MAX_RATE, so that a runaway shows rather than being clamped
MAX_JOINT_VELOCITY = 10 * MAX_RATE
BLOW_UP_REASON = "physics blow-up: non-finite or runaway joint state"  # info["termination_reason"]
MAX_REWARD_WEIGHT = 1e6  # weights are normalised to sum to 1; this only keeps them finite
MIN_TORQUE_LIMIT, MAX_TORQUE_LIMIT = 0.01, 1e4  # N m a torque_limits entry may be


def has_display() -> bool:
    """Whether PyBullet's GUI can open: on Linux an X or Wayland display must be set."""
    return not sys.platform.startswith("linux") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def make_env(**kwargs) -> "BipedEnv":
    """The registered ids' entry point: a plain function, so that the env, not Gymnasium's ``make``,
    checks ``render_mode`` (``make`` string-handles it before the env sees it)."""
    return BipedEnv(**kwargs)


def env_settings(env_id: str, kwargs: dict | None = None) -> tuple:
    """The keywords ``gymnasium.make(env_id, **kwargs)`` builds its env with, filled in with the defaults the
    env class and its task classes declare, as a sorted hashable tuple: equal settings make the same
    environment, so equal settings and seeds give the same episodes (the report runs such a cell once).
    A default of ``None`` stays ``None``: settings that only resolve to the same value count as unequal."""
    register_all()
    chosen = {**gym.spec(env_id).kwargs, **(kwargs or {})}
    settings = {}
    for cls in (BipedEnv, *task_class(chosen["body"], chosen["task"]).__mro__):
        if "__init__" in vars(cls):
            for name, parameter in inspect.signature(vars(cls)["__init__"]).parameters.items():
                if parameter.default is not inspect.Parameter.empty:
                    settings.setdefault(name, parameter.default)
    settings.update(chosen)
    return (env_id, *sorted((name, _frozen(value)) for name, value in settings.items()))


def _frozen(value):
    """``value`` hashable and typed: lists, tuples and arrays as tuples, dicts as sorted tuples, each plain
    value beside its type (the env takes 1.0 where it refuses True, and 2 where it refuses 2.0)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, dict):
        return tuple(sorted((k, _frozen(v)) for k, v in value.items()))
    if isinstance(value, (list, tuple)):
        return tuple(_frozen(v) for v in value)
    return type(value).__name__, value


def make_deprecated_env(old_id: str, new_id: str, why: str, **kwargs) -> "BipedEnv":
    """The entry point of a renamed id: the env it still makes, with a deprecation warning."""
    warnings.warn(f"{old_id} is deprecated: its task is now {new_id}; {why}", DeprecationWarning, stacklevel=2)
    return BipedEnv(**kwargs)


class ActionTypeError(ValueError, TypeError):
    """An action that is not an array of real numbers: a value error of the wrong type, caught as either."""


class BipedEnv(gym.Env):
    """A monoped or biped of Troy (1995) on PyBullet.

    A planar body moves in one plane: the sagittal x-z plane, or for a frontal
    body (bf2d-3link) the world's y-z plane, whose y is then the model's x in
    the observation and in ``info`` (``com``, ``pad_forces``).  A spatial body
    (m3d-*, b3d-*) moves freely in 3D on PyBullet's floating base.

    **Action** (``Box(-1, 1)``): one entry per actuated revolute joint (in
    ``torque_joint_names`` order, scaled by the body's ``torque_limits`` in
    N m: three body weights at each joint's lever (bipeds.urdf.actuators), or per joint the
    ``torque_limits`` keyword's; a driving torque falls off from 50 rad/s to nothing at 100, as a
    motor's does: ``actuators.speed_envelope``),
    then one per kinematic leg extension (-1 .. 0 .. 1 mapped linearly
    onto its travel ``EXTENSION_RANGE``, 0 = no extension, servoed in position).

    **Observation** (``Box(float32)``, names in ``observation_names``): the
    generalised positions ``q`` of every movable joint — hip x and z (m), the
    body link's pitch (rad, 0 = upright), the relative joint angles (rad) and
    extensions (m) — then their velocities ``qd``, then one 0/1 ground-contact
    flag per foot pad.  The thesis' absolute angles follow from ``q``
    (``body.absolute_angles``) and are also in ``info["link_angles"]``.  A
    spatial body's ``q`` opens with its base (``base_x .. base_z``: the base
    link's centre of mass, m; ``base_qx .. base_qw``: its orientation, a unit
    quaternion), its ``qd`` with the base's world linear and angular velocity
    (``base_vx .. base_wz``), then the joints.

    **Time**: physics steps of ``physics_dt`` seconds (the body's: 1/240 s, 1/480 s
    for the spatial bipeds on feet, ``record.FOOTED_PHYSICS_DT``), ``frame_skip`` of
    them per control step (``dt = physics_dt * frame_skip``; by default as many as
    make 1/120 s).  The actuators' speed envelope acts at every physics step.

    **Episode end**: ``terminated`` on a fall (a non-pad link touches the
    ground, or the body tips past ``posture.FALL_ANGLE``) unless
    ``terminate_when_fallen=False``, and always on a physics blow-up (a
    non-finite state or a joint faster than ``MAX_RATE``); ``info`` then holds
    ``termination_reason``.  The observation of a terminal step is the state
    reached (after a non-finite one, the last finite state), its reward 0 on a
    blow-up.  ``truncated`` is the registered time limit only.

    **Reward**: the task's shaping terms in [0, 1] and ``success`` (1 while
    ``is_success`` holds), weighted to sum to 1 (:mod:`bipeds.envs.rewards`):
    an episode that never succeeds earns at most ``1 - reward_weights["success"]``
    (by default one half) of the maximum, one per step.

    **Info**: ``balanced`` (balanced and still now) and ``is_success``
    (the task's success condition now: for drop and balance, balanced without
    a break for ``posture.SETTLE_TIME``; see :mod:`bipeds.envs.posture`),
    ``reward_<term>`` (summing to the reward),
    ``time``, ``com`` / ``com_velocity`` (x, z), ``link_angles`` /
    ``link_rates`` (thesis convention, ``link_names`` order), ``pad_forces``
    (ground force on each pad, (Fx, Fz) in N), ``pad_contact``, ``torques``
    (N m applied), ``slope_deg``, ``mu``.  A spatial body's ``com``,
    ``com_velocity``, ``pad_positions`` and ``pad_forces`` are world 3-vectors
    (per pad), and ``body_rpy`` (the body link's roll, pitch and yaw from
    upright, rad), ``yaw`` and ``lateral_drift`` (m of centre-of-mass travel
    since the reset to the left of the task's heading: along y, or across a walk's ``heading_deg``) are added; it falls when its body link tilts past
    ``FALL_ANGLE`` in any direction.

    **Contact** (``contact_model``): ``"pybullet"`` (default), PyBullet's own
    contact made compliant at the pads; or ``"thesis"``, the thesis' anchored
    spring-damper pads of 4.3 (:mod:`bipeds.envs.contact`), in 3D for a spatial body.

    Keyword arguments: ``mu`` and ``slope_deg`` (numbers or ``(low, high)``
    ranges, see :class:`~bipeds.envs.terrain.Terrain`), ``scenario`` and the
    task's own parameters (:mod:`bipeds.envs.tasks`), ``link_masses`` /
    ``link_lengths`` (dicts overriding the thesis table; the URDF is
    regenerated), ``torque_limits`` (a dict of actuated joint names to N m;
    the reference policies read them too), ``reward_weights``, ``terminate_when_fallen``,
    ``contact_model``, ``physics_dt``, ``frame_skip``, ``render_mode`` (``"rgb_array"``: the
    headless TinyRenderer; ``"human"``: the PyBullet GUI), ``width``, ``height``.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 60}

    def __init__(self, body: str = "m2d-2link", task: str = "drop", *, variant: str | None = None,
                 render_mode: str | None = None,
                 mu=1.0, slope_deg=None, contact_model: str = "pybullet",
                 physics_dt: float | None = None, frame_skip: int | None = None,
                 link_masses: dict | None = None, link_lengths: dict | None = None,
                 terminate_when_fallen: bool = True, reward_weights: dict | None = None,
                 torque_limits: dict | None = None, width: int = 320, height: int = 240, **task_kwargs):
        task_type = task_class(body, task)
        if render_mode is not None:
            checked_choice("render_mode", render_mode, self.metadata["render_modes"])
        if render_mode == "human" and not has_display():
            raise RuntimeError("render_mode='human' opens PyBullet's GUI, which needs a display and none is set "
                               "(DISPLAY / WAYLAND_DISPLAY); use render_mode='rgb_array', or run under xvfb-run")
        contact_model = checked_choice("contact_model", contact_model, CONTACT_MODELS)
        physics_dt = checked_number("physics_dt", record(body).physics_dt if physics_dt is None else physics_dt,
                                    1e-4, 0.02)
        frame_skip = checked_integer("frame_skip", max(1, round(DEFAULT_DT / physics_dt)) if frame_skip is None
                                     else frame_skip, 1, 100)
        width, height = checked_integer("width", width, 16, 4096), checked_integer("height", height, 16, 4096)
        variant = task_variant(body, task) if variant is None else variant
        self.params = body_parameters(body, variant).with_changes(link_masses, link_lengths)
        self.task = task_type(**task_kwargs)
        self.task.bind(self.params)
        self.terrain = Terrain(self.task.default_slope_deg if slope_deg is None else slope_deg, mu,
                               **self.task.terrain_features())
        if self.task.heading and (self.terrain.stairs is not None or any(self.terrain.slope_range)):
            raise ValueError(f"heading_deg must be 0 on a slope or stairs, which rise along +x; got "
                             f"{math.degrees(self.task.heading):g} with slope_deg={self.terrain.slope_range}")
        self.reward_weights = self._weights(reward_weights)
        self._reward_keys = {k: f"reward_{k}" for k in (*self.reward_weights, "success")}
        self.terminate_when_fallen = checked_bool("terminate_when_fallen", terminate_when_fallen)
        self.physics_dt, self.frame_skip = physics_dt, frame_skip
        self.dt = physics_dt * frame_skip
        self.render_mode, self.width, self.height = render_mode, width, height
        # this env's modes: "human" only where a display can show it (Gymnasium's check_env makes one of each)
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt)),
                         "render_modes": [m for m in self.metadata["render_modes"] if m != "human" or has_display()]}

        self._client = quiet_client(p.GUI if render_mode == "human" else p.DIRECT)
        client = self._client
        client.setGravity(0.0, 0.0, -GRAVITY)
        # sorted contact pairs: the solver's order must not depend on the broadphase's history (a reset after
        # other episodes would otherwise step differently from a fresh env's)
        client.setPhysicsEngineParameter(fixedTimeStep=physics_dt, numSubSteps=0, deterministicOverlappingPairs=1)
        self.ground = self.terrain.build(client)
        self.body = self._load_body(client, link_masses or link_lengths)
        limits = checked_mapping("torque_limits", torque_limits, self.body.torque_joint_names, MIN_TORQUE_LIMIT,
                                 MAX_TORQUE_LIMIT, "actuated joint")
        self.body.torque_limits = np.array([limits.get(n, limit) for n, limit in
                                            zip(self.body.torque_joint_names, self.body.torque_limits)])
        for link in [-1, *self.body.link_index.values()]:  # no drag: PyBullet's default damps every link
            client.changeDynamics(self.body.id, link, lateralFriction=1.0, restitution=0.0,
                                  linearDamping=0.0, angularDamping=0.0)
        # a spatial body's pads resist turning about the ground normal, as a contact patch does (PyBullet's
        # spinning friction, which combines as this lever times the ground's friction coefficient)
        load = self.body.total_mass * GRAVITY / len(self.body.pad_links)
        torsion = pad_torsion_lever(load) if self.body.floating else 0.0
        for link in self.body.pad_links:
            client.changeDynamics(self.body.id, link, contactStiffness=PAD_STIFFNESS, contactDamping=PAD_DAMPING,
                                  spinningFriction=torsion)
        for joint in self.body.movable:
            client.changeDynamics(self.body.id, joint, maxJointVelocity=MAX_JOINT_VELOCITY)
        self.contact_model = contact_model
        pads = SpatialThesisPads if self.body.floating else ThesisPads
        self._pads = pads(client, self.body, self.terrain, self.ground, physics_dt) if contact_model == "thesis" else None
        self._saved = client.saveState()

        n_act = len(self.body.torque_joints) + len(self.body.servo_joints)
        self.action_space = spaces.Box(-1.0, 1.0, (n_act,), np.float32)
        self.observation_names = (
            [f"q_{j}" for j in self.body.position_names] + [f"qd_{j}" for j in self.body.velocity_names]
            + [f"contact_{pad}" for pad in self.body.pad_names]
        )
        self.observation_space = spaces.Box(-np.inf, np.inf, (len(self.observation_names),), np.float32)
        self.torque_joint_names = self.body.torque_joint_names
        self._torques = np.zeros(len(self.body.torque_joints))
        self._torque_rates = [self.body.velocity_names.index(j) for j in self.torque_joint_names]  # in a reading's qd
        self._passive_positions = [self.body.position_names.index(j) for j in self.body.passive_joint_names]  # its q
        self._substep_joints = self.body.torque_joints + self.body.passive_joints  # read before each later physics step
        self._torso = self.body.body_link
        self._start_com = np.zeros(3)
        self._servo_forces = [EXTENSION_FORCE] * len(self.body.servo_joints)
        self._servo_gains = [1.0] * len(self.body.servo_joints)
        # bound once: BulletClient's attribute lookup costs more than these calls
        self._set_motors = functools.partial(p.setJointMotorControlArray, physicsClientId=client._client)
        self._step_simulation = functools.partial(p.stepSimulation, physicsClientId=client._client)
        self._reading = None
        self._finite_reading = None  # the last reading with a finite state: a non-finite step's observation
        self._balanced_steps = 0
        self.time = 0.0

    # -- copies -------------------------------------------------------------------
    def __reduce__(self):
        """Refused: the env's world lives in its own PyBullet client, which a copy cannot share or carry."""
        raise TypeError(f"{type(self).__name__} owns a PyBullet client and cannot be copied or pickled; make a "
                        f"second env with gymnasium.make(env.spec) or bipeds.make(body, task, **kwargs) (vector envs "
                        f"and SubprocVecEnv take env factories, which pickle)")

    def __deepcopy__(self, memo):
        self.__reduce__()

    def __copy__(self):
        self.__reduce__()

    # -- construction helpers -------------------------------------------------
    def _weights(self, weights: dict | None) -> dict[str, float]:
        """The task's reward weights, or with some replaced, scaled to sum to 1."""
        defaults = self.task.reward_weights
        if weights is None:
            return dict(defaults)
        merged = {**defaults, **checked_mapping("reward_weights", weights, defaults, 0.0, MAX_REWARD_WEIGHT, "term")}
        if sum(merged.values()) <= 0:
            raise ValueError(f"reward_weights must not all be zero, got {weights!r}")
        total = sum(merged.values())
        return {k: float(v) / total for k, v in merged.items()}

    def _load_body(self, client, customised: bool) -> Body:
        if not customised:
            return Body(client, self.params, urdf_path(self.params.name))
        handle, path = tempfile.mkstemp(suffix=".urdf", prefix=f"{self.params.key}-")
        try:
            with os.fdopen(handle, "w") as f:
                f.write(body_urdf(self.params))
            return Body(client, self.params, path)
        finally:
            os.unlink(path)

    # -- gymnasium API ----------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.body.drop_contacts()  # a previous episode's contacts must not warm-start this one
        self._client.restoreState(self._saved)
        self.terrain.reset(self.np_random)
        q, qd = self.task.initial_state(self.body, self.terrain, self.np_random)
        self.body.set_state(q, qd)
        self._client.performCollisionDetection()
        if self._pads is not None:
            self._pads.reset()
            self._pads.measure()
        self.time = 0.0
        self._torques = np.zeros(len(self.body.torque_joints))
        self._reading = self.body.read(self.ground, self._pads)
        self._start_com = self._reading.com_3d.copy()
        state = posture.assess(self._reading, self.task.body_goal)
        self._balanced_steps = 1 if state.balanced else 0
        self.task.start(self._reading)
        extras = self.task.measure(self._reading, state, self.time)
        self._finite_reading = self._reading
        success = self.task.succeeded(self._balanced_steps * self.dt)
        return self._observation(), self._info(self._reading, state.balanced, dict.fromkeys(self.reward_weights, 0.0),
                                               extras, success)

    def step(self, action):
        action = self._check_action(action)
        body = self.body
        n_torque = len(body.torque_joints)
        rates, positions = self._reading.qd.tolist(), self._reading.q.tolist()
        asked = [a * limit for a, limit in zip(action.tolist(), body.torque_limits.tolist())]
        torques = speed_envelope(asked, [rates[k] for k in self._torque_rates])
        springs = body.spring_torques([positions[k] for k in self._passive_positions])
        applied = np.array(torques)
        if body.servo_joints:
            stroke = action[n_torque:]
            targets = np.where(stroke < 0, -EXTENSION_RANGE[0], EXTENSION_RANGE[1]) * stroke
            self._set_motors(body.id, body.servo_joints, p.POSITION_CONTROL, targetPositions=targets,
                             forces=self._servo_forces, positionGains=self._servo_gains,
                             velocityGains=self._servo_gains)
        pushed = self.task.push_force != 0.0
        for k in range(self.frame_skip):
            if k:  # a motor's torque-speed curve and the springs act at every physics step: one read for both
                states = body.joint_states(self._substep_joints)
                torques = speed_envelope(asked, [state[1] for state in states[:n_torque]])
                springs = body.spring_torques([state[0] for state in states[n_torque:]])
                applied += torques
            self._set_motors(body.id, body.torque_joints, p.TORQUE_CONTROL, forces=torques)
            if body.passive_joints:  # 4.2.4's passive spring-dampers
                self._set_motors(body.id, body.passive_joints, p.TORQUE_CONTROL, forces=springs)
            push = self.task.external_force(self.time + k * self.physics_dt) if pushed else 0.0
            if push and body.floating:  # horizontal, at the body link's centre of mass
                self._push_spatial(push)
            elif push:  # horizontal in the world, given in the body link's frame
                pitch = float(self._reading.q[2])
                self._client.applyExternalForce(body.id, self._torso, [push * math.cos(pitch), 0.0,
                                                -push * math.sin(pitch)], [0.0, 0.0, 0.0], p.LINK_FRAME)
            if self._pads is not None:
                self._pads.apply(torques)
            self._step_simulation()
        self._torques = applied / self.frame_skip  # the control step's mean torque on each joint
        self.time += self.dt
        reading = self._reading = body.read(self.ground, self._pads)

        fastest = float(np.abs(reading.qd).max())  # NaN where a rate is NaN
        finite = math.isfinite(fastest) and bool(np.isfinite(reading.q).all())
        if not (finite and fastest <= MAX_RATE):
            reason = BLOW_UP_REASON
            state = None
            extras = {}
        else:
            state = posture.assess(reading, self.task.body_goal)
            reason = state.fall_reason if self.terminate_when_fallen else None
            extras = self.task.measure(reading, state, self.time)
        balanced = state is not None and state.balanced
        self._balanced_steps = self._balanced_steps + 1 if balanced else 0
        success = reason is None and self.task.succeeded(self._balanced_steps * self.dt)
        if state is None:
            weighted = dict.fromkeys(self.reward_weights, 0.0)
        else:
            terms = self.task.reward_terms(state, reading, action)
            terms["success"] = float(success)
            weights = self.reward_weights
            weighted = {k: weights[k] * v for k, v in terms.items()}
        info = self._info(reading, balanced, weighted, extras, success)
        if reason is not None:
            info["termination_reason"] = reason
        if finite:  # the state reached, a runaway one included; a non-finite one leaves the last finite state
            self._finite_reading = reading
        observation = self._observation(self._finite_reading)
        if self.render_mode == "human":
            self.render()
        return observation, float(sum(weighted.values())), reason is not None, False, info

    def _push_spatial(self, force: float) -> None:
        direction = self.task.push_direction
        if self._torso == -1:
            point, _ = self._client.getBasePositionAndOrientation(self.body.id)
        else:
            point = self._client.getLinkState(self.body.id, self._torso, computeForwardKinematics=1)[0]
        self._client.applyExternalForce(self.body.id, self._torso, [force * math.cos(direction),
                                        force * math.sin(direction), 0.0], point, p.WORLD_FRAME)

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' to make()")
            return None
        # follow the body along its plane's x at a fixed height above the ground under it (drops and hops
        # stay in view); a frontal body (its x the world's y) is seen from behind, a spatial one obliquely
        # from the front and above (CAMERA_SPATIAL_YAW, CAMERA_SPATIAL_PITCH), following its centre of mass
        com = self._reading.com_3d if self._reading is not None else np.zeros(3)
        x = float(self._reading.com[0]) if self._reading is not None else 0.0  # along the body's plane
        frontal = not self.body.floating and self.params.plane == "frontal"
        height = CAMERA_HEIGHT + (0.0 if frontal else self.terrain.height(x))
        target = [0.0, x, height] if frontal else [x, float(com[1]) if self.body.floating else 0.0, height]
        yaw = -90.0 if frontal else (CAMERA_SPATIAL_YAW if self.body.floating else 0.0)
        pitch = CAMERA_SPATIAL_PITCH if self.body.floating else CAMERA_PITCH
        view = self._client.computeViewMatrixFromYawPitchRoll(target, CAMERA_DISTANCE, yaw, pitch, 0.0, 2)
        projection = self._client.computeProjectionMatrixFOV(60.0, self.width / self.height, 0.05, 50.0)
        if self.render_mode == "human":
            self._client.resetDebugVisualizerCamera(CAMERA_DISTANCE, yaw, pitch, target)
            return None
        _, _, rgba, _, _ = self._client.getCameraImage(self.width, self.height, view, projection,
                                                       renderer=p.ER_TINY_RENDERER)
        return np.asarray(rgba, np.uint8).reshape(self.height, self.width, 4)[:, :, :3]

    def close(self):
        if getattr(self, "_client", None) is not None:
            self._client.disconnect()
            self._client = None

    # -- internals ---------------------------------------------------------------
    def _check_action(self, action) -> np.ndarray:
        """The action as float64 clipped to [-1, 1]; a wrong shape, dtype or a non-finite entry is refused."""
        shape = self.action_space.shape
        try:
            array = np.asarray(action)
        except (TypeError, ValueError):
            array = np.asarray(None)
        if array.dtype.kind not in "fiu":  # bool, complex, strings, objects
            raise ActionTypeError(f"action must be an array of {shape[0]} real numbers in [-1, 1], got {action!r}")
        if array.shape != shape:
            raise ValueError(f"action must have shape {shape}, got {array.shape}")
        if not np.isfinite(array).all():
            raise ValueError(f"action must be finite (no NaN or inf), got {array}")
        return np.minimum(np.maximum(array.astype(np.float64), -1.0), 1.0)

    def _observation(self, reading=None) -> np.ndarray:
        """The observation of ``reading`` (default: the last one)."""
        reading = self._reading if reading is None else reading
        return np.concatenate([reading.q, reading.qd, reading.pad_contact], dtype=np.float32)

    def _info(self, reading, balanced: bool, weighted: dict[str, float], extras: dict, success: bool) -> dict:
        info = {self._reward_keys[k]: v for k, v in weighted.items()}
        info.update(extras)
        info.update(
            time=self.time,
            balanced=balanced,
            is_success=success,
            com=reading.com, com_velocity=reading.com_velocity,
            link_angles=reading.link_angles, link_rates=reading.link_rates,
            pad_forces=reading.pad_forces, pad_contact=reading.pad_contact,
            torques=self._torques, slope_deg=self.terrain.slope_deg, mu=self.terrain.mu,
        )
        if self.body.floating:
            roll, pitch, yaw = body_rpy(reading.body_rotation)
            info.update(com=reading.com_3d, com_velocity=reading.com_velocity_3d, pad_forces=reading.pad_forces_3d,
                        pad_positions=reading.pad_positions_3d, body_rpy=np.array([roll, pitch, yaw]), yaw=yaw,
                        lateral_drift=lateral_offset(reading.com_3d - self._start_com, self.task.heading))
        return info


def body_rpy(rotation: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch and yaw (rad; ``rotation`` = Rz(yaw) Ry(pitch) Rx(roll)) of the body link from upright."""
    pitch = math.asin(max(-1.0, min(1.0, -float(rotation[2, 0]))))
    return math.atan2(float(rotation[2, 1]), float(rotation[2, 2])), pitch, yaw_of(rotation)
