"""The ``bipeds`` command: list ids, print balance gains, evaluate, run, train, ship, report, zoo-config.

The result goes to stdout; progress (on a terminal only), library output and errors go to stderr.  A
usage error is one line and exit code 2, a failure one line and exit code 1, Ctrl-C exit code 130.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import yaml

from bipeds.console import check_writable, import_pybullet_quietly, nearest, staged, stdout_to_stderr


class Parser(argparse.ArgumentParser):
    """argparse with each usage error on one line (exit code 2)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _at_least(low: int):
    """An argparse type: an integer >= ``low``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or value < low:
            raise argparse.ArgumentTypeError(f"must be an integer >= {low}, got {text!r}")
        return value
    return parse


def _env_id(text: str) -> str:
    """An argparse type: a registered id."""
    from bipeds.envs.registry import registered_ids

    ids = registered_ids()
    if text not in ids:
        raise argparse.ArgumentTypeError(f"unknown id {text!r}{nearest(text, ids)}; `bipeds list` prints all "
                                         f"{len(ids)}")
    return text


def _json_path(text: str) -> str:
    """An argparse type: a file name, or ``-`` for stdout."""
    if not text.strip():
        raise argparse.ArgumentTypeError(f"needs a file name, or - for stdout; got {text!r}")
    return text


def _key_values(pairs: list[str], option: str) -> dict:
    """``key=value`` pairs; values are read as YAML scalars or lists (no eval)."""
    kwargs = {}
    for pair in pairs or []:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise ValueError(f"{option}: expected key=value, got {pair!r}")
        try:
            parsed = yaml.safe_load(value)
        except yaml.YAMLError as error:
            problem = getattr(error, "problem", None) or error  # the one-line part of a marked error
            raise ValueError(f"{option}: {key}={value} is not a YAML value ({problem})") from None
        kwargs[key] = tuple(parsed) if isinstance(parsed, list) else parsed
    return kwargs


def _list(args) -> str:
    from bipeds.envs.registry import BODY_TASKS, env_id

    if args.bodies:
        from bipeds.urdf.bodies import RECORDS

        lines = []
        for key, body in RECORDS.items():
            model = body.models[0]
            tasks = ",".join(body.tasks) or "-"
            lines.append(f"{key:16s} dof={model.dof:<3d} mount={model.mount:9s} tasks={tasks:32s} thesis {body.thesis}"
                         f"; torque limits N m: {_torque_limits_text(model)}")
        return "\n".join(lines)
    return "\n".join(f"{env_id(body, task):32s} body={body} task={task}"
                     for body, tasks in BODY_TASKS.items() for task in tasks)


def _torque_limits_text(model) -> str:
    """``hip 135, knee 72`` (a joint pair's limit once where left and right have the same)."""
    limits = {j.name: round(j.torque_limit) for j in model.joints if j.torque_driven}
    shown = {}
    for name, limit in limits.items():
        side, _, plain = name.partition("_")
        twin = {"left": "right", "right": "left"}.get(side)
        shown[plain if twin and limits.get(f"{twin}_{plain}") == limit else name] = limit
    return ", ".join(f"{name} {limit}" for name, limit in shown.items())


def _gains(args) -> str:
    from bipeds.baselines import balance_gains
    from bipeds.urdf.bodies import RECORDS, body_parameters
    from bipeds.urdf.parameters import BodyParameters

    if args.body not in RECORDS:
        raise ValueError(f"body must be one of {sorted(RECORDS)}, got {args.body!r}{nearest(args.body, RECORDS)}")
    if not isinstance(body_parameters(args.body), BodyParameters):
        return _spatial_gains(args)
    if RECORDS[args.body].lqr_weights is None:
        raise ValueError(f"body {args.body!r} has no balance design yet (its record gives no LQR weights)")
    gains = balance_gains(body_parameters(args.body), args.dt)
    if args.json:
        return json.dumps({"body": args.body, "dt": args.dt, **gains.as_dict()}, indent=2)
    kind = "continuous" if args.dt is None else f"discrete, dt = {args.dt} s"
    return "\n".join([f"{args.body}: LQR balance gains ({kind}), u = -K (x - x*)",
                      "inputs: " + ", ".join(gains.model.inputs), "states: " + ", ".join(gains.model.states),
                      *(f"  {name:8s} " + " ".join(f"{v:10.4f}" for v in row)
                        for name, row in zip(gains.model.inputs, gains.K)),
                      "closed-loop eigenvalues: " + ", ".join(f"{z:.3f}" for z in gains.closed_loop_poles)])


def _spatial_gains(args) -> str:
    """A spatial body's sagittal and frontal LQR gains on its pinned model, at the env's control period."""
    import gymnasium as gym

    from bipeds.baselines import reference_policy
    from bipeds.envs.registry import env_id
    from bipeds.urdf.bodies import record

    if args.dt is not None:
        raise ValueError(f"--dt: a spatial body's gains are designed at its env's control period; leave --dt out "
                         f"for {args.body!r}")
    env = gym.make(env_id(args.body, "balance"))
    try:
        policy = reference_policy(env)
    finally:
        env.close()
    if hasattr(policy, "planar"):
        raise ValueError(f"body {args.body!r} is balanced in its sagittal plane by its planar twin's design (5.11, "
                         f"6.4.1): see `bipeds gains {record(args.body).sagittal_twin.body}`, computed with "
                         f"{args.body}'s links when its env is made (the report prints both planes)")
    poles = {plane: [[float(z.real), float(z.imag)] for z in values] for plane, values in policy.closed_loop_poles().items()}
    if args.json:
        return json.dumps({"body": args.body, "dt": policy.dt, "planes": policy.planes, "inputs": list(policy.torque_joint_names),
                           "K": policy.K.tolist(), "closed_loop_eigenvalues": poles}, indent=2)
    return "\n".join([f"{args.body}: {policy.planes} LQR gains on the pinned model (discrete, dt = {policy.dt:.6g} s), "
                      f"u = u0 - K (z, z_d) over its {policy.model.null_space.shape[1]} coordinates z",
                      *(f"  {name:24s} " + " ".join(f"{v:9.2f}" for v in row)
                        for name, row in zip(policy.torque_joint_names, policy.K)),
                      *(f"{plane} closed-loop eigenvalues: " + ", ".join(f"{complex(*z):.2f}" for z in values)
                        for plane, values in poles.items())])


def _eval(args) -> str:
    from bipeds.train.evaluate import evaluate, save
    from bipeds.train.policies import policy_factory

    to_file = args.json not in (None, "-")
    if to_file:
        check_writable(Path(args.json), "--json")
    env_kwargs = _key_values(args.env_kwargs, "--env-kwargs")
    result = evaluate(args.env_id, policy_factory(args.policy), range(args.seed, args.seed + args.episodes),
                      env_kwargs, progress=sys.stderr.isatty(), workers=args.workers, ray=args.ray)
    result["policy"] = args.policy
    low, high = result["success_interval_95"]
    summary = (f"{args.env_id} policy={args.policy}: success {result['success_rate']:.0%} [{low:.0%}, {high:.0%}] "
               f"over {args.episodes} episodes, return {result['return_mean']:.1f} ± {result['return_std']:.1f}")
    if args.json == "-":
        print(summary, file=sys.stderr)
        return json.dumps(result, indent=2)
    if to_file:
        save(result, Path(args.json))
    return summary


def _run(args) -> str:
    from bipeds.train.plots import episode_media
    from bipeds.train.policies import policy_factory

    out = check_writable(Path(args.out), "--out", folder=True)
    metrics, paths = episode_media(args.env_id, policy_factory(args.policy), args.seed, out,
                                   args.env_id.split("/")[-1], f"{args.env_id} seed {args.seed}, policy {args.policy}",
                                   _key_values(args.env_kwargs, "--env-kwargs"), args.frame_every)
    outcome = f"success={metrics.is_success} return={metrics.reward:.1f} length={metrics.length}"
    if metrics.termination_reason:
        outcome += f" ({metrics.termination_reason})"
    return "\n".join([outcome, *map(str, paths)])


def _train(args) -> str:
    import shlex

    from bipeds.train.agents import ship
    from bipeds.train.training import HYPERPARAMS, train

    if args.out:
        check_writable(Path(args.out), "--out", folder=True)
    command = "bipeds " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    if args.seeds is not None or args.ray is not None:
        return _train_seeds(args, command)
    run_dir = train(args.env_id, seed=args.seed or 0, run_dir=Path(args.out) if args.out else None,
                    overrides=_overrides(args), config_path=Path(args.config or HYPERPARAMS),
                    resume=Path(args.resume) if args.resume else None,
                    progress=not args.no_progress and sys.stderr.isatty(), command=command)
    lines = [run_dir, ship(run_dir, args.env_id)] if args.ship else [run_dir]
    return "\n".join(map(str, lines))


def _overrides(args) -> dict:
    """``--set`` and ``--init`` as hyperparameter overrides."""
    overrides = _key_values(args.set, "--set")
    if args.init is not None:
        overrides["init"] = args.init
    return overrides


def _train_seeds(args, command: str) -> str:
    """``bipeds train --seeds ...`` / ``--ray``: one run per seed in worker processes or Ray tasks."""
    from bipeds.train.agents import ship
    from bipeds.train.training import HYPERPARAMS, best_run, train_seeds

    if args.resume:
        raise ValueError("--resume continues one run: it takes --seed, not --seeds or --ray")
    seeds = args.seeds if args.seeds is not None else [args.seed or 0]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"--seeds must not repeat a seed, got {seeds}")
    folders = train_seeds(args.env_id, seeds, Path(args.out) if args.out else None, _overrides(args),
                          Path(args.config or HYPERPARAMS), command, args.workers, args.ray,
                          progress=not args.no_progress)
    lines = [*folders, ship(best_run(folders), args.env_id)] if args.ship else folders
    return "\n".join(map(str, lines))


