"""The reference-policy evaluation report (``bipeds report``).

For every registered id: the reference policy over seeded episodes of the
task's random scenario and the thesis' named scenarios, a Markdown table of
success rate (95 % Wilson interval), time to balance and return, and for one
episode per id the response plots of Figs 6.2-6.6 and an image strip / GIF
like Figs 6.1, 6.7 and 6.13.  Everything in the folder is generated.
"""

from __future__ import annotations

import copy
import json
import platform
import time
from pathlib import Path

import numpy as np

from bipeds.baselines import balance_gains, reference_policy
from bipeds.baselines.biped_balance import one_foot_gains
from bipeds.envs.env import env_settings
from bipeds.envs.registry import BODY_TASKS, env_id, register_all, task_class
from bipeds.train.evaluate import episode_row, evaluate, save, summarise
from bipeds.train.gait_report import gait_section
from bipeds.train.parallel import run_jobs
from bipeds.train.plots import episode_media
from bipeds.train.policies import policy_factory
from bipeds.urdf.bodies import body_parameters, record
from bipeds.urdf.parameters import BodyParameters

# the other task settings the report also runs (default first: balance on both feet, walking or hopping uphill
# at 5 deg, stairs down, hopping at 0.5 m/s)
VARIANTS = {
    "b2d": {"balance": (("random, one foot", {"support": "single"}),),
            "incline": (("random, downhill -5 deg", {"slope_deg": -5.0}),),
            "stairs": (("random, up", {"direction": "up"}),)},
    "m2d": {"walk": (("random, in place", {"target_speed": 0.0}),
                     ("random, 1.0 m/s", {"target_speed": 1.0}),
                     ("random, stop at 6 s", {"stop_time": 6.0})),
            "incline": (("random, downhill -5 deg", {"slope_deg": -5.0}),),
            "stairs": (("random, up", {"direction": "up"}),)},
    "m3d": {"walk": (("random, in place", {"target_speed": 0.0}),
                     ("random, 1.0 m/s", {"target_speed": 1.0}),
                     ("random, stop at 6 s", {"stop_time": 6.0}),
                     ("random, heading 90 deg", {"heading_deg": 90.0})),
            "incline": (("random, downhill -5 deg", {"slope_deg": -5.0}),),
            "stairs": (("random, up", {"direction": "up"}),)},
    "b3d": {"stairs": (("random, up", {"direction": "up"}),)},
}
FRAME_EVERY = 6  # control steps between GIF frames (20 frames/s at the default dt)
# a quick report's film: its GIF at 5 frames/s and its strip, 240 x 180, no plots (rendering is most of its time)
QUICK_FRAME_EVERY, QUICK_FRAME_SIZE = 24, {"width": 240, "height": 180}
RANDOM_EPISODES = 100  # uniform-random episodes per id (`bipeds eval --policy random` runs more)
SWEEP_SEEDS = 20  # episodes per cell of every rate the report prints: one episode moves a cell by 5 %
# where the reference policy stops working: friction (6.2.5), slope, landing speed
LANDING = {"vz_range": (0.0, 0.0), "drop_height": (0.3, 0.3), "reset_noise_scale": 0.02}  # the speed sweeps' drop
SWEEPS = {
    "friction mu (random drop)": ("drop", "mu", (0.1, 0.2, 0.5, 1.0), {}),
    "slope_deg (random drop onto the slope)": ("slope_drop", "slope_deg", (-15.0, -10.0, -5.0, 5.0, 10.0, 15.0), {}),
    "horizontal landing speed vx m/s (0.3 m drop; a spatial body's sideways speed 0)": (
        "drop", "vx_range", (0.0, 0.5, 1.0, 1.5, 2.0), LANDING),
    "sideways landing speed vy m/s (0.3 m drop, vx 0; the spatial bodies)": (
        "drop", "vy_range", (0.0, 0.5, 1.0, 1.5, 2.0), {**LANDING, "vx_range": (0.0, 0.0)}),
    "friction mu (random drop on the thesis' pads, contact_model=\"thesis\")": ("drop", "mu", (0.1, 0.2, 0.5, 1.0),
                                                                              {"contact_model": "thesis"}),
}


