#!/usr/bin/python3
"""Fixtures of tests/io written by the reference tools (numpy.save/savez, scipy.io.savemat,
h5py, scipy.io.wavfile). Deterministic: run with /usr/bin/python3 to regenerate.
The expected values are recomputed in the tests from the same closed forms:
  x[k] = sin(0.01*k*(k+1)) + 0.001*k,  k = 0..n-1  (see tests/io/formats_test.cpp)."""
import numpy as np
import scipy.io
import scipy.io.wavfile
import h5py

n = 64
k = np.arange(n, dtype=np.float64)
x = np.sin(0.01 * k * (k + 1)) + 0.001 * k
y = np.cos(0.02 * k)
m = np.column_stack([x, y])                     # 64 x 2

np.save("plain_f8.npy", x)                       # 1-D float64
np.save("matrix_f8.npy", m)                      # 2-D C order
np.save("matrix_fortran.npy", np.asfortranarray(m))
np.save("matrix_f4_be.npy", m.astype(">f4"))     # big-endian float32
np.save("ints_i2.npy", (k - 10).astype(np.int16))
rec = np.zeros(4, dtype=[("rms", "<f8"), ("mode", "<U3"), ("n", "<i4")])
rec["rms"] = [0.5, 1.5, 2.5, 3.5]
rec["mode"] = ["M0", "M1", "007", "é"]
rec["n"] = [1, 2, 3, 4]
np.save("structured.npy", rec)
np.savez("arrays.npz", x=x, y=y)
np.savez_compressed("arrays_compressed.npz", x=x, y=y)
with open("truncated.npy", "wb") as f:
    f.write(open("matrix_f8.npy", "rb").read()[:-8])
np.save("complex.npy", x.astype(np.complex128))

# MATLAB v5 (scipy.io.savemat writes v5; CWRU-like names, a column vector and a row vector).
scipy.io.savemat("cwru_like.mat", {"X097_DE_time": x.reshape(-1, 1), "X097_FE_time": y.reshape(-1, 1),
                                   "X097RPM": np.array([[1796.0]]), "label": "normal"})
# MATLAB v7.3 files are HDF5 files with a 512-byte user block; h5py writes the same layout
# MATLAB does for a double matrix (stored transposed: MATLAB is column-major).
with h5py.File("v73_like.mat", "w", userblock_size=512) as f:
    d = f.create_dataset("X105_DE_time", data=x.reshape(1, -1))
    # MATLAB (and libmatio) write the class as a null-terminated fixed-length string.
    tid = h5py.h5t.C_S1.copy()
    tid.set_size(6)
    tid.set_strpad(h5py.h5t.STR_NULLTERM)
    attr = h5py.h5a.create(d.id, b"MATLAB_class", tid, h5py.h5s.create(h5py.h5s.SCALAR))
    attr.write(np.array(b"double", dtype="S6"), mtype=tid)  # same type: stored as is
with open("v73_like.mat", "r+b") as f:
    head = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2024 HDF5 schema 1.00 ."
    f.write(head.ljust(116, b" ") + b"\x00" * 8 + b"\x00\x02" + b"IM")

# HDF5: two channels and a documented sample-rate attribute.
with h5py.File("recording.h5", "w") as f:
    g = f.create_group("bearing1")
    a = g.create_dataset("acc", data=m)
    a.attrs["sample_rate"] = 25600.0
    g.create_dataset("temp", data=y[:10])
    f.create_dataset("text", data=np.array([b"a", b"b"]))

# WAV: int16 stereo at 8 kHz and float32 mono at 12 kHz.
scipy.io.wavfile.write("stereo_i16.wav", 8000, (m * 10000).astype(np.int16))
scipy.io.wavfile.write("mono_f32.wav", 12000, x.astype(np.float32))
with open("truncated.wav", "wb") as f:
    f.write(open("stereo_i16.wav", "rb").read()[:30])
open("not_a_mat.mat", "wb").write(b"this is not a MAT-file\n")
