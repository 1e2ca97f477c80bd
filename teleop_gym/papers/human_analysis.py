"""The analyses of the human-factors experiments (``teleop-gym reproduce human``,
docs/human.md): each turns logged signals into the figure a human-factors study reports.

They read arrays only, never the simulation, so that a test can feed each one a
synthetic signal of known slope, frequency, delay or stiffness and recover it.

- :func:`fitts` -- Fitts' law with the effective width (ISO 9241-9; Soukoreff and
  MacKenzie 2004): ``MT = a + b IDe``, its r^2 and the throughput, the mean over
  conditions of ``IDe / MT``.
- :func:`describing_function`, :func:`crossover` -- the crossover model (McRuer and
  Krendel 1974): the open loop at a sum-of-sines' frequencies, the crossover frequency,
  the phase margin and the effective delay of ``w_c e^(-tau s) / s``.
- :func:`spectrum`, :func:`tremor` -- Welch's power spectrum (numpy: scipy is no
  dependency), the acceleration's peak, the RMS in the tremor band, the share below 2 Hz.
- :func:`onset` -- a response's onset after a step (5 % of its peak speed).
- :func:`stiffness` -- the endpoint stiffness matrix from perturbations (least squares),
  its ellipse's axes, orientation and ratio.
"""

from __future__ import annotations

import math

import numpy as np

EFFECTIVE_WIDTH_FACTOR = 4.133  # We = 4.133 SD: 96 % of a normal spread (ISO 9241-9)


# -- Fitts' law ------------------------------------------------------------------------
def effective_width(endpoints) -> float:
    """``4.133`` times the standard deviation of the endpoints along the movement."""
    endpoints = np.asarray(endpoints, dtype=float)
    if endpoints.size < 2:
        raise ValueError(f"effective_width: {endpoints.size} endpoint(s); expected >= 2")
    return EFFECTIVE_WIDTH_FACTOR * float(np.std(endpoints, ddof=1))


def fitts(distances, widths, times) -> dict:
    """Fitts' law over conditions: ``distances`` De [m] (the mean movement), ``widths``
    We [m] (effective), ``times`` MT [s] (mean per condition), one entry each.

    Returns ``a`` [s], ``b`` [s/bit], ``r2``, ``throughput_bits_s`` (the mean of
    IDe/MT, Soukoreff and MacKenzie 2004's "mean of means") and the ``ide_bits``."""
    d, w, mt = (np.asarray(v, dtype=float) for v in (distances, widths, times))
    if not (d.shape == w.shape == mt.shape) or d.size < 3:
        raise ValueError(f"fitts: {d.size} condition(s) of unequal sizes or fewer than 3")
    if np.any(d <= 0) or np.any(w <= 0) or np.any(mt <= 0):
        raise ValueError("fitts: distances, widths and times must be > 0")
    ide = np.log2(d / w + 1.0)
    b, a = np.polyfit(ide, mt, 1)
    fitted = a + b * ide
    total = float(np.sum((mt - mt.mean()) ** 2))
    r2 = 1.0 - float(np.sum((mt - fitted) ** 2)) / total if total > 0 else float("nan")
    return {
        "a_s": float(a),
        "b_s_per_bit": float(b),
        "r2": r2,
        "throughput_bits_s": float(np.mean(ide / mt)),
        "ide_bits": ide.tolist(),
    }


# -- the crossover model ---------------------------------------------------------------
def _fourier_at(signal: np.ndarray, t: np.ndarray, frequency: float) -> complex:
    """The signal's complex amplitude at ``frequency`` [Hz] over whole periods of ``t``."""
    return complex(np.mean(signal * np.exp(-2j * math.pi * frequency * t)))


def describing_function(t, error, output, frequencies) -> np.ndarray:
    """The open loop ``Y(jw) / E(jw)`` at each input frequency [Hz]: ``error`` the
    displayed error (target - output), ``output`` the controlled element's output.
    ``t`` must span whole periods of every frequency (a sum-of-sines run does)."""
    t, e, y = (np.asarray(v, dtype=float) for v in (t, error, output))
    return np.array([_fourier_at(y, t, f) / _fourier_at(e, t, f) for f in frequencies])