# a commanded speed is judged over the longer of SPEED_SWEEP_DISTANCE and SPEED_SWEEP_TIME of walking at it:
# 2 m is what the slowest command (0.3 m/s) fits in its 12 s episode, and over 2 m the fast ones were judged
# while still accelerating from standing (1.2 m/s: b2d-7link 0 of 4 over 2 m, 16 of 16 over 6 m)
SPEED_SWEEP_DISTANCE = 2.0  # m
SPEED_SWEEP_TIME = 5.0  # s


def speed_sweep_walk(target_speed: float) -> dict:
    """The walk task's kwargs that judge ``target_speed`` (see SPEED_SWEEP_TIME)."""
    return {"distance": max(SPEED_SWEEP_DISTANCE, SPEED_SWEEP_TIME * target_speed)}


# the walking reference: commanded speed and slope (bipeds); a cell's extra kwargs, or a function of its value
WALK_SWEEPS = {
    f"target_speed m/s (walk over max({SPEED_SWEEP_DISTANCE:g} m, {SPEED_SWEEP_TIME:g} s at the command); "
    "in brackets the mean judged speed)": ("walk", "target_speed", (0.3, 0.5, 0.8, 1.0, 1.2), speed_sweep_walk),
    "slope_deg (walk on the incline)": ("incline", "slope_deg",
                                        (-15.0, -12.0, -10.0, -5.0, -2.0, 2.0, 5.0, 8.0, 12.0, 15.0), {}),
}


def is_walk(body: str, task: str) -> bool:
    """Whether ``task`` on ``body`` is a walk (or a hop: a walk-type task)."""
    return task_class(body, task).walks


def is_spatial(body: str) -> bool:
    """Whether ``body`` is a spatial body (a D-H table on a free base)."""
    return not isinstance(body_parameters(body), BodyParameters)


def named_scenarios(body: str, task: str) -> tuple[str, ...]:
    """The named scenarios the report runs once for ``task`` on ``body`` (it films the first)."""
    return task_class(body, task).named_scenarios(record(body))


JOBS = [(body, task) for body, tasks in BODY_TASKS.items() for task in tasks]  # every registered (body, task)


def mean_std(mean, std, digits=2) -> str:
    """``mean ± std`` for a table cell, ``-`` when there is no mean."""
    return "-" if mean is None else f"{mean:.{digits}f} ± {std:.{digits}f}"


def success_cell(result: dict) -> str:
    """``75 % [53 %, 89 %]``: the success rate and its 95 % Wilson interval; one episode of a named
    (unrandomised) scenario is its outcome, ``yes`` or ``no``."""
    if len(result["episodes"]) == 1:
        return "yes" if result["success_rate"] else "no"
    low, high = result["success_interval_95"]
    return f"{result['success_rate']:.0%} [{low:.0%}, {high:.0%}]"


def result_cells(result: dict) -> str:
    """``success [95 % CI] | falls | time to balance | return`` cells of a table row."""
    return (f"{success_cell(result)} | {result['falls']} | "
            f"{mean_std(result['time_to_balance_mean'], result['time_to_balance_std'])} | "
            f"{mean_std(result['return_mean'], result['return_std'], 1)}")


def walk_cells(result: dict) -> str:
    """``distance | speed error`` cells (``-`` for tasks that do not walk)."""
    episodes = result["episodes"]
    errors = [e["speed_error"] for e in episodes if e.get("speed_error") is not None]
    distance = [e["distance"] for e in episodes]
    if not errors:
        return "- | -"
    return (f"{mean_std(float(np.mean(distance)), float(np.std(distance)))} | "
            f"{mean_std(float(np.mean(errors)), float(np.std(errors)))}")


def design_gains(params):
    """The balance design the report prints: the monoped's, or a biped's one-foot LQR."""
    return one_foot_gains(params) if params.legs else balance_gains(params)


