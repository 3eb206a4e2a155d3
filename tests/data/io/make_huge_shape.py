# Writes huge_shape.h5: a chunked dataset declaring 10^6 x 10^6 float64 (8 TB) of which no chunk is
# written, so the file is a few kB. libhdf5 reads unwritten chunks as the fill value, so only phm's
# memory check before the allocation stands between this file and an 8 TB request
# (tests/io/memory_reader_test.cpp). Run with /usr/bin/python3 (h5py).
import h5py

with h5py.File("huge_shape.h5", "w") as f:
    f.create_dataset("x", shape=(1000000, 1000000), dtype="f8", chunks=(1, 1000))
