#!/usr/bin/python3
"""filters.h5 (tests/io/hdf5_attribute_test.cpp): valid chunked datasets through the filter pipelines
phm undoes itself before libhdf5 reads them (deflate alone; shuffle + deflate + fletcher32; a 2-D
dataset whose edge chunks are partly outside it; fletcher32 alone; shuffle alone), written by h5py.

fletcher_short.h5 (tests/io/hdf5_corrupt_test.cpp): a dataset of fletcher32 alone (1000 doubles in
chunks of 128: 1024 bytes + the 4-byte checksum stored per chunk) whose first chunk key in the chunk
B-tree says 1020 bytes, so 1016 once the checksum is removed: libhdf5 1.10.8 would copy a whole
chunk out of that buffer (fuzz_hdf5, session 9: a heap-buffer-overflow in H5D__select_read). Run
from this folder."""
import struct

import h5py
import numpy as np

with h5py.File("filters.h5", "w") as f:
    f.create_dataset("gzip", data=np.arange(1000, dtype="<f8"), chunks=(128,), compression="gzip")
    f.create_dataset("all", data=np.arange(1000, dtype="<i4") * 3, chunks=(100,), compression="gzip",
                     shuffle=True, fletcher32=True)
    f.create_dataset("edges", data=np.arange(1000, dtype="<f4").reshape(500, 2), chunks=(64, 1),
                     compression="gzip", compression_opts=9)
    f.create_dataset("fletcher", data=np.arange(1000, dtype="<f8") / 4, chunks=(128,), fletcher32=True)
    f.create_dataset("shuffle", data=np.arange(1000, dtype="<i2"), chunks=(100,), shuffle=True)

with h5py.File("fletcher_short.h5", "w") as f:
    f.create_dataset("x", data=np.arange(1000, dtype="<f8"), chunks=(128,), fletcher32=True)
raw = bytearray(open("fletcher_short.h5", "rb").read())
tree = raw.find(b"TREE\x01")  # the chunk B-tree (type 1); its first key: size (4), mask (4), offsets
assert tree > 0 and struct.unpack_from("<I", raw, tree + 24)[0] == 1028, "h5py changed its layout"
struct.pack_into("<I", raw, tree + 24, 1020)
open("fletcher_short.h5", "wb").write(raw)
