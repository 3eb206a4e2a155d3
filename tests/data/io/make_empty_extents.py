# Writes datasets that hold no element but declare a huge extent in one dimension, the shape of the
# fuzz_hdf5 timeout (its dataset '/bearing1/acc' is 562,949,953,421,344 x 0, and phm's transpose
# looped over the declared rows). Run with /usr/bin/python3 (h5py).
#   empty_rows.h5:    /tall 10^8 x 0 float64 (no channel; before the fix 10^8 empty iterations and,
#                     being the longest, it displaced the recording) and /x, 64 float64 samples
#   empty_columns.h5: /wide 0 x 10^12 float64: 10^12 empty columns (~256 bytes each) must be refused
#                     before any is made
import h5py
import numpy as np

with h5py.File("empty_rows.h5", "w") as f:
    f.create_dataset("tall", shape=(10**8, 0), dtype="f8")
    f.create_dataset("x", data=np.arange(64.0))
with h5py.File("empty_columns.h5", "w") as f:
    f.create_dataset("wide", shape=(0, 10**12), dtype="f8")
