"""The reference policies do what the thesis says they do (seeded, short runs)."""

import math

import numpy as np
import pytest

import bipeds
from bipeds.baselines import reference_policy
from bipeds.baselines.landing import touchdown_angle
from bipeds.train.evaluate import run_episode
from bipeds.urdf.parameters import GRAVITY


def outcome(body, task, seed=0, **kwargs):
    env = bipeds.make(body, task, **kwargs)
    try:
        return run_episode(env, reference_policy(env), seed)[0]
    finally:
        env.close()


def test_2link_thesis_drop_lands_and_balances():
    """Table 6.2: launched at 2 m/s forward, 5 m/s up; balance action settles (6.1.1: ~3.5 s)."""
    metrics = outcome("m2d-2link", "drop", scenario="thesis")
    assert metrics.is_success and not metrics.fell
    assert 1.0 < metrics.time_to_balance < 4.0
    assert metrics.distance > 1.5  # it really travelled before landing


@pytest.mark.xfail(strict=True, reason=(
    "known limitation (Table 6.4): the foot lands on the 5.6.2 point, but with the body pitched ~0.4 rad "
    "forward by the leg's swing (conserved momentum); at the impact the LQR's leg and body errors cancel, so it "
    "asks under 60 N m while the leg folds and the CG never vaults over the foot; even a pinned foot falls, and so "
    "do fixed touchdown poses (hip 0.9-1.1 rad, knee +-0.35-0.55 rad) and the thesis' ground model (see the notes)"))
def test_thesis_drop_of_the_3link():
    assert outcome("m2d-3link", "drop", scenario="thesis").is_success


def test_thesis_drop_of_the_4link():
    """Table 6.6: the body lands pitched ~0.9 rad forward on a crouched leg and its foot, and recovers."""
    metrics = outcome("m2d-4link", "drop", scenario="thesis")
    assert metrics.is_success and metrics.distance > 1.5


@pytest.mark.parametrize("body", ["m2d-2link", "m2d-3link", "m2d-4link"])
def test_zero_velocity_drop_balances(body):
    assert outcome(body, "drop", scenario="still").is_success


@pytest.mark.parametrize("body", ["m2d-2link", "m2d-3link", "m2d-4link"])
@pytest.mark.parametrize("seed", [0, 1])
def test_balance_survives_perturbation_and_push(body, seed):
    metrics = outcome(body, "balance", seed=seed)
    assert metrics.is_success and not metrics.fell


@pytest.mark.parametrize("body", ["m2d-2link", "m2d-3link", "m2d-4link"])
def test_drop_onto_a_gentle_slope(body):
    assert outcome(body, "slope_drop", scenario="still", slope_deg=5.0).is_success


def test_knee_monoped_lands_its_seeded_drops():
    """Seeded drops from 0.05-0.5 m at up to 1 m/s sideways and 2 m/s up: the flight servos, at their long-flight
    15 rad/s, landed the foot still swinging at 0.6-1.2 m/s past the CG in flights of 0.15-0.25 s, and the
    ground's friction flung the body (5 of these 10 balanced); stiffened to settle by touchdown, 9 do."""
    assert sum(outcome("m2d-3link", "drop", seed=seed).is_success for seed in range(10)) >= 8


def test_short_flight_lands_the_foot_on_the_placement_point_at_rest():
    """A 0.17 s flight (seed 3): the settling servos put the foot on the 5.6.2 point, 4 cm ahead of the
    CG, with the leg at rest; tuned per joint in continuous time they overshot it by 2.5-5.5 cm."""
    env = bipeds.make("m2d-3link", "drop")
    policy = reference_policy(env)
    observation, info = env.reset(seed=3)
    n = policy.n
    for _ in range(60):
        q, qd = observation[:n].astype(float), observation[n:2 * n].astype(float)
        goal = policy.touchdown_pose(q, qd, policy.time_to_touchdown(q, qd))
        action, _ = policy.predict(observation)
        observation, _, _, _, info = env.step(action)
        if info["pad_contact"].any():
            break
    assert info["pad_contact"].any()

    def foot_ahead(pose):
        cg, _ = policy.kin.center_of_mass(pose, np.zeros_like(pose))
        return policy.kin.point(policy.kin.frames(pose), policy.pin_link, policy.pin_along)[0] - cg[0]

    assert foot_ahead(goal) == pytest.approx(0.04, abs=0.01)
    assert abs(foot_ahead(q) - foot_ahead(goal)) < 0.01
    assert np.abs(qd[3:]).max() < 0.5  # hip and knee at rest


