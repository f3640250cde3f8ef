"""``python -m singingbot``: the ``singingbot`` command (:func:`singingbot.cli.entry`)."""

import sys

try:  # a Ctrl-C while the command's module is read and compiled: one line, not a traceback
    from singingbot.cli import entry
except KeyboardInterrupt:
    print("singingbot: interrupted; no partial output was left", file=sys.stderr)
    raise SystemExit(130) from None

entry()
