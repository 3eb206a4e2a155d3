#!/usr/bin/python3
"""corrupt_layout.h5: found by fuzz_hdf5 (a LeakSanitizer report inside libhdf5 1.10.8's H5Dopen).
It is fuzz/corpus/hdf5/chunked.h5 (written by h5py, fuzz/corpus/make_binary_seeds.py) with byte 945,
inside the dataset's layout message, changed from 0x02 to 0x5B. Run from this folder."""
from pathlib import Path

seed = bytearray((Path(__file__).resolve().parents[3] / "fuzz/corpus/hdf5/chunked.h5").read_bytes())
assert seed[945] == 0x02, "the seed changed; regenerate the finding with scripts/fuzz 60 hdf5"
seed[945] = 0x5B
Path("corrupt_layout.h5").write_bytes(bytes(seed))
