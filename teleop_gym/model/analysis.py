"""Numbers from a logged run (:class:`teleop_gym.simulation.sim.RunResult`): windows, values at
given times, and the force ripple of the sampled sign term (docs/model.md section 7)."""

from __future__ import annotations

import numpy as np


def norms(result, prefix: str) -> np.ndarray:
    """|v| per tick of a vector signal such as ``e11``."""
    return np.linalg.norm(result.pair(prefix), axis=1)


def window(result, start: float, stop: float) -> np.ndarray:
    t = result.t
    return (t >= start - 1e-9) & (t <= stop + 1e-9)


def at(values: np.ndarray, result, t: float):
    """The value at time ``t`` [s], or None where the run had ended."""
    k = int(round(t / (result.t[1] - result.t[0]))) if len(result.t) > 1 else 0
    k = min(k, len(values) - 1) if t < result.t_end + 1e-9 else None
    return None if k is None or k < 0 else float(values[k])


def at_times(values: np.ndarray, result, times) -> dict:
    return {str(t): at(values, result, t) for t in times}


def max_in(values, result, start, stop):
    mask = window(result, start, stop)
    return float(values[mask].max()) if mask.any() else None


def force_ripple(result, start: float = 5.0, stop: float = 12.0) -> dict:
    """The sampled ``beta Int sgn(e2)`` oscillation in T1: peak, RMS, main line."""
    mask = window(result, start, stop)
    if mask.sum() < 200:
        return {}
    dt = result.t[1] - result.t[0]
    width = max(3, int(round(0.02 / dt)) | 1)  # 20 ms moving average as the slow part
    kernel = np.ones(width) / width
    peaks, rms, lines = [], [], []
    for column in ("T1_x", "T1_y"):
        signal = result[column][mask]
        slow = np.convolve(signal, kernel, mode="same")
        residual = (signal - slow)[width:-width]
        peaks.append(np.abs(residual).max())
        rms.append(np.sqrt(np.mean(residual**2)))
        spectrum = np.abs(np.fft.rfft(residual * np.hanning(len(residual))))
        freq = np.fft.rfftfreq(len(residual), dt)
        band = freq > 5.0
        lines.append(freq[band][np.argmax(spectrum[band])])
    return {
        "window_s": [start, stop],
        "peak_N": max(peaks),
        "rms_N": float(np.mean(rms)),
        "main_line_Hz": [float(x) for x in lines],
    }
