#!/usr/bin/python3
"""Seeds of the binary-format fuzz targets, written by the reference writers (run from
fuzz/corpus with /usr/bin/python3; make_seeds.sh calls it). Small and deterministic:
x[k] = sin(0.01 k (k+1)), k = 0..31."""
import ctypes
import ctypes.util
import pathlib

import h5py
import numpy as np
import scipy.io
import scipy.io.wavfile

n = 32
k = np.arange(n, dtype=np.float64)
x = np.sin(0.01 * k * (k + 1))
y = np.cos(0.02 * k)
m = np.column_stack([x, y])
for d in ("npy", "npz", "mat", "sound", "hdf5"):
    pathlib.Path(d).mkdir(exist_ok=True)

np.save("npy/plain_f8.npy", x)
np.save("npy/matrix_fortran_f4_be.npy", np.asfortranarray(m.astype(">f4")))
np.save("npy/ints_u2.npy", (k * 3).astype(np.uint16))
rec = np.zeros(3, dtype=[("rms", "<f8"), ("mode", "<U3"), ("ok", "?")])
rec["rms"], rec["mode"], rec["ok"] = [0.5, 1.5, 2.5], ["M0", "007", "é"], [True, False, True]
np.save("npy/structured.npy", rec)
with open("npy/version2.npy", "wb") as f:
    np.lib.format.write_array(f, m, version=(2, 0))

np.savez("npz/stored.npz", x=x, y=y)
np.savez_compressed("npz/deflated.npz", a=m, b=(k - 5).astype(np.int32))

scipy.io.savemat("mat/v5.mat", {"X097_DE_time": x.reshape(-1, 1), "X097RPM": np.array([[1796.0]]),
                                "row": y.reshape(1, -1).astype(np.int16), "label": "normal"})
scipy.io.savemat("mat/v5_compressed.mat", {"acc": m}, do_compression=True)
scipy.io.savemat("mat/v4.mat", {"acc": m, "rpm": np.array([[1797.0]])}, format="4")

with h5py.File("hdf5/recording.h5", "w") as f:
    g = f.create_group("bearing1")
    a = g.create_dataset("acc", data=m)
    a.attrs["sample_rate"] = 25600.0
    g.create_dataset("temp", data=y[:8].astype(np.float32))
with h5py.File("hdf5/chunked.h5", "w") as f:
    f.create_dataset("x", data=x, chunks=(8,), compression="gzip")

scipy.io.wavfile.write("sound/stereo_i16.wav", 8000, (m * 10000).astype(np.int16))
scipy.io.wavfile.write("sound/mono_f32.wav", 12000, x.astype(np.float32))
scipy.io.wavfile.write("sound/mono_u8.wav", 4000, ((x + 1) * 100).astype(np.uint8))


# FLAC through libsndfile itself (the library phm reads it with; no Python FLAC writer here).
class SfInfo(ctypes.Structure):
    _fields_ = [("frames", ctypes.c_int64), ("samplerate", ctypes.c_int), ("channels", ctypes.c_int),
                ("format", ctypes.c_int), ("sections", ctypes.c_int), ("seekable", ctypes.c_int)]


sf = ctypes.CDLL(ctypes.util.find_library("sndfile"))
sf.sf_open.restype = ctypes.c_void_p
sf.sf_open.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.POINTER(SfInfo)]
sf.sf_writef_double.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.c_int64]
sf.sf_close.argtypes = [ctypes.c_void_p]
SFM_WRITE, SF_FORMAT_FLAC, SF_FORMAT_PCM_16 = 0x20, 0x170000, 0x0002
info = SfInfo(0, 16000, 2, SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 0, 0)
handle = sf.sf_open(b"sound/stereo_i16.flac", SFM_WRITE, ctypes.byref(info))
assert handle, "libsndfile cannot write FLAC"
frames = np.ascontiguousarray(m * 0.5)
sf.sf_writef_double(handle, frames.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n)
sf.sf_close(handle)