def _zoo_config(args) -> str:
    import yaml

    from bipeds.train.training import HYPERPARAMS
    from bipeds.train.zoo import zoo_hyperparameters

    source = Path(args.config or HYPERPARAMS)
    return (f"# rl-zoo3 PPO hyperparameters of every bipeds id, generated by `bipeds zoo-config` from {source.name};\n"
            "# python -m rl_zoo3.train --algo ppo --env ID --gym-packages bipeds.envs -conf THIS_FILE\n"
            + yaml.safe_dump(zoo_hyperparameters(source), sort_keys=False)).rstrip("\n")


def _ship(args) -> str:
    from bipeds.train.agents import ship

    run_dir = Path(args.run_dir)
    config = run_dir / "config.yaml"
    if not config.exists():
        raise ValueError(f"run_dir: {run_dir} has no config.yaml; pass the folder a `bipeds train` run wrote")
    return str(ship(run_dir, yaml.safe_load(config.read_text())["env_id"]))


QUICK_EPISODES = 2  # episodes of each id's random scenario in `bipeds report --quick`


def _report(args) -> str:
    from bipeds.train.report import write_html, write_reference_report

    out = check_writable(Path(args.out), "--out", folder=True)
    pages = {}
    if args.quick:  # a first look: a few episodes per id, no sweeps, no comparison, beside the full report
        pages["quick"] = lambda folder: write_reference_report(folder, episodes=QUICK_EPISODES, seed=args.seed,
                                                               media=not args.no_media, workers=args.workers,
                                                               ray=args.ray, quick=True)
    elif not args.comparison_only:
        pages["reference"] = lambda folder: write_reference_report(folder, episodes=args.episodes, seed=args.seed,
                                                                   media=not args.no_media, workers=args.workers,
                                                                   ray=args.ray)
    if not (args.reference_only or args.quick):
        from bipeds.train.comparison import write_comparison

        pages["comparison"] = lambda folder: write_comparison(folder, episodes=args.ppo_episodes,
                                                              media=not args.no_media, workers=args.workers,
                                                              ray=args.ray)
    written = []
    for name, write in pages.items():
        with staged(out / name) as folder:  # renamed into place once complete
            page = write(folder)
            html = write_html(page)
        written += [out / name / page.name, out / name / html.name]
    return "\n".join(map(str, written))


