"""Write the URDF of every body from its record (:mod:`bipeds.urdf.bodies`).

Regenerate the shipped files with ``python -m bipeds.urdf.generate``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bipeds.urdf.bodies import RECORDS
from bipeds.urdf.model import urdf_text
from bipeds.urdf.record import model_of

URDF_DIR = Path(__file__).resolve().parent


def body_urdf(params) -> str:
    """The complete URDF text of a parameter set (planar table or spatial D-H body)."""
    return urdf_text(model_of(params))


def urdf_path(name: str) -> Path:
    """Where the shipped URDF of parameter set ``name`` (``BodyParameters.name``) lives."""
    return URDF_DIR / f"{name}.urdf"


def write_all(directory: Path = URDF_DIR) -> list[Path]:
    """Write every parameter set's URDF into ``directory``; returns the paths."""
    paths = []
    for body in RECORDS.values():
        for model in body.models:
            path = Path(directory) / f"{model.name}.urdf"
            path.write_text(urdf_text(model))
            paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=URDF_DIR, help="directory to write into")
    for path in write_all(parser.parse_args(argv).out):
        print(path)


if __name__ == "__main__":
    main()
