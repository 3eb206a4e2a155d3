#!/usr/bin/python3
"""heap_lookalike.h5 (tests/io/hdf5_attribute_test.cpp): a valid file whose dataset's values contain
the bytes of a local heap header ("HEAP", version 0, three reserved bytes) followed by a data segment
size of 2^60. phm used to scan the whole file for that signature and refused the file; only the heaps
named by the groups' symbol table messages are checked now. Written by h5py; run from this folder."""
import struct

import h5py
import numpy as np

raw = b"HEAP\0\0\0\0" + struct.pack("<Q", 1 << 60)
values = np.frombuffer(raw * 4, dtype="<f8")  # 8 doubles whose bytes are the lookalike header, twice
with h5py.File("heap_lookalike.h5", "w") as f:
    f.create_dataset("x", data=values)
    f["x"].attrs["sample_rate"] = 50.0
