#!/usr/bin/python3
"""heap_free_list.h5 (tests/io/hdf5_corrupt_test.cpp): a valid file whose root group's local heap has a
free list of three blocks, not in offset order (80 -> 32 -> 128), left by deleting two of five links.
phm walks that list before libhdf5 does (a list returning to an earlier block is refused); this file
must still read. Written by h5py with the earliest file format (symbol-table groups); run from this
folder. heap_free_cycle.h5 beside it is the fuzz_hdf5 reproducer of 2026-12-17, byte for byte: its heap's
only free block (offset 16 of an 88-byte segment) names itself as the next."""
import struct

import h5py
import numpy as np

names = ["alpha_long_name_1", "bravo_long_name_2", "charlie_long_name_3", "delta_long_name_4", "echo_long_name_5"]
with h5py.File("heap_free_list.h5", "w", libver="earliest") as f:
    for k, name in enumerate(names):
        f.create_dataset(name, data=np.arange(8.0) + 10 * k)
    del f["bravo_long_name_2"]
    del f["delta_long_name_4"]

raw = open("heap_free_list.h5", "rb").read()
at = raw.find(b"HEAP")
size, head, data = struct.unpack_from("<QQQ", raw, at + 8)
chain = []
while head != 1:
    chain.append(head)
    head = struct.unpack_from("<Q", raw, data + head)[0]
assert len(chain) >= 2 and chain != sorted(chain), chain
