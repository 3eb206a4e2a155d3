#!/usr/bin/python3
"""corrupt_heap.h5: the shape of a fuzz_hdf5 finding (libhdf5 1.10.8 asked malloc for 9.5e17 bytes in
H5HL_protect while phm listed the file's links: a group's local heap declaring that data segment size).
It is fuzz/corpus/hdf5/recording.h5 (written by h5py, fuzz/corpus/make_binary_seeds.py) with the data
segment size of its local heap (8 bytes after "HEAP" + version + 3 reserved bytes) set to 2^60.
Run from this folder."""
import struct
from pathlib import Path

seed = bytearray((Path(__file__).resolve().parents[3] / "fuzz/corpus/hdf5/recording.h5").read_bytes())
at = seed.find(b"HEAP\0\0\0\0")
assert at > 0 and struct.unpack_from("<Q", seed, at + 8)[0] == 88, "the seed changed"
struct.pack_into("<Q", seed, at + 8, 1 << 60)
Path("corrupt_heap.h5").write_bytes(bytes(seed))
