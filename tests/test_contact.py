"""The thesis' ground model (4.3): anchored spring-damper pads, ``contact_model="thesis"``."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import bipeds
from bipeds.baselines import reference_policy
from bipeds.envs.terrain import Stairs, Terrain
from bipeds.urdf.parameters import GRAVITY, PAD_STIFFNESS


def run(env, seed, steps, policy=None, each=None):
    policy = policy or reference_policy(env)
    obs, info = env.reset(seed=seed)
    policy.reset()
    for _ in range(steps):
        obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
        if each is not None:
            each(info)
        if terminated or truncated:
            break
    return info


def test_a_standing_body_rests_on_springs_that_carry_its_weight():
    env = bipeds.make("b2d-7link", "balance", contact_model="thesis", scenario="still")
    try:
        info = run(env, seed=0, steps=480)
        body = env.unwrapped.body
        weight = body.total_mass * GRAVITY
        assert info["pad_contact"].all()
        assert info["pad_forces"][:, 1].sum() == pytest.approx(weight, rel=0.01)
        # no pad pushes sideways: heel and toe, anchored on one rigid foot, are not squeezed together
        assert np.abs(info["pad_forces"][:, 0]).max() < 0.002 * weight
        # no pad is held up by PyBullet's contact: each sinks by its own force over the stiffness
        sunk = body.params.pads[0].radius - env.unwrapped._reading.pad_positions[:, 1]
        np.testing.assert_allclose(sunk, info["pad_forces"][:, 1] / PAD_STIFFNESS, atol=2e-4)
    finally:
        env.close()


@pytest.mark.parametrize("mu, scenario, holds", [(1.0, "random", True), (0.1, "thesis", False)])
def test_a_pad_holds_its_touchdown_point_and_slides_only_at_the_friction_limit(mu, scenario, holds):
    """4.3: the touchdown point is kept unless the forces exceed what friction supports.  The pad is a
    disc on the shank, so holding it means rolling: its centre moves by -radius x the shank's turn."""
    env = bipeds.make("m2d-3link", "drop", contact_model="thesis", scenario=scenario, mu=mu)
    try:
        radius = env.unwrapped.params.pads[0].radius
        points, ratios, airborne = [], [], []

        def record(info):
            x = float(env.unwrapped._reading.pad_positions[0, 0])
            if info["pad_contact"][0]:
                force = info["pad_forces"][0]
                rolled = radius * info["link_angles"][2]  # the shank's absolute angle, counter-clockwise
                if not points:  # the control step it touched in carried it this far, part of it before touching
                    airborne.append(abs(x - airborne.pop()))
                points.append(x + rolled)
                ratios.append(abs(force[0]) / force[1])
            elif not points:
                airborne[:] = [x]

        info = run(env, seed=0, steps=600, each=record)
        assert max(ratios) <= mu + 1e-9
        moved = abs(points[-1] - points[0])  # from the end of the control step it touched in to the end
        if holds:  # back where it landed, within 6 mm and that control step's travel
            assert info["is_success"] and moved < 0.006 + airborne[0]
        else:
            assert max(ratios) == pytest.approx(mu) and moved > 0.05
    finally:
        env.close()


def test_the_pads_stand_on_treads_and_push_off_risers():
    flight = Terrain(stairs=Stairs("up", rise=0.1, run=0.5, steps=2, start=1.0))
    depth, normal = flight.penetration(np.array([1.25, 0.11]), 0.02)  # on the first tread, 1 cm deep
    assert depth == pytest.approx(0.01) and np.allclose(normal, [0.0, 1.0])
    depth, normal = flight.penetration(np.array([0.99, 0.05]), 0.02)  # against its riser, from below
    assert depth == pytest.approx(0.01) and np.allclose(normal, [-1.0, 0.0])
    depth, _ = flight.penetration(np.array([0.5, 0.05]), 0.02)  # above the landing, clear
    assert depth == pytest.approx(-0.03)
    incline = Terrain(slope_deg=10.0)
    depth, normal = incline.penetration(np.array([1.0, np.tan(np.radians(10.0))]), 0.02)
    assert depth == pytest.approx(0.02) and np.allclose(normal, incline.normal(1.0))


@pytest.mark.parametrize("env_id", ["bipeds/M2D4Link-Drop-v0", "bipeds/B2D7Link-Stairs-v0", "bipeds/BF2D3Link-Balance-v0"])
def test_envs_on_the_thesis_ground_pass_the_checkers_and_repeat(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env, other = gym.make(env_id, contact_model="thesis"), gym.make(env_id, contact_model="thesis")
    try:
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
        first = run(env.unwrapped, seed=3, steps=120)
        run(other.unwrapped, seed=4, steps=60)  # a previous episode must not leak into the next
        second = run(other.unwrapped, seed=3, steps=120)
        np.testing.assert_array_equal(first["pad_forces"], second["pad_forces"])
        np.testing.assert_array_equal(first["com"], second["com"])
    finally:
        env.close()
        other.close()


def test_an_unknown_contact_model_is_refused():
    with pytest.raises(ValueError, match="contact_model"):
        bipeds.make("m2d-2link", "drop", contact_model="rigid")


def test_the_reference_policies_balance_and_walk_on_the_thesis_ground():
    """The Table 6.2 drop lands and balances, and b2d-7link walks its 2 m, on the thesis' pads."""
    drop = bipeds.make("m2d-2link", "drop", contact_model="thesis", scenario="thesis")
    walk = bipeds.make("b2d-7link", "walk", contact_model="thesis")
    try:
        assert run(drop, seed=0, steps=600)["is_success"]
        info = run(walk, seed=0, steps=1440)
        assert info["is_success"] and info["pad_contact"].any()
    finally:
        drop.close()
        walk.close()
