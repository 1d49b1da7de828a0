"""LQR balance gains are computed from the model and reproduce the thesis' print."""

import json
import subprocess
import sys

import numpy as np
import pytest

from bipeds.baselines import balance_gains
from bipeds.urdf.bodies import BODIES

# printed in 6.1.1 and 6.1.2 (the thesis' torque is on the upper link, ours on the
# lower one, so the signs are opposite; rows and columns are in the same order)
PRINTED_2LINK = np.array([[-294.5143, -118.9444, -235.6323, -118.9479]])
PRINTED_3LINK = np.array([
    [-168.5296, -65.8193, -123.6359, -52.8219, -240.3729, -119.7646],
    [-181.5390, -70.3867, -159.4774, -69.5638, -269.1284, -135.0904],
])
PRINTED_4LINK = np.array([  # eq 6.1
    [17.8038, 7.1969, 15.2621, 6.6787, 30.9067, 15.2596],
    [-56.9720, -20.9904, -26.6208, -10.8044, -53.9009, -29.3360],
    [-70.1822, -25.7101, -62.4963, -27.6289, -83.9374, -45.5954],
])


@pytest.mark.parametrize("key, printed", [("m2d-2link", PRINTED_2LINK), ("m2d-3link", PRINTED_3LINK)])
def test_computed_gains_match_the_printed_ones(key, printed):
    gains = balance_gains(BODIES[key])
    np.testing.assert_allclose(-gains.K, printed, rtol=0, atol=1e-3)


def test_4link_gains_are_close_to_eq_6_1():
    """The thesis' 4-link model decouples the foot (4.2.1); ours pins the ankle: within 7.5 %
    (median 1.8 %; the body-rate column differs most)."""
    K = -balance_gains(BODIES["m2d-4link"]).K
    assert np.all(np.sign(K) == np.sign(PRINTED_4LINK))
    assert np.max(np.abs(K - PRINTED_4LINK) / np.abs(PRINTED_4LINK)) < 0.075


@pytest.mark.parametrize("key", sorted(BODIES))
def test_closed_loop_is_stable(key):
    gains = balance_gains(BODIES[key])
    closed = gains.model.A - gains.model.B @ gains.K
    assert np.max(np.linalg.eigvals(closed).real) < 0
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(closed)), np.sort_complex(gains.closed_loop_poles),
                               rtol=1e-6)


@pytest.mark.parametrize("key", sorted(BODIES))
def test_sampled_design_is_stable_at_the_control_rate(key):
    import control

    gains = balance_gains(BODIES[key], dt=1 / 120)
    discrete = control.c2d(control.ss(gains.model.A, gains.model.B, np.eye(len(gains.model.A)), 0), 1 / 120)
    assert np.max(np.abs(np.linalg.eigvals(discrete.A - discrete.B @ gains.K))) < 1


def test_gains_follow_the_body_parameters():
    heavier = BODIES["m2d-2link"].with_changes(masses={"torso": 3.0})
    assert not np.allclose(balance_gains(heavier).K, balance_gains(BODIES["m2d-2link"]).K, rtol=1e-3)


def test_cli_gains_json():
    out = subprocess.run([sys.executable, "-m", "bipeds.cli", "gains", "m2d-3link", "--json"],
                         capture_output=True, text=True, check=True).stdout
    data = json.loads(out[out.index("{"):])
    assert data["inputs"] == ["knee", "hip"]
    assert data["states"][0] == "theta_shank" and len(data["K"]) == 2 and len(data["closed_loop_eigenvalues"]) == 6
    np.testing.assert_allclose(-np.array(data["K"]), PRINTED_3LINK, rtol=2e-5, atol=2e-3)


def test_frontal_weights_hold_the_body_as_6_2_4_says():
    """6.2.4's Q (50, 8, 2000, 5, 50, 5) is on the states of eqs 4.107-4.109 (stance leg, body, free leg):
    its 2000 keeps the body near its equilibrium, as the text says."""
    from bipeds.baselines.biped_balance import one_foot_gains

    gains = one_foot_gains(BODIES["bf2d-3link"])
    weight = dict(zip(gains.model.states, np.diag(gains.Q)))
    assert weight["theta_torso"] == 2000.0 and weight["theta_left_leg"] == 50.0
    assert weight["dtheta_left_leg"] == 8.0 and weight["theta_right_leg"] == 50.0
