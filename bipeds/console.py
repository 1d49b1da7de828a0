"""What the ``bipeds`` command shares: clean stdout, early output checks, folders written whole."""

from __future__ import annotations

import contextlib
import difflib
import os
import shutil
import sys
from pathlib import Path


@contextlib.contextmanager
def _descriptor_to(fd: int, target: int):
    """File descriptor ``fd`` writes where ``target`` does inside the block (C libraries' output too)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(fd)
    os.dup2(target, fd)
    try:
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved, fd)
        os.close(saved)


@contextlib.contextmanager
def stdout_to_stderr():
    """Everything written to stdout inside the block, by Python or by PyBullet's C code (``argv[0]=`` on
    connecting), goes to stderr: stdout is left for the command's result."""
    with _descriptor_to(1, 2), contextlib.redirect_stdout(sys.stderr):
        yield


def quiet_client(mode: int):
    """A PyBullet client (``pybullet_utils.bullet_client.BulletClient``) in ``mode``, connected without
    the ``argv[0]=`` line PyBullet's C code prints on stdout at every connection."""
    from pybullet_utils import bullet_client

    with open(os.devnull, "w") as null, _descriptor_to(1, null.fileno()):
        return bullet_client.BulletClient(mode)


def import_pybullet_quietly() -> None:
    """Import PyBullet with its build-time banner (printed by its C code on stderr) sent to /dev/null."""
    if "pybullet" not in sys.modules:
        with open(os.devnull, "w") as null, _descriptor_to(2, null.fileno()):
            import pybullet  # noqa: F401


def nearest(given: str, choices) -> str:
    """``"; the nearest: 'a', 'b'"``: the choices closest to ``given`` (ignoring case), or ``""``."""
    lower = {choice.lower(): choice for choice in choices}
    close = [lower[c] for c in difflib.get_close_matches(given.lower(), lower, n=3)]
    return f"; the nearest: {', '.join(map(repr, close))}" if close else ""


def check_writable(path: Path, option: str, folder: bool = False) -> Path:
    """``path`` once a file can be created where it goes (its folder made), so that a bad ``option``
    fails before the work, not after it; ``folder``: ``path`` is the folder written into."""
    where = path if folder else path.parent
    if not folder and path.is_dir():
        raise ValueError(f"{option}: {path} is a folder; give a file name")
    if where.exists() and not where.is_dir():
        raise ValueError(f"{option}: cannot write into {where}, a file, not a folder")
    probe = where / f".bipeds-probe-{os.getpid()}"
    try:
        where.mkdir(parents=True, exist_ok=True)
        probe.touch()
        probe.unlink()
    except OSError as error:
        raise ValueError(f"{option}: cannot write into {where} ({error.strerror or error})") from None
    return path


@contextlib.contextmanager
def staged(folder: Path):
    """A fresh sibling of ``folder`` to write into; it replaces ``folder`` only when the block completes,
    so an interrupted or failed write leaves the old folder (or none), never a half-written one."""
    stage, old = folder.with_name(f".{folder.name}.partial"), folder.with_name(f".{folder.name}.old")
    for path in (stage, old):
        shutil.rmtree(path, ignore_errors=True)
    stage.mkdir(parents=True)
    try:
        yield stage
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    if folder.exists():
        folder.rename(old)
    stage.rename(folder)
    shutil.rmtree(old, ignore_errors=True)
