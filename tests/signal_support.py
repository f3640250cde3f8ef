"""For tests that Ctrl-C a child process: give the child Python's own SIGINT handling whatever the runner's is."""

import signal


def default_sigint() -> None:
    """``preexec_fn`` for ``subprocess.Popen``: SIGINT back to its default in the child before it execs.

    A shell starts background jobs with SIGINT ignored, and an ignored SIGINT survives exec; Python then keeps it
    ignored (it installs its KeyboardInterrupt handler only over the default). Run from such a job, the child
    would shrug off the test's Ctrl-C, so the test resets it, as a terminal session has it.
    """
    signal.signal(signal.SIGINT, signal.SIG_DFL)