def test_knee_monoped_lands_a_fast_sideways_drop():
    """Dropped 0.3 m moving 2 m/s sideways (a 0.25 s flight): 0 of 8 seeds balanced while the flight
    servos, per joint, overshot the touchdown pose; decoupled, 5 of 8 do (8 before the balance torque cap)."""
    fast = dict(vx_range=(2.0, 2.0), vz_range=(0.0, 0.0), drop_height=(0.3, 0.3), reset_noise_scale=0.02)
    assert all(outcome("m2d-3link", "drop", seed=seed, **fast).is_success for seed in range(2))


CENTRED_DROP = dict(vx_range=(0.0, 0.0), vz_range=(0.0, 0.0), reset_noise_scale=0.0, drop_height=(0.2, 0.2))


@pytest.mark.parametrize("body", ["m2d-2link", "m2d-3link", "m2d-4link"])
def test_low_friction_balances_when_the_cg_lands_over_the_foot(body):
    """6.2.5: with the CG landing near the foot all systems balanced down to mu = 0.1 ..."""
    assert outcome(body, "drop", mu=0.1, **CENTRED_DROP).is_success


def test_seeded_drops_balance_on_low_friction():
    """At mu = 0.1 the LQR's torques, alternating in sign at the control rate on a touching but unloaded
    foot, slipped it: 0 of these 4 balanced on m2d-4link before they were smoothed (TORQUE_SMOOTHING)."""
    assert sum(outcome("m2d-4link", "drop", seed=seed, mu=0.1).is_success for seed in range(4)) >= 3


def test_knee_monoped_balances_seeded_drops_on_low_friction():
    """At mu = 0.2 the knee monoped's LQR, saturating the 250 N m joints in alternating kicks as the foot slid
    at touchdown, threw the foot off the ground: 0 of these 4 balanced before its torque was capped
    (BALANCE_TORQUE_CAP)."""
    assert sum(outcome("m2d-3link", "drop", seed=seed, mu=0.2).is_success for seed in range(4, 8)) >= 3


def test_low_friction_fails_when_the_landing_is_offset():
    """... while recovering from a large contact offset needed far more friction: the thesis drop lands at
    2 m/s with the foot well ahead of the CG.  (The still drop's offset no longer shows it: since the balance
    torques stopped chattering at the control rate, it balances at mu = 0.1.)"""
    assert not outcome("m2d-2link", "drop", scenario="thesis", mu=0.1).is_success
    assert outcome("m2d-2link", "drop", scenario="thesis", mu=1.0).is_success


def test_reference_policy_uses_only_the_observation():
    env = bipeds.make("m2d-3link", "drop", scenario="thesis")
    policy = reference_policy(env)
    try:
        obs, _ = env.reset(seed=0)
        action, _ = policy.predict(obs.copy())
        again, _ = reference_policy(env).predict(obs.copy())
        np.testing.assert_array_equal(action, again)
        batch, state = policy.predict(np.stack([obs, obs]), state=None, episode_start=np.array([True, True]))
        np.testing.assert_array_equal(batch[0], batch[1])
        assert env.action_space.contains(action)
    finally:
        env.close()


def test_touchdown_angle_solves_eq_5_19():
    height, vx, vz, l_cg = 1.8, 2.0, 1.0, 1.4
    theta = touchdown_angle(height, vx, vz, l_cg)
    vz_td = -math.sqrt(vz**2 + 2 * GRAVITY * (height - l_cg * math.cos(theta)))  # eq 5.12
    lhs = (vz_td * math.sin(theta) + vx * math.cos(theta)) ** 2  # eq 5.19
    assert lhs == pytest.approx(2 * GRAVITY * l_cg * (1 - math.cos(theta)), rel=1e-6)
    assert 0.0 < theta < 0.5  # foot ahead of the CG when moving forward
    assert touchdown_angle(height, -vx, vz, l_cg) == pytest.approx(-theta)
    assert touchdown_angle(height, 0.0, vz, l_cg) == pytest.approx(0.0, abs=1e-12)


def test_faster_landings_need_the_foot_further_ahead():
    angles = [touchdown_angle(1.5, vx, 0.0, 1.3) for vx in (0.5, 1.0, 2.0)]
    assert angles == sorted(angles)