def spatial_design_lines(body: str) -> list[str]:
    """A spatial body's sagittal and frontal LQR gains on its pinned model, and their closed-loop poles."""
    import gymnasium as gym

    env = gym.make(env_id(body, "balance"))
    try:
        policy = reference_policy(env)
    finally:
        env.close()
    if hasattr(policy, "planar"):  # the planar twin's design (6.4.1, 5.11), and the frontal LQR
        planar = policy.planar
        gains = planar.monoped.gains if hasattr(planar, "monoped") else planar.gains
        lines = [f"### {body}", "", f"sagittal: the planar twin {record(body).sagittal_twin.body}'s design with "
                 f"{body}'s links; states: {', '.join(gains.model.states)}; inputs: {', '.join(gains.model.inputs)}",
                 "", "```", np.array2string(gains.K, precision=4, suppress_small=True, max_line_width=120), "```",
                 f"closed-loop poles: {np.array2string(gains.closed_loop_poles, precision=2, max_line_width=120)}", ""]
        if policy.frontal is not None:
            for name, poles in policy.frontal.closed_loop_poles().items():
                lines += [f"{name} closed-loop poles [1/s]: {np.array2string(poles, precision=2, max_line_width=120)}",
                          ""]
        return lines
    lines = [f"### {body}", "", f"planes controlled: {policy.planes}; inputs: {', '.join(policy.torque_joint_names)}; "
             f"pinned model: {policy.model.null_space.shape[1]} coordinates", ""]
    for name, poles in policy.closed_loop_poles().items():
        lines += [f"{name} closed-loop poles [1/s]: {np.array2string(poles, precision=2, max_line_width=120)}", ""]
    return lines


def _media(eid: str, scenario: str, seed: int, out: Path, quick: bool = False) -> dict:
    """One id's filmed episode: its plots, strip and GIF in ``out`` (a quick report's film: see
    ``QUICK_FRAME_SIZE``)."""
    stem = eid.split("/")[1]
    metrics, (plot, strip, animation) = episode_media(
        eid, reference_policy, seed, out, stem, f"{eid} ({scenario}, seed {seed}): reference policy",
        {"scenario": scenario, **(QUICK_FRAME_SIZE if quick else {})}, QUICK_FRAME_EVERY if quick else FRAME_EVERY,
        figures=not quick)
    trace, hop = out / f"{stem}-trace.png", out / f"{stem}-hop.png"
    return {"plot": plot.name if plot else None, "strip": strip.name, "gif": animation.name, "scenario": scenario,
            "success": metrics.is_success, "time_to_balance": metrics.time_to_balance,
            "trace": trace.name if trace.exists() else None, "hop": hop.name if hop.exists() else None,
            "result": summarise(eid, {"scenario": scenario}, [episode_row(metrics)])}


def _media_job(job: tuple) -> dict:
    """One id's filmed episode, its plots and GIF written into ``out``: a worker's job."""
    eid, scenario, seed, out, quick = job
    register_all()
    return _media(eid, scenario, seed, Path(out), quick)


def sweep_speed(result: dict, key: str) -> str:
    """`` (0.93)``: the mean judged speed in a commanded-speed cell; empty in other sweeps."""
    speeds = [e["walking_speed"] for e in result["episodes"] if e.get("walking_speed") is not None]
    return f" ({np.mean(speeds):.2f})" if key == "target_speed" and speeds else ""


def _evaluate_cell(cell: tuple) -> dict:
    """The reference policy (or the policy a fourth entry names) on one (id, seeds, kwargs) cell: a worker's
    job."""
    eid, seeds, kwargs, *policy = cell
    register_all()
    return evaluate(eid, policy_factory(policy[0]) if policy else reference_policy, seeds, kwargs, progress=False)


def evaluate_cells(cells: list[tuple], workers: int, desc: str, ray: str | None = None,
                   known: dict | None = None) -> list[dict]:
    """Every cell's result, in order, from ``workers`` processes or Ray tasks (:mod:`bipeds.train.parallel`);
    the same for any number of them.  A cell asking for episodes already had (:func:`cell_key`: the same
    seeds, policy and env settings) is not run again: an earlier cell's (a sweep's default friction is the
    main table's drop) or one of ``known`` (results by cell key: the films) is given under its own keywords."""
    had = dict(known or {})
    keys = [cell_key(cell) for cell in cells]
    first = {}
    for k, key in enumerate(keys):
        first.setdefault(key, k)
    runs = {k for k, key in enumerate(keys) if key not in had and first[key] == k}
    had.update(zip((keys[k] for k in sorted(runs)),
                   run_jobs(_evaluate_cell, [cells[k] for k in sorted(runs)], workers, ray, desc)))
    return [had[key] if k in runs else {**copy.deepcopy(had[key]), "env_kwargs": cells[k][2]}
            for k, key in enumerate(keys)]


def cell_key(cell: tuple) -> tuple:
    """What a cell's episodes depend on: its env settings (:func:`~bipeds.envs.env.env_settings`), seeds and
    policy."""
    eid, seeds, kwargs, *policy = cell
    return env_settings(eid, kwargs), tuple(seeds), *policy


