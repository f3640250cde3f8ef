"""Sim-to-command report: how well the simulated servos followed the commanded MotorTrack."""

from dataclasses import dataclass

import numpy as np

from singingbot.motor_layout import default_layout

MAX_LAG_FRAMES = 15


@dataclass(frozen=True)
class TrackingReport:
    """Per-motor tracking statistics, arrays of shape (n_motors,) in the layout's column order.

    Attributes
    ----------
    rms_error : normalized units (fraction of the servo range), achieved - command
    saturation : fraction of frames in which the servo was at its torque limit, in [0, 1]
    lag_frames : delay of the achieved trace behind the command at the cross-correlation peak
        (0..MAX_LAG_FRAMES); -1 where the command does not move (no lag can be measured)
    """

    rms_error: np.ndarray
    saturation: np.ndarray
    lag_frames: np.ndarray
    motor_names: tuple[str, ...] = ()
    """The motors, in column order (empty: the default head's)."""

    def format(self, top: int = 8) -> str:
        """A short human-readable summary: overall figures and the worst-tracking motors."""
        names = self.motor_names or default_layout().motor_names
        moving = self.lag_frames >= 0
        lags = self.lag_frames[moving]
        lines = [
            f"sim-to-command: mean RMS error {self.rms_error.mean():.4f}, max {self.rms_error.max():.4f} "
            f"({names[int(np.argmax(self.rms_error))]}); torque saturation {100 * self.saturation.mean():.1f}% "
            f"of motor-frames; median lag {np.median(lags) if len(lags) else float('nan'):.0f} frames "
            f"over {int(moving.sum())} moving motors"
        ]
        order = np.argsort(-self.rms_error)[:top]
        lines.append("  motor                    rms     sat%  lag")
        for i in order:
            lag = f"{self.lag_frames[i]:d}" if self.lag_frames[i] >= 0 else "-"
            lines.append(f"  {names[i]:<22} {self.rms_error[i]:.4f} {100 * self.saturation[i]:6.1f}  {lag:>3}")
        return "\n".join(lines)


def best_lag(command: np.ndarray, achieved: np.ndarray, *, max_lag: int = MAX_LAG_FRAMES) -> int:
    """Frames by which ``achieved`` trails ``command`` (argmax of their normalized cross-correlation).

    Returns -1 if the command is (numerically) constant.
    """
    c = command - command.mean()
    a = achieved - achieved.mean()
    if c.std() < 1e-6 or a.std() < 1e-9:
        return -1
    n = len(c)
    scores = []
    for lag in range(0, min(max_lag, n - 2) + 1):
        x, y = c[: n - lag], a[lag:]
        denom = np.linalg.norm(x) * np.linalg.norm(y)
        scores.append(float(x @ y / denom) if denom > 0 else -np.inf)
    return int(np.argmax(scores))


def tracking_report(
    command: np.ndarray, achieved: np.ndarray, saturated: np.ndarray, *, motor_names: tuple[str, ...] = ()
) -> TrackingReport:
    """Build the report from (T, M) command, (T, M) achieved positions and (T, M) bool torque saturation.

    ``motor_names``: the M motors in column order (default: the default head's).
    """
    command, achieved = np.asarray(command, float), np.asarray(achieved, float)
    rms = np.sqrt(((achieved - command) ** 2).mean(axis=0))
    sat = np.asarray(saturated, bool).mean(axis=0)
    lags = np.array([best_lag(command[:, j], achieved[:, j]) for j in range(command.shape[1])])
    return TrackingReport(rms, sat, lags, tuple(motor_names))