def crossover(frequencies, loop) -> dict:
    """The crossover model's figures from the open loop at the input frequencies [Hz]:
    ``crossover_rad_s`` where ``|loop|`` falls through 1 (log-log interpolation), the
    ``phase_margin_deg`` there, and ``tau_s``, the effective delay of the fit
    ``phase = -90 deg - w tau`` over the frequencies (least squares through the origin).

    The phase is unwrapped along the frequencies and its branch is chosen at crossover,
    where the phase is in (-360, 0] deg (so the margin is in (-180, 180]). The lowest
    frequency's phase is the least sure (the loop's gain is highest there and the error
    smallest), so anchoring the branch there (as before 2026-12-24) could put the whole
    curve a turn off: a 393 deg margin and a negative delay. Where the gain never falls
    through 1, the lowest frequency's phase is taken in (-180, 180]."""
    f = np.asarray(frequencies, dtype=float)
    loop = np.asarray(loop, dtype=complex)
    w = 2 * math.pi * f
    gain = np.abs(loop)
    phase = np.unwrap(np.angle(loop))
    below = np.nonzero((gain[:-1] >= 1.0) & (gain[1:] < 1.0))[0]
    if below.size == 0:
        phase -= 2 * math.pi * round(phase[0] / (2 * math.pi))  # the lowest in (-pi, pi]
        wc, margin = float("nan"), float("nan")
    else:
        i = int(below[0])
        x0, x1 = math.log(w[i]), math.log(w[i + 1])
        g0, g1 = math.log(gain[i]), math.log(gain[i + 1])
        s = g0 / (g0 - g1)
        wc = math.exp(x0 + s * (x1 - x0))
        phase_c = phase[i] + s * (phase[i + 1] - phase[i])
        turns = math.ceil(phase_c / (2 * math.pi))  # phase_c - 2 pi turns in (-2 pi, 0]
        phase -= 2 * math.pi * turns
        margin = math.degrees(math.pi + phase_c - 2 * math.pi * turns)
    lag = -(phase + math.pi / 2)  # = w tau for the model
    tau = float(np.sum(w * lag) / np.sum(w * w))
    return {
        "crossover_rad_s": wc,
        "phase_margin_deg": margin,
        "tau_s": tau,
        "gain": gain.tolist(),
        "phase_deg": np.degrees(phase).tolist(),
    }


def sum_of_sines(t, frequencies, amplitudes, phases) -> np.ndarray:
    """The target ``sum_k A_k sin(2 pi f_k t + phi_k)``."""
    t = np.asarray(t, dtype=float)[:, None]
    return np.sum(
        np.asarray(amplitudes) * np.sin(2 * math.pi * np.asarray(frequencies) * t + phases),
        axis=1,
    )