def _sweep_cells(seed: int) -> list[tuple[str, str, str, object, tuple]]:
    """(title, body, key, value, cell) of every sweep cell, in table order."""
    seeds = tuple(range(seed, seed + SWEEP_SEEDS))
    out = []
    for title, (task, key, values, extra) in {**SWEEPS, **WALK_SWEEPS}.items():
        for body, tasks in BODY_TASKS.items():
            if task not in tasks or is_walk(body, task) != (title in WALK_SWEEPS):
                continue  # a biped's incline is a walk: it has its own slope sweep
            if not callable(extra) and extra.get("contact_model") == "thesis" and is_spatial(body):
                continue  # the spatial bodies' thesis pads are in the ground table; the sweep keeps to the planar
            if key == "vy_range" and not is_spatial(body):
                continue  # a planar body has no sideways speed
            # a spatial drop's sideways speed is random by default: held at 0 where the forward speed is swept
            still = {"vy_range": (0.0, 0.0)} if key == "vx_range" and is_spatial(body) else {}
            for value in values:
                kwargs = {**still, **(extra(value) if callable(extra) else extra),
                          key: (value, value) if key.endswith("_range") else value}
                out.append((title, body, key, value, (env_id(body, task), seeds, kwargs)))
    return out


def _sweep_lines(sweeps: list, results: list[dict], seed: int) -> list[str]:
    """Success rates of the reference policy across friction, slope, landing and walking speed."""
    lines = ["## Limits: success over parameter sweeps", "",
             f"{SWEEP_SEEDS} seeded episodes per cell (seeds {seed}-{seed + SWEEP_SEEDS - 1}); in brackets the "
             "95 % Wilson interval.", ""]
    rows: dict = {}
    for (title, body, key, value, _), result in zip(sweeps, results):
        rows.setdefault(title, {}).setdefault(body, []).append(success_cell(result) + sweep_speed(result, key))
    for title, (_, _, values, _) in {**SWEEPS, **WALK_SWEEPS}.items():
        lines += [f"### {title}", "", "| body | " + " | ".join(str(v) for v in values) + " |",
                  "|---|" + "---|" * len(values)]
        lines += [f"| {body} | " + " | ".join(cells) + " |" for body, cells in rows.get(title, {}).items()]
        lines.append("")
    return lines


def _ground_cells(seed: int, episodes: int) -> list[tuple[str, str, tuple]]:
    """(id, scenario, cell) on the thesis' pads: each id's random scenario over the main table's seeds, and
    its thesis scenario."""
    out = []
    for body, task in JOBS:
        eid = env_id(body, task)
        named = ("thesis",) if "thesis" in named_scenarios(body, task) else ()
        for scenario in ("random", *named):
            seeds = tuple(range(seed, seed + episodes)) if scenario == "random" else (seed,)
            out.append((eid, scenario, (eid, seeds, {"scenario": scenario, "contact_model": "thesis"})))
    return out


def _ground_lines(results: dict, ground: list, thesis_pads: list[dict], seed: int, episodes: int) -> list[str]:
    """The reference policy on the thesis' ground model (4.3) beside PyBullet's contact (the main table's
    episodes of the same seeds)."""
    lines = ["## The thesis' ground model", "",
             "Success on PyBullet's compliant contact (the default, the main table's episodes) and on the thesis' "
             "anchored spring-damper pads of 4.3 (`contact_model=\"thesis\"`, bipeds.envs.contact): the random "
             f"scenario over seeds {seed}-{seed + episodes - 1}, the thesis scenario once.", "",
             "| id | scenario | pybullet | thesis |", "|---|---|---|---|"]
    for (eid, scenario, _), theirs in zip(ground, thesis_pads):
        lines.append(f"| `{eid}` | {scenario} | {success_cell(results[f'{eid}:{scenario}'])} | "
                     f"{success_cell(theirs)} |")
    return lines + [""]


def _random_cells(seed: int) -> list[tuple[str, tuple]]:
    """(id, cell) of uniform random actions on every id's random scenario."""
    seeds = tuple(range(seed, seed + RANDOM_EPISODES))
    return [(env_id(body, task), (env_id(body, task), seeds, {"scenario": "random"}, "random")) for body, task in JOBS]


