"""An MPU-6050-like IMU on the cabinet, fed block-wise with the true kinematics.

The physics runs at ``dt`` (1 ms by default) and the host reads the sensor every
``sample_period`` (the paper's 300 ms). The plant buffers the true angular velocity and
specific force of the IMU point, one row per physics step, and hands :class:`Imu` one
block of ``n = round(sample_period / dt)`` rows per host sample, so the sensor costs one
vectorised call per host sample instead of one Python call per physics step.

Chain, per physics-rate row, for the 3 gyro and the 3 accelerometer channels at once:

1. White noise and a per-episode bias are added. The noise std is
   ``density * sqrt(1 / (2 dt))``: the datasheet density spread over the Nyquist band of
   the physics rate, so that after the DLPF the noise the host sees depends on the
   density and the cutoff, not on the choice of ``dt``. The bias stands for the residual
   error after a start-up calibration and is drawn once per :meth:`Imu.reset`.
2. The on-chip digital low-pass filter (DLPF), modelled as a 2nd-order Butterworth at
   ``dlpf_hz`` sampled at ``1 / dt``. Its state is carried across blocks, so feeding
   consecutive blocks is the same as filtering one long record.
3. Saturation at the full-scale range and quantisation to the 16-bit ADC, in two's
   complement codes (-2^15 .. 2^15 - 1), i.e. the top code is one LSB below full scale.
4. Host decimation: the host value of a period is the MEAN of the block's codes. Picking
   one sample out of 300 would alias everything above 1.67 Hz (the drum runs at 3 to
   15 Hz) into the 300 ms record; the mean is a box filter with nulls at multiples of
   1/T, and it also averages the noise and dithers the quantisation below one LSB.
5. Window statistics: beside the mean, the host gets the RMS of the AC part of each
   channel over the same period, ``sqrt(mean(y^2) - mean(y)^2)`` of the same clipped
   codes ``y``, in deg/s and g. A microcontroller reading the FIFO at the physics rate
   gets it for free (a sum and a sum of squares per window). It matters because the
   box-filter mean's gain at the drum's 3 to 15 Hz is only the residual between its
   nulls, and it swings with the drum speed, so the mean carries the vibration
   amplitude only weakly; the RMS carries it directly (``A |H(f)| / sqrt(2)`` for a
   sinusoid of amplitude ``A``, ``H`` the DLPF).

Steps 1-3 are the sensor (:meth:`Imu.codes`: the FIFO's codes at the physics rate);
steps 4-5 and theta/alpha below are a host reading it (:class:`HostReader`). One sensor
may have two hosts: the plant reads it at the policy's period and at the 0.3 s
reference period every reported metric comes from. The noise is drawn per reference
block (``noise_chunk``), so both hosts see the same codes.

What the controller gets is what the paper's pipeline reports: theta, the angle obtained
by integrating the host-read rate (``theta_k = theta_{k-1} + rate_k T``), and alpha, its
backward difference (``alpha_k = (rate_k - rate_{k-1}) / T``). Integrating a gyro makes
any residual bias a ramp: ``b t``, i.e. 0.05 deg/s is 60 deg after 20 minutes, whereas
the white noise only random-walks (0.005 deg/s/sqrt(Hz) is 0.2 deg after 20 minutes).
A cabinet that stands on its feet cannot tilt by tens of degrees, so the paper's
uncontrolled +/-60 deg in theta_x is most plausibly this drift, and the simulator
reproduces it by construction rather than hiding it.

All randomness comes from the ``numpy.random.Generator`` given to the constructor or to
the last :meth:`Imu.reset`, so a seeded reset reproduces an episode bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from scipy.signal import butter, lfilter_zi

from washenv.params import ImuParams

__all__ = ["HostReader", "ImuSample", "Imu"]

_RAD2DEG = 180.0 / math.pi
# The accelerometer is calibrated so that it reads 1 g at rest in the simulated world;
# 9.81 is SimParams.gravity's default. Pass ``g_ms2`` when the world uses another value.
DEFAULT_G_MS2 = 9.81

_NO_NOISE = np.zeros((6, 0))


@njit(cache=True)
def _filter_rows(gyro, sf, noise, to_code, noise_code, bias_code, b, a, zi, lo, hi,
                 codes):  # pragma: no cover - compiled
    """Steps 1-3 of the chain, channel by channel (0-2 gyro, 3-5 accelerometer), in ADC
    codes: noise and bias, the DLPF (direct form II transposed, state ``zi`` updated in
    place), rounding and saturation, into ``codes`` (6, n)."""
    n = gyro.shape[0]
    b0, b1, b2, a1, a2 = b[0], b[1], b[2], a[1], a[2]
    for c in range(6):
        z0, z1 = zi[c, 0], zi[c, 1]
        for k in range(n):
            x = (gyro[k, c] if c < 3 else sf[k, c - 3]) * to_code[c]
            if noise.shape[1] > 0:
                x += noise[c, k] * noise_code[c]
            x += bias_code[c]
            y = b0 * x + z0
            z0 = b1 * x - a1 * y + z1
            z1 = b2 * x - a2 * y
            codes[c, k] = min(max(np.rint(y), lo), hi)
        zi[c, 0], zi[c, 1] = z0, z1


@njit(cache=True)
def _window_sums(codes, total, squares):  # pragma: no cover - compiled
    """Each channel's sum of codes and sum of squared deviations from its mean: two
    passes, so no cancellation at large means (the accelerometer's z sits at 2048
    codes)."""
    n = codes.shape[1]
    for c in range(6):
        s = 0.0
        for k in range(n):
            s += codes[c, k]
        total[c] = s
        mean = s / n
        d2 = 0.0
        for k in range(n):
            d = codes[c, k] - mean
            d2 += d * d
        squares[c] = d2


@dataclass(frozen=True)
class ImuSample:
    """One host-rate sample; arrays are read-only (3,) float64, axes x, y, z."""

    t: float  # time of the sample (end of its block), s
    theta_deg: np.ndarray  # integrated gyro rate (the paper's theta), deg
    alpha_dps2: np.ndarray  # backward difference of the rate (the paper's alpha), deg/s^2
    rate_dps: np.ndarray  # host-read gyro rate of this period, deg/s
    accel_g: np.ndarray  # host-read accelerometer (specific force) of this period, g
    # RMS of the AC part of the period's codes (about their mean), deg/s and g.
    gyro_rms_dps: np.ndarray = field(default_factory=lambda: _frozen(np.zeros(3)))
    accel_rms_g: np.ndarray = field(default_factory=lambda: _frozen(np.zeros(3)))


def _frozen(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


class HostReader:
    """The host's side of the chain (steps 4-5 and the paper's theta and alpha): it reads
    the sensor's FIFO every ``block`` physics rows and makes one :class:`ImuSample` of
    them. Two readers of one :class:`Imu` see the same codes, so a policy that reads the
    sensor every 0.1 s and the benchmark's reference chain, which reads it every 0.3 s
    (:data:`washenv.metrics.REFERENCE_IMU_PERIOD`), measure the same sensor."""

    def __init__(self, block: int, dt: float, lsb: np.ndarray) -> None:
        if isinstance(block, bool) or not isinstance(block, int) or block < 1:
            raise ValueError(f"block = {block!r}: must be an integer >= 1 (physics rows)")
        self.block = block
        self._dt = float(dt)
        self._lsb = lsb
        self._window = np.empty((6, block))
        self.reset()

    @property
    def period(self) -> float:
        return self.block * self._dt

    def reset(self) -> None:
        self._theta = np.zeros(3)
        self._prev_rate = np.zeros(3)
        self._steps = 0
        self._fill = 0

    @property
    def rows_to_sample(self) -> int:
        """Rows still needed before the next sample is complete."""
        return self.block - self._fill

    def push(self, codes: np.ndarray) -> ImuSample | None:
        """Add the FIFO's next rows (6, m), m <= :attr:`rows_to_sample`; the sample they
        complete, if they do."""
        m = codes.shape[1]
        if m > self.block - self._fill:
            raise ValueError(f"codes: {m} rows, but only {self.block - self._fill} fit "
                             "before this reader's next sample")
        if self._fill == 0 and m == self.block:
            return self.sample(codes)
        self._window[:, self._fill:self._fill + m] = codes
        self._fill += m
        if self._fill < self.block:
            return None
        self._fill = 0
        return self.sample(self._window)

    def sample(self, codes: np.ndarray) -> ImuSample:
        """One host sample of a whole window of codes (6, n), any n >= 1."""
        n = codes.shape[1]
        total, squares = np.empty(6), np.empty(6)
        _window_sums(codes, total, squares)
        host = total * (self._lsb / n)
        rms = np.sqrt(squares * (1.0 / n)) * self._lsb
        period = n * self._dt
        rate = host[:3]  # views of a fresh array, so they may be handed out read-only
        alpha = (rate - self._prev_rate) * (1.0 / period)
        # A new array each time (never in place), so the sample may share it read-only.
        self._theta = _frozen(self._theta + rate * period)
        self._prev_rate = rate
        self._steps += n
        return ImuSample(t=self._steps * self._dt, theta_deg=self._theta,
                         alpha_dps2=_frozen(alpha), rate_dps=_frozen(rate),
                         accel_g=_frozen(host[3:]), gyro_rms_dps=_frozen(rms[:3]),
                         accel_rms_g=_frozen(rms[3:]))


class Imu:
    """Block-based MPU-6050-like IMU: see the module docstring for the chain.

    :meth:`process` is the sensor read by its own host every ``sample_period``. For more
    than one host period, :meth:`codes` gives the FIFO's rows and each
    :class:`HostReader` (:meth:`reader`) makes its own samples of them.

    ``noise_chunk`` (rows): draw the white noise ``(6, noise_chunk)`` at a time and hand
    it out row by row, so that a row's noise does not depend on how the rows are grouped
    into calls (a policy's 0.1 s reads and the 0.3 s reference then see one sensor). None
    draws ``(6, n)`` for each call of n rows.
    """

    def __init__(self, params: ImuParams, dt: float, rng: np.random.Generator, *,
                 g_ms2: float = DEFAULT_G_MS2, noise_chunk: int | None = None) -> None:
        if not isinstance(params, ImuParams):
            raise ValueError(f"params = {params!r}: must be an ImuParams")
        if not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt = {dt!r}: must be a finite number > 0 (s)")
        if not (isinstance(g_ms2, int | float) and math.isfinite(g_ms2) and g_ms2 > 0):
            raise ValueError(f"g_ms2 = {g_ms2!r}: must be a finite number > 0 (m/s^2)")
        if noise_chunk is not None and (isinstance(noise_chunk, bool)
                                        or not isinstance(noise_chunk, int) or noise_chunk < 1):
            raise ValueError(f"noise_chunk = {noise_chunk!r}: must be None or an integer >= 1")
        # A tolerance: sample_period == dt written as two floats a bit apart is one row.
        if params.sample_period < dt * (1.0 - 1e-9):
            raise ValueError(f"imu.sample_period = {params.sample_period}: must be >= dt = {dt}"
                             " (the host cannot sample faster than the physics)")
        nyquist = 0.5 / dt
        if params.dlpf_hz >= nyquist:
            raise ValueError(f"imu.dlpf_hz = {params.dlpf_hz}: must be below the physics "
                             f"Nyquist frequency 1/(2 dt) = {nyquist:g} Hz")
        self._params = params
        self._dt = float(dt)
        self._n = max(1, round(params.sample_period / dt))
        self._g = float(g_ms2)
        self._noise_chunk = noise_chunk

        # Channels 0-2 gyro (deg/s), 3-5 accelerometer (g), stacked channel-major (6, n) so
        # that each stage is one numpy call and the filter and the mean run along
        # contiguous memory. The chain works in ADC codes (LSB units) throughout: the
        # filter is linear, so scaling before it instead of after saves a pass.
        half = 2 ** (params.adc_bits - 1)
        self._lsb = np.array([params.gyro_range_dps / half] * 3
                             + [params.accel_range_g / half] * 3)
        inv_lsb = 1.0 / self._lsb
        to_units = np.array([_RAD2DEG] * 3 + [1.0 / self._g] * 3)
        self._si_to_code = to_units * inv_lsb
        nyq_bw = 1.0 / (2.0 * self._dt)
        noise_std = np.array([params.gyro_noise_density] * 3
                             + [params.accel_noise_density] * 3) * math.sqrt(nyq_bw)
        self._noise_code = noise_std * inv_lsb
        self._has_noise = bool(np.any(noise_std > 0))
        self._bias_std = np.array([params.gyro_bias_std_dps] * 3 + [params.accel_bias_std_g] * 3)
        self._inv_lsb = inv_lsb
        self._code_lo = float(-half)
        self._code_hi = float(half - 1)
        # One 2nd-order section in (b, a) form, run by _filter_rows (compiled).
        b, a = butter(2, params.dlpf_hz, btype="low", fs=1.0 / self._dt)
        self._b: np.ndarray = np.asarray(b, dtype=float)
        self._a: np.ndarray = np.asarray(a, dtype=float)
        self._zi_unit = lfilter_zi(self._b, self._a)  # steady state for a unit input
        self._rest = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])  # at rest: 1 g up on z
        self.host = HostReader(self._n, self._dt, self._lsb)
        self._readers: list[HostReader] = [self.host]
        self.reset(rng)

    # ----------------------------------------------------------------- properties
    @property
    def params(self) -> ImuParams:
        return self._params

    @property
    def dt(self) -> float:
        return self._dt

    @property
    def block_length(self) -> int:
        """Physics steps per host sample, round(sample_period / dt), >= 1."""
        return self._n

    @property
    def period(self) -> float:
        """The effective host period block_length * dt (s), which theta integrates over."""
        return self._n * self._dt

    @property
    def filter_ba(self) -> tuple[np.ndarray, np.ndarray]:
        """The DLPF's (b, a) coefficients at the physics rate (copies)."""
        return self._b.copy(), self._a.copy()

    @property
    def gyro_bias_dps(self) -> np.ndarray:
        """This episode's gyro bias, deg/s (copy)."""
        return self._bias[:3].copy()

    @property
    def accel_bias_g(self) -> np.ndarray:
        """This episode's accelerometer bias, g (copy)."""
        return self._bias[3:].copy()

    @property
    def time(self) -> float:
        return self._steps * self._dt

    def reader(self, block: int) -> HostReader:
        """A second host reading this sensor every ``block`` rows (reset with it)."""
        r = HostReader(block, self._dt, self._lsb)
        self._readers.append(r)
        return r

    # ----------------------------------------------------------------- episode
    def reset(self, rng: np.random.Generator) -> ImuSample:
        """Start an episode: new biases from ``rng``, which also feeds the noise from now on.

        The DLPF starts in the steady state of a sensor at rest (zero rate, 1 g up, plus
        the bias): a real IMU has been powered long before the spin starts, and a filter
        started from zero would show a spurious 0 -> 1 g step in the first sample.
        """
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng = {rng!r}: must be a numpy.random.Generator")
        self._rng = rng
        self._bias = rng.standard_normal(6) * self._bias_std
        self._bias_code = self._bias * self._inv_lsb
        # lfilter's zi for axis=-1 of a (6, n) input has shape (channels, order).
        rest_code = (self._rest + self._bias) * self._inv_lsb
        self._zi = rest_code[:, None] * self._zi_unit[None, :]
        self._noise = _NO_NOISE
        self._noise_at = 0
        self._steps = 0
        for r in self._readers:
            r.reset()
        return ImuSample(t=0.0, theta_deg=_frozen(np.zeros(3)), alpha_dps2=_frozen(np.zeros(3)),
                         rate_dps=_frozen(np.zeros(3)),
                         accel_g=_frozen(self._rest[3:].copy()),
                         gyro_rms_dps=_frozen(np.zeros(3)), accel_rms_g=_frozen(np.zeros(3)))

    def _draw_noise(self, n: int) -> np.ndarray:
        if not self._has_noise:
            return _NO_NOISE
        chunk = self._noise_chunk
        if chunk is None:
            return self._rng.standard_normal((6, n))
        parts = []
        while n > 0:
            if self._noise_at == self._noise.shape[1]:
                self._noise = self._rng.standard_normal((6, chunk))
                self._noise_at = 0
            take = min(n, chunk - self._noise_at)
            parts.append(self._noise[:, self._noise_at:self._noise_at + take])
            self._noise_at += take
            n -= take
        return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=1)

    def codes(self, gyro_rad_s: np.ndarray, specific_force: np.ndarray) -> np.ndarray:
        """Steps 1-3 for n rows of true kinematics: the FIFO's codes (6, n).

        ``gyro_rad_s``: (n, 3) true angular velocity in the cabinet frame, rad/s.
        ``specific_force``: (n, 3) true specific force in the cabinet frame, m/s^2
        ((0, 0, +g) at rest).
        """
        gyro = np.asarray(gyro_rad_s, dtype=float)
        sf = np.asarray(specific_force, dtype=float)
        if gyro.ndim != 2 or gyro.shape[1] != 3 or gyro.shape[0] < 1:
            raise ValueError(f"gyro_rad_s: shape {gyro.shape}, must be (n, 3) with n >= 1")
        if sf.shape != gyro.shape:
            raise ValueError(f"specific_force: shape {sf.shape}, must equal gyro_rad_s's "
                             f"{gyro.shape}")
        n = gyro.shape[0]
        noise = self._draw_noise(n)
        zi = self._zi.copy()
        codes = np.empty((6, n))
        _filter_rows(gyro, sf, noise, self._si_to_code, self._noise_code, self._bias_code,
                     self._b, self._a, zi, self._code_lo, self._code_hi, codes)
        # Every coefficient of the IIR DLPF is non-zero, so a NaN or inf anywhere in the
        # block (or a finite value that overflows) ends up in its state: checking 12 numbers
        # here replaces two passes over the inputs. The state is committed only after.
        if not math.isfinite(float(np.add.reduce(zi, axis=None))):
            self._raise_non_finite(gyro, sf)
        self._zi = zi
        self._steps += n
        return codes

    def process(self, gyro_rad_s: np.ndarray, specific_force: np.ndarray) -> ImuSample:
        """Consume one block of true kinematics (n rows of physics steps), return the
        sample of this sensor's own host (:attr:`host`).

        ``n`` is normally :attr:`block_length`; any n >= 1 works and the sample then
        covers n * dt. See :meth:`codes` for the arguments.
        """
        return self.host.sample(self.codes(gyro_rad_s, specific_force))

    @staticmethod
    def _raise_non_finite(gyro: np.ndarray, sf: np.ndarray) -> None:
        if not np.isfinite(gyro).all():
            raise ValueError("gyro_rad_s: contains NaN or inf")
        if not np.isfinite(sf).all():
            raise ValueError("specific_force: contains NaN or inf")
        raise ValueError("gyro_rad_s, specific_force: values so large that the sensor model "
                         "overflows (|value| ~ 1e300)")
