"""``singingbot tune``: a web page on loopback to set the mapping's anchors by eye on the sim face."""

import argparse
import signal
import sys
import webbrowser
from pathlib import Path
from typing import TYPE_CHECKING

from singingbot.cli_types import bounded, positive_int, render_size, settle_seconds
from singingbot.errors import SingingBotError
from singingbot.io.outputs import Terminated

if TYPE_CHECKING:
    from singingbot.mapping.config import MappingConfig
    from singingbot.tune.mirror import RobotMirror
    from singingbot.tune.session import TuneSession

TCP_PORT = bounded(int, 0, 65535, "a TCP port")
DEFAULT_PORT = 8010
DEFAULT_OUTPUT = "bs2action_tuned.yaml"

DESCRIPTION = """Tune a BS2Action mapping by eye: the sim face, its MediaPipe read-back and the anchors, live.

The page shows the sim face driven through the mapping, a slider per ARKit channel, MediaPipe's read-back of
the rendered face against the driving value, and the anchors of the selected channel (edit them, calibrate
the channel closed-loop, undo, save with a diff). Saving writes the YAML `singingbot map --config` reads:
-o/--output, by default the --config file itself (or ./bs2action_tuned.yaml when tuning the bundled mapping).
Ctrl-C stops the server (exit 130); a mirrored head ramps to rest first."""


class TuneError(SingingBotError):
    """A ``singingbot tune`` option is unusable (a port that cannot be bound, --serial without maestro...)."""


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "tune",
        parents=[common],
        help="web page on loopback: drive the sim face by slider, edit anchors with MediaPipe's read-back live",
        description=DESCRIPTION,
    )
    p.add_argument("--config", type=Path, default=None, help="mapping to tune (default: the bundled bs2action.yaml)")
    p.add_argument(
        "-o", "--output", type=Path, default=None, help=f"where Save writes (default: --config, or ./{DEFAULT_OUTPUT})"
    )
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument(
        "--port", type=TCP_PORT, default=DEFAULT_PORT, help=f"TCP port (default {DEFAULT_PORT}; 0: any free)"
    )
    p.add_argument("--no-browser", action="store_true", help="do not open the page in a web browser")
    p.add_argument("--robot", choices=("sim", "maestro"), default="sim", help="sim only, or mirror to a Maestro head")
    p.add_argument("--serial", default=None, help="serial device of the Maestro head (with --robot maestro)")
    p.add_argument("--size", type=render_size, default=256, help="render size in pixels (default 256)")
    p.add_argument("--settle", type=settle_seconds, default=0.4, help="seconds of physics per change (default 0.4)")
    p.add_argument("--budget", type=positive_int, default=12, help="face readings per anchor when calibrating (12)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from singingbot.io.outputs import check_output
    from singingbot.mapping.config import load_mapping_config
    from singingbot.study.server import bind_socket, is_loopback

    if args.robot == "maestro" and not args.serial:
        raise TuneError("--robot maestro needs --serial DEV (e.g. /dev/ttyACM0)")
    if args.serial and args.robot != "maestro":
        raise TuneError(f"--serial {args.serial}: only used with --robot maestro")
    try:
        import uvicorn

        from singingbot.tune.app import FaceWorker, create_app
    except ImportError as exc:
        raise TuneError(f"tune needs starlette and uvicorn ({exc}): pip install 'singingbot[study]'") from None
    config = load_mapping_config(args.config)
    output = args.output or args.config or Path(DEFAULT_OUTPUT)
    # The file Save writes may be --config itself (an editor saves what it opened), never the robot config.
    check_output(output, option="-o/--output", inputs={"robot config (named by --config)": config.robot.path})
    try:
        sock = bind_socket(args.host, args.port)
    except SingingBotError as exc:
        raise TuneError(str(exc)) from None
    worker = FaceWorker()
    session = None
    mirror = None
    try:
        session, mirror = worker.run(_open_session, args, config, output)
        port = sock.getsockname()[1]
        shown = f"[{args.host}]" if ":" in args.host else args.host
        url = f"http://{shown}:{port}/"
        if not is_loopback(args.host):
            print(f"tune: warning: listening on {args.host}, reachable from other machines", file=sys.stderr)
        print(f"tune: {url} (mapping {config.path}; Save writes {output}); Ctrl-C stops", file=sys.stderr, flush=True)
        if not args.no_browser:
            webbrowser.open(url)
        server = _server_class()(
            uvicorn.Config(
                create_app(session, worker), log_level="warning", access_log=False, timeout_graceful_shutdown=3
            )
        )
        server.run(sockets=[sock])
        # uvicorn re-raises the signal it caught, but a SIGINT the process inherited as ignored would vanish:
        # Ctrl-C is exit 130 and SIGTERM 143 either way.
        if server.stop_signal == signal.SIGINT:
            raise KeyboardInterrupt
        if server.stop_signal == signal.SIGTERM:
            raise Terminated
    finally:
        sock.close()
        worker.run(_close, session, mirror)
        worker.shutdown()
        if session is not None and session.unsaved and not args.quiet:
            print(f"tune: unsaved changes were not written to {output}", file=sys.stderr)
    return 0


def _server_class():
    import uvicorn

    class Server(uvicorn.Server):
        """A uvicorn server that remembers which signal stopped it."""

        stop_signal: int | None = None

        def handle_exit(self, sig: int, frame: object) -> None:
            self.stop_signal = sig
            super().handle_exit(sig, frame)

    return Server


def _open_session(args: argparse.Namespace, config: "MappingConfig", output: Path) -> tuple:
    """On the worker thread: the face, the mirrored head (if any) and the session."""
    from singingbot.tune.face import SimFace
    from singingbot.tune.session import TuneSession

    face = SimFace(size=args.size, settle_s=args.settle, robot_config=config.robot.path).open()
    mirror = None
    try:
        if args.robot == "maestro":
            from singingbot.robots import MaestroConfig, make_robot
            from singingbot.tune.mirror import RobotMirror

            robot = make_robot("maestro", MaestroConfig(port=args.serial, layout_file=config.robot.path))
            mirror = RobotMirror(robot).open()
        return TuneSession(config, face, output=output, mirror=mirror, budget=args.budget), mirror
    except BaseException:
        if mirror is not None:
            mirror.close()
        face.close()
        raise


def _close(session: "TuneSession | None", mirror: "RobotMirror | None") -> None:
    if mirror is not None:
        mirror.close()
    if session is not None:
        session.face.close()
