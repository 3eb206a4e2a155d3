"""phm.cwt: the transform against a NumPy evaluation of Torrence & Compo 1998 Eq. 4 (periodic
padding: exact), a tone's amplitude (L1), float32 against float64, frames against their
definition."""
import numpy as np
import pytest

import phm

FS = 1000.0


def numpy_morlet_cwt(x, scales, omega0=6.0):
    """Eq. 4 with FFT length N (periodic), analytic Morlet scaled to peak 2 (L1), Nyquist halved."""
    n = len(x)
    X = np.fft.fft(x)
    k = np.arange(n)
    omega = 2 * np.pi * k * FS / n
    out = np.empty((n, len(scales)), dtype=complex)
    for j, s in enumerate(scales):
        psi = 2.0 * np.exp(-0.5 * (s * omega - omega0) ** 2)
        H = np.zeros(n, dtype=complex)
        pos = (k >= 1) & (k < n / 2)
        H[pos] = X[pos] * psi[pos]
        if n % 2 == 0:
            H[n // 2] = 0.5 * X[n // 2] * psi[n // 2]
        out[:, j] = np.fft.ifft(H)
    return out


def test_transform_matches_numpy_tc98_periodic():
    x = np.random.default_rng(0).normal(size=1024)
    scales = phm.cwt.scales_from_frequency_range("morlet:6", 5, 400, 4, FS)
    t = phm.cwt.Cwt(len(x), scales, FS, padding="periodic")
    w = t.transform(x)
    expected = numpy_morlet_cwt(x, scales)
    assert w.coefficients.shape == (1024, len(scales)) and w.coefficients.dtype == np.complex128
    assert np.max(np.abs(w.coefficients - expected)) <= 1e-12 * np.max(np.abs(expected))
    np.testing.assert_array_equal(w.magnitude(), t.magnitude(x))
    np.testing.assert_allclose(w.frequencies, 6.0 / (2 * np.pi * scales), rtol=1e-14)


def test_tone_amplitude_at_its_scale():
    t = np.arange(4000) / FS
    x = 3.0 * np.cos(2 * np.pi * 50.0 * t)
    transform = phm.cwt.Cwt.from_frequency_range(len(x), 25, 100, 4, FS)
    j = int(np.argmin(np.abs(transform.frequencies - 50.0)))
    assert abs(transform.frequencies[j] - 50.0) <= 1e-9
    mag = transform.magnitude(x)[1000:3000, j]
    np.testing.assert_allclose(mag, 3.0, rtol=1e-6)


def test_float32_agrees_with_float64_and_frames_follow_their_definition():
    x = np.random.default_rng(1).normal(size=3000)
    t64 = phm.cwt.Cwt.from_frequency_range(len(x), 4, 200, 4, FS)
    t32 = phm.cwt.Cwt32.from_frequency_range(len(x), 4, 200, 4, FS)
    m64 = t64.magnitude(x)
    m32 = t32.magnitude(x.astype(np.float32))
    assert m32.dtype == np.float32
    assert np.max(np.abs(m32 - m64)) <= 1e-5 * np.max(m64)
    f = t64.frames(x, window_length=100, hop=100, multirate=False)
    expected = np.log1p(m64).reshape(30, 100, -1).mean(axis=1)
    np.testing.assert_allclose(f.values, expected, rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(f.window_start, np.arange(0, 3000, 100))
    fast = t64.frames(x)  # multi-rate: the error bound of docs/cwt.md
    assert np.max(np.abs(fast.values - expected)) <= 1e-3
    w = phm.cwt.cwt(x.astype(np.float32), t64.scales, FS)
    assert w.coefficients.dtype == np.complex64


def test_bad_input():
    scales = np.array([0.01, 0.02])
    with pytest.raises(ValueError):
        phm.cwt.Cwt(0, scales)
    with pytest.raises(ValueError):
        phm.cwt.Cwt(100, np.array([-1.0]))
    with pytest.raises(ValueError, match="wavelet|morl"):
        phm.cwt.Cwt(100, scales, wavelet="haar")
    with pytest.raises(ValueError, match="padding"):
        phm.cwt.Cwt(100, scales, padding="mirror")
    t = phm.cwt.Cwt(100, scales)
    with pytest.raises(ValueError):
        t.transform(np.zeros(99))
    with pytest.raises(ValueError):
        t.transform(np.full(100, np.nan))
    with pytest.raises(TypeError):
        t.transform("a signal")
    strided = np.random.default_rng(2).normal(size=200)[::2]
    np.testing.assert_array_equal(t.magnitude(strided), t.magnitude(np.ascontiguousarray(strided)))


def test_same_numbers_as_the_command_line_tool(tmp_path, cli):
    x = np.random.default_rng(3).normal(size=2000)
    np.savetxt(tmp_path / "x.csv", np.column_stack([np.arange(2000) / FS, x]), delimiter=",", header="t,alpha",
               comments="", fmt="%.17g")
    common = ["--in", tmp_path / "x.csv", "--column", "alpha", "--fs", 1000, "--fmin", 4, "--fmax", 200,
              "--voices", 4, "--quiet"]
    cli("cwt", *common, "--layout", "time", "--out", tmp_path / "mag.csv")
    cli("cwt", *common, "--frames", "--out", tmp_path / "frames.csv")
    t = phm.cwt.Cwt.from_frequency_range(len(x), 4, 200, 4, FS)
    mag = np.genfromtxt(tmp_path / "mag.csv", delimiter=",", skip_header=1)  # time, coi, then one column per scale
    np.testing.assert_array_equal(mag[:, 2:], t.magnitude(x))
    frames = np.genfromtxt(tmp_path / "frames.csv", delimiter=",", skip_header=1)  # window start, then the scales
    np.testing.assert_array_equal(frames[:, 1:], t.frames(x).values)
