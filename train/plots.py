"""Figures of one episode: the thesis' response plots (Figs 6.2-6.6) and its
image sequences (Figs 6.1, 6.7, 6.13) as a strip and a GIF."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

from bipeds.urdf.parameters import GRAVITY  # noqa: E402


def response_plot(trajectory, link_names, joint_names, pad_names, title: str, path: Path) -> Path:
    """Angles, angular velocities, joint torques and ground reaction forces over time."""
    t = np.asarray(trajectory.time)
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    _plot_panels(axes, t, [
        (np.asarray(trajectory.link_angles), link_names, "absolute angle [rad]"),
        (np.asarray(trajectory.link_rates), link_names, "angular velocity [rad/s]"),
        (np.asarray(trajectory.torques), joint_names, "joint torque [N m]"),
    ], fontsize=8)
    forces = np.asarray(trajectory.pad_forces)
    for k, pad in enumerate(pad_names):
        axes[3].plot(t, forces[:, k, 1], label=f"{pad} vertical")
        axes[3].plot(t, forces[:, k, 0], "--", label=f"{pad} horizontal")
    axes[3].set_ylabel("ground reaction [N]")
    axes[3].set_xlabel("time [s]")
    axes[3].legend(loc="upper right", fontsize=8)
    axes[3].grid(alpha=0.3)
    fig.suptitle(title)
    return _save(fig, path)


def hop_plot(trajectory, ground_height, weight: float, title: str, path: Path) -> Path:
    """A hop's figures over time: the centre of mass's height above the ground under it, its forward
    speed, and the total vertical ground reaction in body weights."""
    t = np.asarray(trajectory.time)
    com = np.asarray(trajectory.com)
    height = com[:, 1] - np.array([ground_height(float(x)) for x in com[:, 0]])
    speed = np.gradient(com[:, 0], t) if len(t) > 1 else np.zeros(len(t))
    load = np.asarray(trajectory.pad_forces)[:, :, 1].sum(axis=1) / weight
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, data, label in zip(axes, (height, speed, load), ("centre of mass above ground [m]",
                                                             "forward speed [m/s]", "vertical ground force [BW]")):
        ax.plot(t, data, lw=0.9)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title)
    return _save(fig, path)


def spatial_response_plot(trajectory, joint_names, pad_names, title: str, path: Path) -> Path:
    """A spatial body's response: the body link's roll, pitch and yaw, the joint angles and torques, and
    the vertical ground reaction on each pad."""
    t = np.asarray(trajectory.time)
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    _plot_panels(axes, t, [(np.asarray(trajectory.body_rpy), ("roll", "pitch", "yaw"), "body link [rad]"),
                           (np.asarray(trajectory.joint_angles), joint_names, "joint angle [rad]"),
                           (np.asarray(trajectory.torques), joint_names, "joint torque [N m]"),
                           (np.asarray(trajectory.pad_forces)[:, :, 2], pad_names, "vertical ground reaction [N]")],
                 fontsize=7, ncol=2)
    axes[3].set_xlabel("time [s]")
    fig.suptitle(title)
    return _save(fig, path)


def _plot_panels(axes, t, panels, fontsize: int, ncol: int = 1) -> None:
    """One panel per (data, names, label): a line per name over time ``t``."""
    for ax, (data, names, label) in zip(axes, panels):
        for k, name in enumerate(names):
            ax.plot(t, data[:, k], label=name)
        ax.set_ylabel(label)
        ax.legend(loc="upper right", fontsize=fontsize, ncol=ncol)
        ax.grid(alpha=0.3)


def _save(fig, path: Path) -> Path:
    """Lay out, write and close a figure."""
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def ground_trace(trajectory, pad_names, title: str, path: Path) -> Path:
    """The x-y path of the centre of mass and of each pad over the episode, seen from above (Fig 6.56)."""
    com = np.asarray(trajectory.com)
    pads = np.asarray(trajectory.pad_positions)
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.plot(com[:, 0], com[:, 1], "k-", label="centre of mass")
    ax.plot(com[-1, 0], com[-1, 1], "ko")
    for k, pad in enumerate(pad_names):
        ax.plot(pads[:, k, 0], pads[:, k, 1], "-", lw=0.8, label=pad)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=9)
    return _save(fig, path)


def image_strip(frames, times, path: Path, count: int = 6, span: float = 0.4) -> Path:
    """``count`` evenly spaced frames from the first ``span`` of the episode (where landings
    happen), side by side with the time under each: an image sequence figure."""
    last = max(0, int(round(span * (len(frames) - 1))))
    picks = np.linspace(0, last, min(count, last + 1)).round().astype(int)
    height, width = frames[0].shape[:2]
    fig, axes = plt.subplots(1, len(picks), figsize=(len(picks) * width / 100, height / 100 + 0.3), dpi=100,
                             squeeze=False)
    for ax, k in zip(axes[0], picks):
        ax.imshow(frames[k])
        ax.set_xticks([])
        ax.set_yticks([])
        for side in ax.spines.values():
            side.set_visible(False)
        ax.set_xlabel(f"t = {times[k]:.2f} s", fontsize=9)
    fig.subplots_adjust(left=0, right=1, top=1, bottom=0.1, wspace=0.02)
    fig.savefig(path)
    plt.close(fig)
    return Path(path)


PALETTE_SAMPLES = 8  # frames, evenly spaced, whose colours make the GIF's one palette


def gif(frames, path: Path, fps: float) -> Path:
    """An animated GIF of the frames, all on one palette of the colours of ``PALETTE_SAMPLES`` of them (a
    palette per frame costs three times as long to write, for frames of a few flat colours)."""
    picks = np.linspace(0, len(frames) - 1, min(PALETTE_SAMPLES, len(frames))).round().astype(int)
    palette = Image.fromarray(np.concatenate([frames[k] for k in picks])).quantize(256)
    images = [Image.fromarray(frame).quantize(palette=palette, dither=Image.Dither.NONE) for frame in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000.0 / fps), loop=0)
    return Path(path)


def episode_media(env_id: str, policy_factory, seed: int, out: Path, prefix: str, title: str,
                  env_kwargs: dict | None = None, frame_every: int = 6, figures: bool = True):
    """Run one recorded episode and write ``<prefix>-response.png`` (and a spatial body's
    ``<prefix>-trace.png``, a hop's ``<prefix>-hop.png``), ``<prefix>-strip.png`` and ``<prefix>.gif``
    into ``out``; without ``figures`` only the strip and the GIF (a quick report's film).

    Returns the episode's metrics and the three paths (the response plot's ``None`` without ``figures``).
    """
    import gymnasium as gym

    from bipeds.train.evaluate import run_episode

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    env = gym.make(env_id, render_mode="rgb_array", **(env_kwargs or {}))
    try:
        base = env.unwrapped
        metrics, trajectory = run_episode(env, policy_factory(env), seed, record=True, frame_every=frame_every)
        response = _figures(base, trajectory, title, out, prefix) if figures else None
        paths = (
            response,
            image_strip(trajectory.frames, trajectory.time[::frame_every], out / f"{prefix}-strip.png"),
            gif(trajectory.frames, out / f"{prefix}.gif", fps=1.0 / (base.dt * frame_every)),
        )
    finally:
        env.close()
    return metrics, paths


def _figures(base, trajectory, title: str, out: Path, prefix: str) -> Path:
    """An episode's response plot (a spatial body's with its ground trace, a hop's with its hop plot) in
    ``out``; returns the response plot's path."""
    if base.body.floating:
        columns = [base.observation_names.index(f"q_{j}") for j in base.torque_joint_names]
        trajectory.joint_angles = [q[columns] for q in trajectory.q]
        ground_trace(trajectory, base.body.pad_names, title, out / f"{prefix}-trace.png")
        return spatial_response_plot(trajectory, base.torque_joint_names, base.body.pad_names, title,
                                     out / f"{prefix}-response.png")
    if base.task.reference == "hopping":
        hop_plot(trajectory, base.terrain.height, base.params.total_mass * GRAVITY, title, out / f"{prefix}-hop.png")
    return response_plot(trajectory, base.body.link_names, base.torque_joint_names, base.body.pad_names, title,
                         out / f"{prefix}-response.png")

