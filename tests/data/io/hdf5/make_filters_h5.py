#!/usr/bin/python3
"""filters.h5 (tests/io/hdf5_attribute_test.cpp): valid chunked datasets through the filter pipelines
phm inflates itself before libhdf5 reads them (deflate alone; shuffle + deflate + fletcher32; a 2-D
dataset whose edge chunks are partly outside it), written by h5py. Run from this folder."""
import h5py
import numpy as np

with h5py.File("filters.h5", "w") as f:
    f.create_dataset("gzip", data=np.arange(1000, dtype="<f8"), chunks=(128,), compression="gzip")
    f.create_dataset("all", data=np.arange(1000, dtype="<i4") * 3, chunks=(100,), compression="gzip",
                     shuffle=True, fletcher32=True)
    f.create_dataset("edges", data=np.arange(1000, dtype="<f4").reshape(500, 2), chunks=(64, 1),
                     compression="gzip", compression_opts=9)
