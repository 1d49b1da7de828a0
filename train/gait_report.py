"""Gait measurement of the walking reference against the human gait (thesis 3.2, 6.6).

One steady walk per biped (the planar walkers and b3d-7link): the phase fractions and step rate of the gait
tracker (bipeds.envs.gait), the vertical ground reaction force of one leg
over its cycle in body weights (Fig 6.68: human walking is double-peaked
near 1.3 body weights), and for b2d-7link the hip, knee and ankle paths of
one leg normalised by step length and hip height (Fig 6.67).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from bipeds.baselines import reference_policy  # noqa: E402
from bipeds.envs.registry import env_id  # noqa: E402
from bipeds.train.evaluate import run_episode  # noqa: E402
from bipeds.urdf.kinematics import PlanarKinematics  # noqa: E402
from bipeds.urdf.parameters import GRAVITY  # noqa: E402

WALKERS = ("b2d-3link", "b2d-5link", "b2d-7link", "b3d-7link")
STEADY_FROM = 4.0  # s: cycles before this are the start from standing
HUMAN = {"stance": "~60 %", "swing": "~40 %", "double support": "~25 %", "step rate": "80-100 steps/min",
         "step length": "0.65-0.95 m", "GRF peak": "two peaks ~1.3 / ~1"}  # 3.2, 6.6.3
CYCLE_POINTS = 101  # samples per normalised cycle


def leg_cycles(time, loads, threshold: float = 1e-3):
    """(start, end) indices of the complete cycles of one leg: touchdown to touchdown after STEADY_FROM."""
    down = loads > threshold
    touchdowns = [k for k in range(1, len(down)) if down[k] and not down[k - 1] and time[k] >= STEADY_FROM]
    return list(zip(touchdowns[:-1], touchdowns[1:]))


def resample(values, start: int, end: int) -> np.ndarray:
    """``values[start:end]`` stretched onto CYCLE_POINTS samples of 0..100 % of the cycle."""
    phase = np.linspace(0.0, 1.0, end - start)
    return np.interp(np.linspace(0.0, 1.0, CYCLE_POINTS), phase, np.asarray(values[start:end], dtype=float))


def measure(body: str, seed: int = 0):
    """One recorded walk of ``body``: (metrics, trajectory, env facts)."""
    import gymnasium as gym

    env = gym.make(env_id(body, "walk"), scenario="still")
    try:
        base = env.unwrapped
        metrics, trajectory = run_episode(env, reference_policy(env), seed, record=True)
        facts = {"params": base.params, "joint_names": base.body.joint_names, "pad_names": base.body.pad_names,
                 "weight": base.body.total_mass * GRAVITY}
    finally:
        env.close()
    return metrics, trajectory, facts


def left_leg_load(trajectory, facts) -> np.ndarray:
    """Vertical ground reaction force on the left foot, in body weights (the last component of a planar
    (Fx, Fz) and of a spatial (Fx, Fy, Fz))."""
    forces = np.asarray(trajectory.pad_forces)[:, :, -1]
    columns = [k for k, name in enumerate(facts["pad_names"]) if name.startswith("left_")]
    return forces[:, columns].sum(axis=1) / facts["weight"]


def joint_paths(trajectory, facts, cycle):
    """Hip, knee and ankle (x, z) of the left leg over ``cycle``, x from the hip's start and both
    divided by (step length, hip height)."""
    params = facts["params"]
    kin = PlanarKinematics(params, facts["joint_names"])
    start, end = cycle
    points = {"hip": [], "knee": [], "ankle": []}
    for q in trajectory.q[start:end]:
        frames = kin.frames(q)
        points["hip"].append(kin.point(frames, "left_thigh", 0.0)[:2])
        points["knee"].append(kin.point(frames, "left_shank", 0.0)[:2])
        points["ankle"].append(kin.point(frames, "left_shank", params.segment("left_shank").length)[:2])
    hip = np.array(points["hip"])
    stride = hip[-1, 0] - hip[0, 0]
    step_length, hip_height = stride / 2.0, float(hip[:, 1].mean())
    return {name: (np.array(p) - [hip[0, 0], 0.0]) / [step_length, hip_height] for name, p in points.items()}


def save_figure(fig, ax, path: Path, xlabel: str, ylabel: str) -> None:
    """Label, legend and grid ``ax``, write ``fig`` to ``path`` and close it."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def why_not(metrics) -> str:
    """Why a walk failed: its fall, or how far its mean speed (judged on arrival) missed the command."""
    return metrics.termination_reason or f"mean speed {metrics.speed_error:.2f} m/s off the command"