def _random_lines(cells: list, results: list[dict], seed: int) -> list[str]:
    """What full-scale random actions do: how the episodes end, and after how long."""
    lines = ["## Random actions", "",
             f"Uniform actions in [-1, 1] (full-scale torques: `bipeds eval ID --policy random`), {RANDOM_EPISODES} "
             f"episodes per id (seeds {seed}-{seed + RANDOM_EPISODES - 1}) of its random scenario: what an RL agent's "
             "first exploration sees.  A blow-up is a non-finite or runaway state (bipeds.envs.env.MAX_RATE).", "",
             "| id | falls | physics blow-ups | time limit | median duration [s] |", "|---|---|---|---|---|"]
    for (eid, _), result in zip(cells, results):
        ended = result["falls"]  # every termination: a fall or a blow-up
        lines.append(f"| `{eid}` | {ended - result['blow_ups']} | {result['blow_ups']} | "
                     f"{len(result['episodes']) - ended} | {result['duration_median']:.2f} |")
    return lines + [""]


def write_html(markdown_path: Path) -> Path:
    """An HTML rendering of a generated Markdown page, beside it."""
    import markdown

    body = markdown.markdown(Path(markdown_path).read_text(), extensions=["tables", "fenced_code"])
    html = ('<!doctype html><html><head><meta charset="utf-8"><title>bipeds report</title><style>'
            "body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse}"
            "td,th{border:1px solid #ccc;padding:2px 6px}img{max-width:100%}</style></head><body>"
            f"{body}</body></html>")
    path = Path(markdown_path).with_suffix(".html")
    path.write_text(html)
    return path


def _table_cells(seed: int, episodes: int, variants: bool = True) -> list[tuple[str, str, tuple]]:
    """(id, scenario label, cell) of the main table: each id's random scenario (and, with ``variants``, the
    body's variants of its task, ``VARIANTS``) over ``episodes`` seeds, each named scenario once."""
    out = []
    for body, task in JOBS:
        eid = env_id(body, task)
        seeds = tuple(range(seed, seed + episodes))
        scenarios = [("random", {"scenario": "random"}, seeds)]
        for label, variant in VARIANTS.get(body[:3], {}).get(task, ()) if variants else ():
            scenarios.append((label, {"scenario": "random", **variant}, seeds))
        scenarios += [(name, {"scenario": name}, (seed,)) for name in named_scenarios(body, task)]
        out += [(eid, label, (eid, runs, kwargs)) for label, kwargs, runs in scenarios]
    return out


def versions_line() -> str:
    """The platform and the versions of the packages the figures depend on (the report's footer)."""
    from importlib.metadata import PackageNotFoundError, version

    names = ("numpy", "scipy", "pybullet", "gymnasium", "control", "torch", "stable_baselines3")
    found = []
    for name in names:
        try:
            found.append(f"{name} {version(name)}")
        except PackageNotFoundError:
            found.append(f"{name} -")
    return f"Python {platform.python_version()} on {platform.platform()} ({platform.machine()}); " + ", ".join(found)


