# Writes sparse_chunks.h5: a chunked float64 dataset declaring 5,000,000 samples (40 MB) of which
# only the first chunk of 100 is written, so the file is a few kB. libhdf5 reads the unwritten
# chunks as the fill value; phm refuses a dataset whose declared bytes the file does not store
# (the shape of the fuzz_hdf5 timeout: tests/io/hdf5_corrupt_test.cpp). Run with /usr/bin/python3 (h5py).
import h5py
import numpy as np

with h5py.File("sparse_chunks.h5", "w") as f:
    d = f.create_dataset("x", shape=(5000000,), dtype="f8", chunks=(100,))
    d[:100] = np.arange(100.0)