# -- tremor ----------------------------------------------------------------------------
def spectrum(signal, rate: float, segment: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """Welch's one-sided power spectral density: (frequencies [Hz], density [unit^2/Hz]),
    Hann windows of ``segment`` seconds overlapping by half, each detrended (mean). A
    (n, 2) signal is taken as a vector: its axes' densities add."""
    x = np.asarray(signal, dtype=float)
    if x.ndim == 2:
        f, p = spectrum(x[:, 0], rate, segment)
        for i in range(1, x.shape[1]):
            p = p + spectrum(x[:, i], rate, segment)[1]
        return f, p
    n = int(round(segment * rate))
    if n < 8 or x.size < n:
        raise ValueError(f"spectrum: {x.size} samples for segments of {n}; expected more")
    window = np.hanning(n)
    scale = 1.0 / (rate * np.sum(window**2))
    step = n // 2
    starts = range(0, x.size - n + 1, step)
    power = np.zeros(n // 2 + 1)
    for s in starts:
        piece = x[s : s + n] - x[s : s + n].mean()
        power += np.abs(np.fft.rfft(piece * window)) ** 2
    power *= scale / len(starts)
    power[1:-1] *= 2.0  # one-sided
    return np.fft.rfftfreq(n, 1.0 / rate), power


def band_rms(frequencies, density, low: float, high: float) -> float:
    """The RMS of the part of a spectrum in [low, high] Hz (the density's integral)."""
    f, p = np.asarray(frequencies), np.asarray(density)
    inside = (f >= low) & (f <= high)
    return float(math.sqrt(np.sum(p[inside]) * (f[1] - f[0])))


def tremor(signal, rate: float, band=(6.0, 12.0), search=(3.0, 30.0)) -> dict:
    """A hold's tremor: ``peak_hz`` (the peak in ``search`` of the signal's second
    derivative's spectrum: the acceleration's, for a position), ``rms`` in
    ``band`` (the signal's unit), ``voluntary_share`` (the share of power below 2 Hz,
    over all but the mean). A (n, 2) signal is taken as a vector (:func:`spectrum`)."""
    f, p = spectrum(signal, rate)
    look = (f >= search[0]) & (f <= search[1])
    # the peak of the acceleration's spectrum (f^4 times the position's), as tremor is
    # measured with accelerometers: a position's spectrum falls from its slow wander
    peak = float(f[look][np.argmax(p[look] * f[look] ** 4)])
    total = float(np.sum(p[1:]))
    slow = float(np.sum(p[(f > 0) & (f < 2.0)]))
    return {
        "peak_hz": peak,
        "rms": band_rms(f, p, *band),
        "voluntary_share": slow / total if total > 0 else float("nan"),
    }


# -- reaction time ---------------------------------------------------------------------
def onset(t, position, start: float, fraction: float = 0.05) -> float:
    """The delay [s] from ``start`` to the response's onset: the first time after it at
    which the speed exceeds ``fraction`` of its peak after ``start``. A 1-D ``position``
    is a coordinate toward the target (its signed rate counts, motion away does not);
    a (n, 2) one a point (its speed counts). NaN where nothing moves."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(position, dtype=float)
    if x.ndim == 1:
        speed = np.gradient(x, t)
    else:
        speed = np.linalg.norm(np.gradient(x, t, axis=0), axis=1)
    after = t >= start
    if not np.any(after) or speed[after].max() <= 0:
        return float("nan")
    peak = speed[after].max()
    index = np.nonzero(after & (speed > fraction * peak))[0]
    return float(t[index[0]] - start) if index.size else float("nan")


# -- endpoint stiffness ----------------------------------------------------------------
def stiffness(displacements, forces) -> dict:
    """The endpoint stiffness ``K`` of ``dF = -K dx`` from perturbations: ``displacements``
    and the hand's restoring ``forces`` as (n, 2) arrays (least squares). Returns the
    matrix, its symmetric part's axes ``major``/``minor`` [N/m], the major axis'
    ``orientation_deg`` (from +x, in [0, 180)), their ``ratio`` and the ``magnitude``
    (the square root of the determinant, Mussa-Ivaldi et al. 1985's size)."""
    dx, df = np.asarray(displacements, float), np.asarray(forces, float)
    if dx.shape != df.shape or dx.ndim != 2 or dx.shape[1] != 2 or dx.shape[0] < 2:
        raise ValueError(f"stiffness: shapes {dx.shape} and {df.shape}; expected (n >= 2, 2)")
    solution, *_ = np.linalg.lstsq(dx, -df, rcond=None)  # dx @ K.T = -df
    k = solution.T
    symmetric = (k + k.T) / 2
    values, vectors = np.linalg.eigh(symmetric)
    major, minor = float(values[1]), float(values[0])
    axis = vectors[:, 1]
    orientation = math.degrees(math.atan2(axis[1], axis[0])) % 180.0
    return {
        "matrix_N_m": k.tolist(),
        "major_N_m": major,
        "minor_N_m": minor,
        "orientation_deg": orientation,
        "ratio": major / minor if minor > 0 else float("inf"),
        "magnitude_N_m": float(math.sqrt(max(np.linalg.det(symmetric), 0.0))),
    }
