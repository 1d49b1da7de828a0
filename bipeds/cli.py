"""The ``bipeds`` command: list ids, print balance gains, evaluate, run, report."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import yaml


def _env_kwargs(pairs: list[str]) -> dict:
    """``key=value`` pairs; values are read as YAML scalars or lists (no eval)."""
    kwargs = {}
    for pair in pairs or []:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise SystemExit(f"--env-kwargs: expected key=value, got {pair!r}")
        parsed = yaml.safe_load(value)
        kwargs[key] = tuple(parsed) if isinstance(parsed, list) else parsed
    return kwargs


def _list(args) -> None:
    from bipeds.envs.registry import BODY_TASKS, env_id

    if args.bodies:
        from bipeds.urdf.bodies import RECORDS

        for key, body in RECORDS.items():
            model = body.models[0]
            tasks = ",".join(body.tasks) or "-"
            print(f"{key:16s} dof={model.dof:<3d} mount={model.mount:9s} tasks={tasks:32s} thesis {body.thesis}")
        return
    for body, tasks in BODY_TASKS.items():
        for task in tasks:
            print(f"{env_id(body, task):32s} body={body} task={task}")


def _gains(args) -> None:
    from bipeds.baselines import balance_gains
    from bipeds.urdf.bodies import body_parameters

    from bipeds.urdf.bodies import record

    if record(args.body).lqr_weights is None:
        raise ValueError(f"body {args.body!r} has no balance design yet (its record gives no LQR weights)")
    gains = balance_gains(body_parameters(args.body), args.dt)
    if args.json:
        print(json.dumps({"body": args.body, "dt": args.dt, **gains.as_dict()}, indent=2))
        return
    kind = "continuous" if args.dt is None else f"discrete, dt = {args.dt} s"
    print(f"{args.body}: LQR balance gains ({kind}), u = -K (x - x*)")
    print("inputs: " + ", ".join(gains.model.inputs))
    print("states: " + ", ".join(gains.model.states))
    for name, row in zip(gains.model.inputs, gains.K):
        print(f"  {name:8s} " + " ".join(f"{v:10.4f}" for v in row))
    print("closed-loop eigenvalues: " + ", ".join(f"{z:.3f}" for z in gains.closed_loop_poles))


def _eval(args) -> None:
    from bipeds.train.evaluate import evaluate, save
    from bipeds.train.policies import policy_factory

    result = evaluate(args.env_id, policy_factory(args.policy), range(args.seed, args.seed + args.episodes),
                      _env_kwargs(args.env_kwargs))
    result["policy"] = args.policy
    if args.json:
        save(result, Path(args.json))
    low, high = result["success_interval_95"]
    print(f"{args.env_id} policy={args.policy}: success {result['success_rate']:.0%} [{low:.0%}, {high:.0%}] "
          f"over {args.episodes} episodes, return {result['return_mean']:.1f} ± {result['return_std']:.1f}")


def _run(args) -> None:
    from bipeds.train.plots import episode_media
    from bipeds.train.policies import policy_factory

    stem = args.env_id.split("/")[-1]
    metrics, paths = episode_media(args.env_id, policy_factory(args.policy), args.seed, Path(args.out), stem,
                                   f"{args.env_id} seed {args.seed}, policy {args.policy}",
                                   _env_kwargs(args.env_kwargs), args.frame_every)
    print(f"success={metrics.is_success} return={metrics.reward:.1f} length={metrics.length}"
          + (f" ({metrics.termination_reason})" if metrics.termination_reason else ""))
    for path in paths:
        print(path)


def _train(args) -> None:
    import shlex

    from bipeds.train.agents import ship
    from bipeds.train.training import HYPERPARAMS, train

    command = "bipeds " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    run_dir = train(args.env_id, seed=args.seed, run_dir=Path(args.out) if args.out else None,
                    overrides=_env_kwargs(args.set), config_path=Path(args.config or HYPERPARAMS),
                    resume=Path(args.resume) if args.resume else None, progress=not args.no_progress, command=command)
    print(run_dir)
    if args.ship:
        print(ship(run_dir, args.env_id))


def _ship(args) -> None:
    import yaml

    from bipeds.train.agents import ship

    run_dir = Path(args.run_dir)
    config = run_dir / "config.yaml"
    if not config.exists():
        raise SystemExit(f"run_dir: {run_dir} has no config.yaml; pass the folder a `bipeds train` run wrote")
    print(ship(run_dir, yaml.safe_load(config.read_text())["env_id"]))


def _report(args) -> None:
    from bipeds.train.report import write_html, write_reference_report

    if args.reference_only and args.comparison_only:
        raise SystemExit("bipeds report: --reference-only and --comparison-only exclude each other")
    out = Path(args.out)
    pages = []
    if not args.comparison_only:
        pages.append(write_reference_report(out / "reference", episodes=args.episodes, seed=args.seed,
                                            media=not args.no_media))
    if not args.reference_only:
        from bipeds.train.comparison import write_comparison

        pages.append(write_comparison(out / "comparison", episodes=args.ppo_episodes, media=not args.no_media))
    for page in pages:
        print(page)
        print(write_html(page))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="bipeds", description=__doc__)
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
        cmd.add_argument("env_id", help="a registered id, e.g. bipeds/M2D2Link-Drop-v0")
        cmd.add_argument("--policy", default="reference", help="'reference' or the path of a saved agent (.zip)")
        cmd.add_argument("--seed", type=int, default=0)
        cmd.add_argument("--env-kwargs", nargs="*", default=[], metavar="KEY=VALUE",
                         help="environment keywords, values in YAML (e.g. mu=0.5 scenario=thesis)")
        cmd.set_defaults(func=func)
        if name == "eval":
            cmd.add_argument("--episodes", type=int, default=10)
            cmd.add_argument("--json", help="write the results as JSON (and CSV beside it)")
        else:
            cmd.add_argument("--out", default="runs/media", help="output folder")
            cmd.add_argument("--frame-every", type=int, default=6, help="control steps between frames")

    training = sub.add_parser("train", help="train PPO (stable-baselines3) on an id")
    training.add_argument("env_id")
    training.add_argument("--seed", type=int, default=0)
    training.add_argument("--config", help="hyperparameter YAML keyed by id (default: bipeds/train/hyperparams.yaml)")
    training.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="override hyperparameters")
    training.add_argument("--out", help="run folder (default runs/<Id>-seed<S>)")
    training.add_argument("--resume", help="checkpoint .zip to continue from (its vecnormalize.pkl beside it)")
    training.add_argument("--ship", action="store_true", help="copy the trained agent into the shipped agents")
    training.add_argument("--no-progress", action="store_true")
    training.set_defaults(func=_train)

    shipping = sub.add_parser("ship", help="copy a finished training run's best agent into the shipped agents")
    shipping.add_argument("run_dir", help="the folder `bipeds train` wrote (runs/<Id>-seed<S>)")
    shipping.set_defaults(func=_ship)

    report = sub.add_parser("report", help="write the reference-policy report and the PPO comparison")
    report.add_argument("--out", default="reports", help="writes OUT/reference and OUT/comparison")
    report.add_argument("--ppo-episodes", type=int, default=20, help="held-out episodes per shipped agent")
    report.add_argument("--reference-only", action="store_true", help="skip the PPO comparison")
    report.add_argument("--comparison-only", action="store_true",
                        help="only the PPO comparison (after shipping an agent)")
    report.add_argument("--episodes", type=int, default=10, help="seeded episodes of each id's random scenario")
    report.add_argument("--seed", type=int, default=0, help="first seed")
    report.add_argument("--no-media", action="store_true", help="skip plots and GIFs")
    report.set_defaults(func=_report)

    args = parser.parse_args(argv)
    try:
        args.func(args)
    except (ValueError, TypeError, FileNotFoundError) as error:
        print(f"bipeds {args.command}: {error}", file=sys.stderr)
        raise SystemExit(2) from None


if __name__ == "__main__":
    main()