def gait_section(out: Path, seed: int = 0) -> list[str]:
    """Markdown lines (and figures in ``out``) comparing each walker's gait with the human figures."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows, curves, paths = [], {}, None
    for body in WALKERS:
        metrics, trajectory, facts = measure(body, seed)
        time = np.asarray(trajectory.time)
        load = left_leg_load(trajectory, facts)
        cycles = leg_cycles(time, load)
        gait = metrics.gait or {}
        walked = metrics.is_success and len(cycles) >= 2
        if walked:
            curve = np.mean([resample(load, *c) for c in cycles], axis=0)
            curves[body] = (curve, len(cycles))
            grf = f"{curve.max():.2f} / {curve[curve > 0.05].mean():.2f}"
            if body == "b2d-7link":
                paths = joint_paths(trajectory, facts, cycles[len(cycles) // 2])
        else:
            grf = "-"
        stance = gait.get("stance_fraction", float("nan"))
        rows.append(f"| {body} | {'yes' if metrics.is_success else 'no (' + why_not(metrics) + ')'} "
                    f"| {stance:.0%} | {1 - stance:.0%} | {gait.get('double_support_fraction', float('nan')):.0%} "
                    f"| {60 * gait.get('step_frequency', float('nan')):.0f} | {gait.get('step_length', float('nan')):.2f} "
                    f"| {metrics.mean_speed:.2f} | {grf} |")
    lines = ["## Gait of the walking reference against human walking (3.2, 6.6)", "",
             f"One `walk` episode per biped (scenario `still`, seed {seed}, 0.5 m/s commanded); fractions of each "
             f"leg's cycle from the gait tracker; the force curve is the left foot's vertical ground reaction in "
             f"body weights (BW) averaged over its complete cycles after {STEADY_FROM:.0f} s, touchdown to touchdown.",
             "", "| body | walked | stance | swing | double support | step rate [steps/min] | step length [m] "
             "| mean speed [m/s] | GRF max / stance mean [BW] |", "|---|---|---|---|---|---|---|---|---|",
             *rows, f"| human (3.2, 6.6.3) | | {HUMAN['stance']} | {HUMAN['swing']} | {HUMAN['double support']} "
             f"| {HUMAN['step rate']} | {HUMAN['step length']} | 1.4 | {HUMAN['GRF peak']} |", ""]
    if curves:
        fig, ax = plt.subplots(figsize=(7, 4))
        for body, (curve, count) in curves.items():
            ax.plot(np.linspace(0, 100, CYCLE_POINTS), curve, label=f"{body} ({count} cycles)")
        ax.axhline(1.3, color="k", ls=":", label="human peak ~1.3 BW (6.6.3)")
        save_figure(fig, ax, out / "gait-grf.png", "cycle of the left leg [%] (touchdown to touchdown)",
                    "vertical ground reaction [body weights]")
        lines += ["![vertical ground reaction over a cycle](gait-grf.png)", ""]
    if paths is not None:
        fig, ax = plt.subplots(figsize=(7, 4))
        for name, points in paths.items():
            ax.plot(points[:, 0], points[:, 1], label=name)
        ax.set_title("b2d-7link left leg over one stride (cf. Fig 6.67)")
        save_figure(fig, ax, out / "gait-7link-paths.png", "forward position / step length", "height / hip height")
        lines += ["![b2d-7link hip, knee and ankle paths](gait-7link-paths.png)", "",
                  "The thesis compares these traces with a digitised human stride (Fig 6.67, from its reference "
                  "[60]); that data is not reproduced here, so the figure shows the model's side only.", ""]
    return lines
