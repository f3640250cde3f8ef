"""Regenerate models/hobbs.xml and models/assets/hobbs_skin.png.

Usage: python models/build_hobbs.py [--robot-config configs/hobbs.yaml] [--out models]

The generator (singingbot/sim/model_builder.py) is the source of truth; the XML is committed and
tests/test_sim_model.py checks that it is up to date.
"""

import argparse
import sys
from pathlib import Path

from singingbot.cli import run_guarded
from singingbot.sim.model_builder import write_model


def _main(args: argparse.Namespace) -> int:
    path = write_model(Path(args.out), Path(args.robot_config) if args.robot_config else None)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot-config", default=None, help="robot YAML (default configs/hobbs.yaml)")
    parser.add_argument("--out", default=str(Path(__file__).resolve().parent), help="models folder")
    sys.exit(run_guarded("build_hobbs", _main, parser.parse_args()))