def _parallel_options(command, jobs: str = "episodes") -> None:
    """``--workers`` and ``--ray``: where the ``jobs`` run (the results do not depend on it)."""
    command.add_argument("--workers", type=_at_least(1), default=os.cpu_count() or 1,
                         help=f"worker processes for the {jobs} (default: the cores); results do not depend on it")
    command.add_argument("--ray", metavar="ADDRESS",
                         help=f"the {jobs} as Ray tasks on the cluster at ADDRESS ('auto': the one this machine "
                              "joined with `ray start`); needs pip install -e '.[ray]'")


def _parser() -> Parser:
    parser = Parser(prog="bipeds", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    listing = sub.add_parser("list", help="list the registered environment ids")
    listing.add_argument("--bodies", action="store_true", help="list the bodies instead: DOF, mount, tasks, thesis")
    listing.set_defaults(func=_list)

    gains = sub.add_parser("gains", help="print a body's computed LQR balance gains")
    gains.add_argument("body", help="body key, e.g. m2d-2link")
    gains.add_argument("--json", action="store_true", help="print K, states, inputs, Q, R and eigenvalues as JSON")
    gains.add_argument("--dt", type=float, default=None, help="control period for the discrete design (s)")
    gains.set_defaults(func=_gains)

    for name, func, text in (("eval", _eval, "evaluate a policy over seeded episodes"),
                             ("run", _run, "run one episode and write plots, an image strip and a GIF")):
        cmd = sub.add_parser(name, help=text)
        cmd.add_argument("env_id", type=_env_id, help="a registered id, e.g. bipeds/M2D2Link-Drop-v0")
        cmd.add_argument("--policy", default="reference",
                         help="'reference' (the thesis controller), 'ppo' (the id's shipped agent), 'random' "
                              "(uniform full-scale actions) or the path of a saved agent (.zip)")
        cmd.add_argument("--seed", type=_at_least(0), default=0)
        cmd.add_argument("--env-kwargs", nargs="*", default=[], metavar="KEY=VALUE",
                         help="environment keywords, values in YAML (e.g. mu=0.5 scenario=thesis)")
        cmd.set_defaults(func=func)
        if name == "eval":
            cmd.add_argument("--episodes", type=_at_least(1), default=10)
            _parallel_options(cmd)
            cmd.add_argument("--json", type=_json_path,
                             help="write the results as JSON (and CSV beside it); - prints the JSON on stdout")
        else:
            cmd.add_argument("--out", default="runs/media", help="output folder")
            cmd.add_argument("--frame-every", type=_at_least(1), default=6, help="control steps between frames")

    training = sub.add_parser("train", help="train PPO (stable-baselines3) on an id")
    training.add_argument("env_id", type=_env_id)
    seeding = training.add_mutually_exclusive_group()
    seeding.add_argument("--seed", type=_at_least(0), help="the run's seed (default 0)")
    seeding.add_argument("--seeds", type=_at_least(0), nargs="+", metavar="SEED",
                         help="one run per seed, in --workers processes or as --ray tasks")
    _parallel_options(training, "training runs (one per seed)")
    training.add_argument("--config", help="hyperparameter YAML keyed by id (default: bipeds/train/hyperparams.yaml)")
    training.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="override hyperparameters")
    training.add_argument("--init", choices=("none", "reference"),
                          help="'reference': kickstart PPO by cloning the reference policy, then fine-tune with a "
                               "decaying imitation term (default: the hyperparameters' init, 'none')")
    training.add_argument("--out", help="run folder (default runs/<Id>-seed<S>); with --seeds or --ray, the folder "
                                        "that holds the runs' <Id>-seed<S> folders (default runs/)")
    training.add_argument("--resume", help="checkpoint .zip to continue from (its vecnormalize.pkl beside it)")
    training.add_argument("--ship", action="store_true", help="copy the trained agent into the shipped agents "
                                                              "(with --seeds: the run that evaluated best)")
    training.add_argument("--no-progress", action="store_true", help="no progress bar (there is none off a terminal)")
    training.set_defaults(func=_train)

    shipping = sub.add_parser("ship", help="copy a finished training run's best agent into the shipped agents")
    shipping.add_argument("run_dir", help="the folder `bipeds train` wrote (runs/<Id>-seed<S>)")
    shipping.set_defaults(func=_ship)

    zoo = sub.add_parser("zoo-config", help="print the PPO hyperparameters in rl-zoo3's format (for its -conf)")
    zoo.add_argument("--config", help="hyperparameter YAML keyed by id (default: bipeds/train/hyperparams.yaml)")
    zoo.set_defaults(func=_zoo_config)

    report = sub.add_parser("report", help="write the reference-policy report and the PPO comparison")
    report.add_argument("--out", default="reports", help="writes OUT/reference and OUT/comparison")
    report.add_argument("--ppo-episodes", type=_at_least(1), default=20, help="held-out episodes per shipped agent")
    only = report.add_mutually_exclusive_group()
    only.add_argument("--reference-only", action="store_true", help="skip the PPO comparison")
    only.add_argument("--comparison-only", action="store_true",
                      help="only the PPO comparison (after shipping an agent)")
    report.add_argument("--episodes", type=_at_least(1), default=20,
                        help="seeded episodes of each id's random scenario")
    _parallel_options(report)
    report.add_argument("--seed", type=_at_least(0), default=0, help="first seed")
    report.add_argument("--no-media", action="store_true", help="skip plots and GIFs")
    report.add_argument("--quick", action="store_true",
                        help=f"a first look in OUT/quick: {QUICK_EPISODES} episodes of each id's random scenario, no "
                             "task variants, sweeps or comparison")
    report.set_defaults(func=_report)
    return parser


def _fail(args, message, code: int):
    """Exit with ``code`` after ``message`` on one line of stderr."""
    print(f"bipeds {args.command}: " + " ".join(str(message).split()), file=sys.stderr)
    raise SystemExit(code) from None


def main(argv: list[str] | None = None) -> None:
    import_pybullet_quietly()
    args = _parser().parse_args(argv)
    try:
        with stdout_to_stderr():
            output = args.func(args)
    except KeyboardInterrupt:
        _fail(args, "interrupted", 130)
    except (ValueError, TypeError, FileNotFoundError) as error:
        _fail(args, error, 2)
    except Exception as error:
        _fail(args, f"{type(error).__name__}: {error}", 1)
    try:
        print(output, flush=True)
    except BrokenPipeError:  # the reader stopped early (`bipeds list | head`): nothing is wrong
        os.dup2(os.open(os.devnull, os.O_WRONLY), 1)  # so that flushing at exit does not fail again


if __name__ == "__main__":
    main()
