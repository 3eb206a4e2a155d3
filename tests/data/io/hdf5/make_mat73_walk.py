#!/usr/bin/python3
"""MATLAB v7.3 fixtures for the HDF5 walk that now runs before libmatio opens a v7.3 file
(tests/io/hdf5_corrupt_test.cpp). Written by h5py in MATLAB's layout (a 512-byte user block holding
the MAT-file header, doubles stored transposed, the MATLAB_class attribute); run from this folder.

  mat73_chunked.mat     valid: X105_DE_time, 1 x 400 doubles 0..399 in 200 chunks of 2 (a chunk
                        B-tree of two levels)
  mat73_chunk_loop.mat  the chunk B-tree's root lists itself as its second child: libmatio opened
                        the dataset through libhdf5, which recursed until the stack overflowed
                        (main's phm: SIGSEGV)
  mat73_heap_loop.mat   the root group's local heap's free block names itself as the next: libhdf5
                        allocated without end while libmatio listed the file (main's phm: no end)
"""
import struct

import h5py
import numpy as np


def mat73(name, data, chunks):
    with h5py.File(name, "w", userblock_size=512, libver="earliest") as f:
        d = f.create_dataset("X105_DE_time", data=data, chunks=chunks)
        tid = h5py.h5t.C_S1.copy()
        tid.set_size(6)
        tid.set_strpad(h5py.h5t.STR_NULLTERM)
        attr = h5py.h5a.create(d.id, b"MATLAB_class", tid, h5py.h5s.create(h5py.h5s.SCALAR))
        attr.write(np.array(b"double", dtype="S6"), mtype=tid)
    with open(name, "r+b") as f:
        head = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2024 HDF5 schema 1.00 ."
        f.write(head.ljust(116, b" ") + b"\x00" * 8 + b"\x00\x02" + b"IM")


def patched(src, dst, edit):
    raw = bytearray(open(src, "rb").read())
    edit(raw)
    open(dst, "wb").write(raw)


mat73("mat73_chunked.mat", np.arange(400.0).reshape(1, -1), (1, 2))
raw = open("mat73_chunked.mat", "rb").read()
base = 512  # HDF5 addresses count from the superblock, after the user block
tree = raw.find(b"TREE\x01")
assert raw[tree + 5] == 1 and struct.unpack_from("<H", raw, tree + 6)[0] >= 2
key = 8 + 8 * 3  # chunk size, filter mask, one offset per layout dimension (rank 2 + the element)
patched("mat73_chunked.mat", "mat73_chunk_loop.mat",
        lambda b: struct.pack_into("<Q", b, tree + 8 + 2 * 8 + key + 8 + key, tree - base))
heap = raw.find(b"HEAP")
size, head, data = struct.unpack_from("<QQQ", raw, heap + 8)
assert head != 1
patched("mat73_chunked.mat", "mat73_heap_loop.mat",
        lambda b: struct.pack_into("<Q", b, base + data + head, head))
