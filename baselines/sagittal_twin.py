"""A spatial body balanced, walked or hopped by its planar twin's sagittal controller and its own frontal one (5.11, 6.4.1).

The thesis balanced b3d-3link with "the same sagittal plane controller as the
3-link planar biped" and proposed sagittal and frontal controllers acting
independently (5.11).  Here:

* **Sagittal**: the spatial body is seen in the vertical plane along its heading
  (in flight, the heading it left the ground with; the hip's x and z, the body
  link's pitch, the sagittal joints, the pads' contacts); the planar twin's reference policy acts on that projection (a
  monoped's landing and pinned-foot LQR, :mod:`bipeds.baselines.monoped`; a biped's
  virtual leg, :mod:`bipeds.baselines.biped_balance`) and its torques drive the
  spatial body's sagittal joints.  The twin's link table is the spatial body's own
  masses and lengths (the names are the same), so its gains follow
  ``link_masses`` / ``link_lengths``.
  In the flight of a landing (a drop, a balance, a hop's stop) the projection's root velocity is
  shifted so that the twin's centre of mass moves as the spatial body's does, for the 5.6.2 foot
  placement it lands by: the twin does not see the frontal hips swing the legs, nor the body's roll
  and yaw, and its own reading of its centre of mass's velocity strays from the body's as they move.
  The walking and hopping gaits keep the twin's own reading, on which they were tuned.
* **Frontal**: where the body has frontal joints, the frontal LQR of its own pinned
  model (:mod:`bipeds.baselines.spatial_balance`, the mirror-odd part; its torques
  are odd combinations, which the twin's virtual leg does not feel) and, in
  flight, the 5.6.2 foot placement across the body on the frontal joints.
  b3d-3link has no frontal joint: nothing controls its frontal plane, so a twist
  whose projected centre of mass stays between the feet settles on the ground and
  a larger one falls (6.4.1).
* **Walking**: the twin's walking state machine (:mod:`bipeds.baselines.walking`, its
  first double support a standing start of ``START_SHIFT_TIME``) in the sagittal
  plane, and the frontal stepping of :mod:`bipeds.baselines.spatial_walking` on the
  frontal hips, told by the state machine which leg stands and which swings.  The
  sagittal plane is the body's own heading: nothing turns the body back to the
  task's heading (the bodies walking so have no hip yaw joint), so a drift of
  heading goes uncorrected.
* **Hopping** (the spatial monopeds): the twin's Raibert controller (:mod:`bipeds.baselines.hopping`)
  in a vertical plane, and Raibert's placement and attitude across it on the frontal hip
  (:mod:`bipeds.baselines.spatial_hopping`).  No leg has a yaw joint.  A jointed leg's knee
  bends in the body's own sagittal plane, so its
  planes lie along the body's heading (in flight, the one it left the ground with) and the
  commanded velocity along the task's heading is resolved into them (its cosine share
  forward, its sine share sideways): its hops turn the light body by turns (the knee's and
  the frontal hip's axes tilt as the leg swings), and a body turned off the line hops along
  it with its foot placed obliquely (on planes along the task's heading the twin reads a
  turned body's knee as bending in that plane, and m3d-3link falls within 3-7 s).  The
  telescoping leg (m3d-2link) bends nowhere: its planes stay on the task's heading, and
  the sideways force of its stance turns the body back to it (the frontal plane's yaw
  term).
  After a ``stop_time`` the twin lands and the frontal LQR balances as in a drop, from the flight it
  lands in.
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.baselines.biped_balance import DoubleSupportReference
from bipeds.baselines.hopping import HoppingReference
from bipeds.baselines.monoped import MonopedReference
from bipeds.baselines.spatial_balance import SpatialReference
from bipeds.baselines.spatial_hopping import FrontalHopping
from bipeds.baselines.spatial_walking import START_SHIFT_TIME, FrontalStepping
from bipeds.baselines.walking import WalkingReference
from bipeds.urdf.bodies import body_parameters, record
from bipeds.urdf.kinematics import PlanarKinematics
from bipeds.urdf.model import FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES
from bipeds.urdf.pinned import PinnedBody
from bipeds.urdf.rotations import body_rotation, quaternion_matrix, unturn, yaw_of
from bipeds.urdf.planar import PITCH_AXIS, planar_model


def twin_parameters(params):
    """The planar twin's link table with the spatial body's masses and lengths (same link names)."""
    twin = record(params.key).sagittal_twin
    table = body_parameters(twin.body, twin.variant)
    links = params.links
    return table.with_changes({n: s.mass for n, s in links.items()}, {n: s.length for n, s in links.items()})


class SagittalTwinReference:
    """``predict(obs) -> (action, state)`` in the shape of a stable-baselines3 policy (see module docstring)."""

    def __init__(self, env):
        base = env.unwrapped
        self.params = base.params
        self.torque_joint_names = base.torque_joint_names
        self._limits = base.body.torque_limits
        planar = twin_parameters(self.params)
        model = planar_model(planar)
        self._planar_joints = tuple(j.name for j in model.movable_joints)
        self._twin = PlanarKinematics(planar, self._planar_joints)
        names = ([f"q_{j}" for j in self._planar_joints] + [f"qd_{j}" for j in self._planar_joints]
                 + [f"contact_{link.name}" for link in model.pads])
        driven = [j for j in model.body_joints if j.torque_driven]
        torque_names = tuple(j.name for j in driven)
        self._planar_limits = np.array([j.torque_limit for j in driven])
        hopping = base.task.reference == "hopping"
        if hopping:
            self.planar = HoppingReference(planar, names, torque_names, self._planar_limits, base.dt,
                                           base.task.command, base.terrain.mean_slope, base.task.stop_time,
                                           base.terrain.stairs)
        elif base.task.walks:
            self.planar = WalkingReference(planar, names, torque_names, self._planar_limits, base.dt,
                                           base.task.command, base.terrain.stairs, start_time=START_SHIFT_TIME)
        else:
            twin = DoubleSupportReference if planar.legs else MonopedReference
            self.planar = twin(planar, names, torque_names, self._planar_limits, base.dt)
        self._lands = not hopping and not base.task.walks  # the twin lands and balances: a drop, a balance
        # a spatial joint turning about the planar pitch axis counts as the twin's joint, one about the
        # opposite axis with its sign reversed
        spec = {j.name: j for j in base.body.model.joints}
        axes = base.body.joint_axes()
        self._sign = {n: float(np.sign(axes[n] @ np.asarray(PITCH_AXIS))) for n in torque_names}
        self._joints = base.body.joint_names
        self._n_q, self._n_qd = len(base.body.position_names), len(base.body.velocity_names)
        self._base_com = np.asarray(base.body.model.links[0].inertial.com, float)
        self._rest = self.params.rest_rotation
        self._sagittal_rows = [self.torque_joint_names.index(n) for n in torque_names]
        self.frontal = self.stepping = self.hopping = None
        frontal = any(spec[n].role.startswith("frontal") for n in self.torque_joint_names)
        if hopping:  # a jointed leg's planes on the body's heading, the telescoping leg's on the task's
            self._task_heading = base.task.heading
            self._body_planes = self.planar.extension is None
            self.hopping = FrontalHopping(self.params, self.torque_joint_names, base.dt, self.planar.speed_gain,
                                          jointed=self._body_planes)
        elif base.task.walks and any(spec[n].role == "frontal_hip" for n in self.torque_joint_names):
            self.stepping = FrontalStepping(self.params, self.torque_joint_names, base.dt)
        if frontal and self.stepping is None and (not hopping or base.task.stop_time is not None):
            # the balance's frontal LQR, or a hop's after its stop (the twin's landing)
            self.frontal = SpatialReference(self.params, base.observation_names, self.torque_joint_names,
                                             self._limits, base.dt, frontal_only=True)
        # the body whose centre of mass a landing's projection reads: the frontal LQR's where there is one
        lands = self._lands or (hopping and base.task.stop_time is not None)
        self._spatial = None if not lands else (self.frontal.body if self.frontal is not None
                                                else PinnedBody(self.params, self.torque_joint_names))
        self.planes = "sagittal (the planar twin's controller)" + (" and frontal" if frontal else "")
        self._headings = []  # per environment, the held flight heading (flight_headings)

    @classmethod
    def for_env(cls, env) -> "SagittalTwinReference":
        return cls(env)

    def reset(self) -> None:
        self._headings = []
        self.planar.reset()
        if self.frontal is not None:
            self.frontal.reset()
        if self.hopping is not None:
            self.hopping.reset()

    def heading(self, obs: np.ndarray) -> float:
        """The yaw (rad) of the spatial body's body link."""
        return yaw_of(body_rotation(obs, self._rest))

    def projection(self, obs: np.ndarray, heading: float | None = None, landing: bool = False) -> np.ndarray:
        """The planar twin's observation of the spatial body's sagittal plane: the vertical plane along
        ``heading`` (default: the body's own, :meth:`heading`); ``landing``: in flight with the spatial body's
        centre of mass velocity (module docstring; on the ground the twin's balance reads no root velocity)."""
        q, qd = obs[: self._n_q], obs[self._n_q: self._n_q + self._n_qd]
        contact = obs[self._n_q + self._n_qd:]
        R = quaternion_matrix(q[3:7])
        lever = R @ self._base_com
        body = R @ self._rest.T
        turn = unturn(yaw_of(body) if heading is None else heading)
        hip = turn @ (q[:3] - lever)
        (wx, wy, wz), (lx, ly, lz) = qd[3:6].tolist(), lever.tolist()
        hip_velocity = turn @ (qd[:3] - np.array([wy * lz - wz * ly, wz * lx - wx * lz, wx * ly - wy * lx]))  # w x lever
        up, rate = turn @ body[:, 2], turn @ qd[3:6]
        pitch = -math.atan2(up[0], up[2])  # the planar pitch turns about -y: positive leans back
        joints = dict(zip(self._joints, q[FREE_BASE_POSITIONS:]))
        rates = dict(zip(self._joints, qd[FREE_BASE_VELOCITIES:]))
        positions = {"root_x": hip[0], "root_z": hip[2], "root_pitch": pitch}
        velocities = {"root_x": hip_velocity[0], "root_z": hip_velocity[2], "root_pitch": -rate[1]}
        for name in self._planar_joints[3:]:
            sign = self._sign.get(name, 1.0)
            positions[name], velocities[name] = sign * joints[name], sign * rates[name]
        planar_q = np.array([positions[j] for j in self._planar_joints])
        planar_qd = np.array([velocities[j] for j in self._planar_joints])
        if landing and not (contact > 0.5).any():
            _, seen = self._twin.center_of_mass(planar_q, planar_qd)
            moving = turn @ self._spatial.com_velocity(q, qd)
            planar_qd[:2] += (moving[0] - seen[0], moving[2] - seen[1])  # root_x, root_z
        return np.concatenate([planar_q, planar_qd, contact])

    def flight_headings(self, batch: np.ndarray, episode_start=None) -> list[float | None]:
        """Per environment, the sagittal plane's heading: in flight the body's heading when it left the
        ground (held, because the torso yaws in reaction to the legs' swing, and a plane turning with it
        would move the 5.6.2 goals and so the swing that turns it), on the ground ``None`` (the body's
        own heading)."""
        if len(self._headings) != len(batch):
            self._headings = [None] * len(batch)
        starting = (np.zeros(len(batch), bool) if episode_start is None
                    else np.asarray(episode_start, dtype=bool).reshape(-1))
        for k, obs in enumerate(batch):
            if (obs[self._n_q + self._n_qd:] > 0.5).any():
                self._headings[k] = None
            elif starting[k] or self._headings[k] is None:
                self._headings[k] = self.heading(obs)
        return list(self._headings)

    def _starting(self, phase) -> float | None:
        """How far a walk's weight shift has gone (0 .. 1) in its first double support, then ``None``."""
        return phase.time / self.planar.start_time if not phase.footholds else None

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        observation = np.asarray(observation, dtype=float)
        batch = observation.reshape(-1, observation.shape[-1])
        headings = self.flight_headings(batch, episode_start)
        landing = [self._lands] * len(batch)
        shares = None
        if self.hopping is not None:
            starting = (np.zeros(len(batch), bool) if episode_start is None
                        else np.asarray(episode_start, dtype=bool).reshape(-1))
            landing = [self.planar.lands(k, len(batch)) and not starting[k] for k in range(len(batch))]
            headings = [self.heading(o) if held is None else held for held, o in zip(headings, batch)]
            if not self._body_planes:  # the task's heading; from a stop's landing on, a drop's
                headings = [held if lands else self._task_heading for held, lands in zip(headings, landing)]
            turns = [self._task_heading - heading for heading in headings]
            shares = [math.cos(turn) for turn in turns]
        planar = np.array([self.projection(o, h, lands) for o, h, lands in zip(batch, headings, landing)])
        hop_shares = {} if shares is None else {"shares": shares}  # only the hop's reference takes them
        planar_actions, state = self.planar.predict(planar, state, episode_start, deterministic, **hop_shares)
        planar_actions = planar_actions.reshape(len(batch), -1)
        n = len(self._planar_limits)
        signs = np.array(list(self._sign.values()))
        if self.frontal is not None:
            self.frontal.start(len(batch), episode_start)
        if self.hopping is not None:
            self.hopping.start(len(batch), episode_start)
        actions = np.zeros((len(batch), len(self.torque_joint_names) + planar_actions.shape[1] - n), np.float32)
        for k, obs in enumerate(batch):
            torques = np.zeros(len(self.torque_joint_names))
            torques[self._sagittal_rows] = signs * planar_actions[k, :n] * self._planar_limits
            hop = self.planar.phase(k) if self.hopping is not None else None
            if hop is not None and hop.phase != "landing":
                q, qd = obs[: self._n_q], obs[self._n_q: self._n_q + self._n_qd]
                torques += self.hopping.torques(q, qd, headings[k], hop.phase, self.planar.stance_time(hop), k,
                                                math.sin(turns[k]) * hop.goal_speed, self._task_heading)
            elif self.frontal is not None:  # mirror-odd torques: the twin's virtual leg does not feel them
                torques += self.frontal.torques(obs, k)
            if self.stepping is not None:
                phase = self.planar.phase(k)
                torques += self.stepping.torques(obs[: self._n_q], obs[self._n_q: self._n_q + self._n_qd],
                                                 phase.stance, phase.lifted and not phase.double,
                                                 starting=self._starting(phase))
            actions[k, : len(torques)] = np.clip(torques / self._limits, -1.0, 1.0)
            actions[k, len(torques):] = planar_actions[k, n:]
        return (actions if observation.ndim == 2 else actions[0]), state
