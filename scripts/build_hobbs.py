"""Regenerate the model folder singingbot/data/models/hobbs/: hobbs.xml, scene.xml, assets/hobbs_skin.png and assets/*.obj.

Usage: python scripts/build_hobbs.py [--robot-config singingbot/data/configs/hobbs.yaml] [--out singingbot/data/models/hobbs]

The generator (the package singingbot/sim/model/, with the linkage table singingbot/data/models/hobbs/linkages.yaml) is the
source of truth; the files are committed and tests/test_sim_model.py checks that they are up to date.
"""

import argparse
import sys
from pathlib import Path

from singingbot.cli import run_guarded
from singingbot.paths import models_dir
from singingbot.sim.model.build import write_model


def _main(args: argparse.Namespace) -> int:
    path = write_model(Path(args.out), layout_file=Path(args.robot_config) if args.robot_config else None)
    print(f"wrote {path.parent}/{{hobbs.xml, scene.xml, assets/}}")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot-config", default=None, help="robot YAML (default: the bundled hobbs.yaml)")
    parser.add_argument("--out", default=str(models_dir() / "hobbs"), help="model folder")
    return run_guarded("build_hobbs", _main, parser.parse_args())


if __name__ == "__main__":
    sys.exit(main())