def write_reference_report(out: Path = Path("reports/reference"), episodes: int = 20, seed: int = 0,
                           media: bool = True, workers: int = 1, ray: str | None = None, quick: bool = False) -> Path:
    """Evaluate the reference policy on every id and write ``out/README.md`` (episodes in ``workers``
    processes, or as Ray tasks on the cluster at ``ray``; the figures do not depend on where).  ``quick``:
    a first look: each id's scenarios (and with ``media`` its film: the image strip and the GIF, no plots), no
    task variants, gait section, thesis ground model or sweeps."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.time()
    table = _table_cells(seed, episodes, variants=not quick)
    ground, sweeps, randoms = ([], [], []) if quick else (_ground_cells(seed, episodes), _sweep_cells(seed),
                                                         _random_cells(seed))
    filmed = [(env_id(body, task), (*named_scenarios(body, task), "random")[0], seed, str(out), quick)
              for body, task in JOBS] if media else []  # the first named scenario where there is one
    films = run_jobs(_media_job, filmed, workers, None, "media")  # here: a Ray task would write elsewhere
    # a film is one episode of its scenario at the first seed: the cell of that episode alone takes it
    shot = {cell_key((eid, (seed,), {"scenario": scenario})): film["result"]
            for (eid, scenario, *_), film in zip(filmed, films)}
    evaluated = evaluate_cells([c for *_, c in table] + [c for *_, c in ground] + [c for *_, c in sweeps]
                               + [c for _, c in randoms], workers, "reference report", ray, known=shot)
    rows, media_rows, results = [], [], {}
    for (eid, label, (_, seeds, _)), result in zip(table, evaluated):
        stem = label.replace(", ", "-").replace(" ", "-")
        results[f"{eid}:{stem}"] = result
        save(result, out / "data" / f"{eid.split('/')[1]}-{stem}.json")
        rows.append(f"| `{eid}` | {label} | {len(seeds)} | {result_cells(result)} | {walk_cells(result)} |")
    media_rows = [(eid, is_walk(body, task), m) for (eid, *_), (body, task), m in zip(filmed, JOBS, films)]
    thesis_pads = evaluated[len(table):len(table) + len(ground)]

    lines = [
        "# Reference-policy evaluation report", "",
        "Generated by `bipeds report` (bipeds.train.report); do not edit.  "
        f"{episodes} seeded episodes (seeds {seed}-{seed + episodes - 1}) of each id's random scenario, "
        "one of each named thesis scenario; success = balanced and still at the end "
        "(bipeds.envs.posture) for drop and balance, the commanded distance at the commanded speed without "
        "a fall for walk, incline and stairs (bipeds.envs.walking; the monopeds hop, bipeds.envs.hopping: a "
        "0 m/s hop in place succeeds by staying within 0.5 m for 5 s, a stop by ending balanced).  "
        "Interval: 95 % Wilson score.", "",
        "| id | scenario | episodes | success [95 % CI] | falls | time to balance [s] | return "
        "| distance [m] | speed error [m/s] |",
        "|---|---|---|---|---|---|---|---|---|", *rows, "",
        "## Balance gains (continuous LQR, thesis 5.2.1 with the Q and R of 6.1, 6.2)", "",
        "Bipeds: the one-foot model (left foot pinned, right leg lifted as in `balance` with "
        "`support=\"single\"`); on both feet they use their matching monoped's design on the virtual leg.  "
        "Spatial bodies: the sagittal and frontal LQRs on the model pinned at every pad "
        "(bipeds.baselines.spatial_balance), sampled at the control period.", "",
    ]
    for body in BODY_TASKS:
        if is_spatial(body):
            lines += spatial_design_lines(body)
            continue
        gains = design_gains(body_parameters(body))
        lines += [f"### {body}", "", f"states: {', '.join(gains.model.states)}; inputs: {', '.join(gains.model.inputs)}",
                  "", "```", np.array2string(gains.K, precision=4, suppress_small=True, max_line_width=120), "```",
                  f"closed-loop poles: {np.array2string(gains.closed_loop_poles, precision=2, max_line_width=120)}", ""]
    if media_rows:
        lines += ["## One episode per id", ""]
        for eid, walking, m in media_rows:
            outcome = ("walked the distance" if m["success"] else "did not finish") if walking else (
                "balanced" if m["success"] else "not balanced")
            ttb = "" if m["time_to_balance"] is None else f", balanced from t = {m['time_to_balance']:.2f} s"
            lines += [f"### `{eid}` — {m['scenario']} scenario ({outcome}{ttb})", "",
                      f"![{eid} image sequence]({m['strip']})", "",
                      *([f"![{eid} response]({m['plot']})", ""] if m["plot"] else []),
                      *([f"![{eid} ground trace]({m['trace']})", ""] if m.get("trace") else []),
                      *([f"![{eid} hop height, speed and ground force]({m['hop']})", ""] if m.get("hop") else []),
                      f"Animation: [{m['gif']}]({m['gif']})", ""]
    if media:
        lines += [] if quick else gait_section(out, seed)
    if not quick:
        lines += _ground_lines(results, ground, thesis_pads, seed, episodes)
        swept = len(table) + len(ground) + len(sweeps)
        lines += _sweep_lines(sweeps, evaluated[len(table) + len(ground):swept], seed)
        lines += _random_lines(randoms, evaluated[swept:], seed)
    lines += [f"_{versions_line()}; {workers} worker process{'es' if workers > 1 else ''}, "
              f"{time.time() - started:.0f} s._", ""]
    (out / "README.md").write_text("\n".join(lines))
    (out / "summary.json").write_text(json.dumps(
        {k: {kk: v[kk] for kk in ("success_rate", "success_interval_95", "time_to_balance_mean", "falls")}
         for k, v in results.items()}, indent=2))
    return out / "README.md"
