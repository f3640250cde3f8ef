"""Motor-trace figure: chosen motors over time, one line per method (matplotlib, Agg backend)."""

from collections.abc import Mapping, Sequence
from pathlib import Path

from singingbot.errors import ConfigError
from singingbot.io.outputs import atomic_output
from singingbot.motor_layout import default_layout
from singingbot.tracks import MotorTrack

TRACE_MOTORS: tuple[str, ...] = (
    "jaw_open",
    "mouth_corner_pull_l",
    "mouth_corner_depress_l",
    "brow_inner_up_l",
    "brow_down_l",
    "neck_yaw",
    "neck_pitch",
)


def plot_motor_traces(
    tracks: Mapping[str, MotorTrack], path: str | Path, *, motors: Sequence[str] = TRACE_MOTORS, title: str = ""
) -> Path:
    """One subplot per motor (normalized command in [0, 1] vs seconds), one line per method.

    Raises
    ------
    ConfigError
        A motor name is not one of ``default_layout().motor_names``, or ``tracks`` is empty.
    """
    unknown = [m for m in motors if m not in default_layout().motor_index]
    if unknown:
        raise ConfigError(
            f"motor trace plot: unknown motor(s) {', '.join(unknown)}; expected motor names of singingbot/data/configs/hobbs.yaml"
        )
    if not tracks:
        raise ConfigError("motor trace plot: no motor tracks given")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    fig, axes = plt.subplots(len(motors), 1, figsize=(7.5, 1.35 * len(motors) + 0.6), dpi=110, sharex=True)
    axes = [axes] if len(motors) == 1 else list(axes)
    for ax, motor in zip(axes, motors, strict=True):
        col = default_layout().motor_index[motor]
        for name, track in tracks.items():
            ax.plot(track.times, track.values[:, col], lw=1.1, label=name)
        ax.set_ylim(-0.03, 1.03)
        ax.set_ylabel(motor, fontsize=7, rotation=0, ha="right", va="center")
        ax.tick_params(labelsize=7)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title or "Motor commands per method", fontsize=9)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=6.5, ncol=min(len(tracks), 3), loc="lower center", frameon=False)
    fig.tight_layout(rect=(0, 0.05 + 0.02 * ((len(tracks) - 1) // 3), 1, 1))
    try:
        with atomic_output(path) as tmp:
            fig.savefig(tmp, format=path.suffix.lstrip(".").lower() or "png")
    finally:
        plt.close(fig)
    return path
