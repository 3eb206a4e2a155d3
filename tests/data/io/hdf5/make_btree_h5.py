#!/usr/bin/python3
"""Version 1 B-tree fixtures (tests/io/hdf5_corrupt_test.cpp), written by h5py with the earliest file format
(symbol-table groups) and K = 1 (2 children per B-tree node, 2 links per symbol table node), so that 12
links make a B-tree of two levels in a 7 kB file; then damaged one field at a time. Run from this folder.

  group_btree.h5      valid: 12 datasets d00..d11 of two values each (k and k + 0.5 at /dk)
  btree_self.h5       the root node (level 1) lists itself as its second child: libhdf5 1.10.8 recursed
                      until the stack overflowed (phm features: SIGSEGV, exit 139)
  btree_level.h5      the root node's level set to 5 (its children have level 0)
  btree_entries.h5    the root node lists 3 children (2K = 2)
  snod_symbols.h5     the first symbol table node holds 3 links (2K = 2)
  snod_name.h5        the first link's name offset is 10^6, past the 176-byte local heap
  snod_version.h5     the first symbol table node's version set to 7: libhdf5 refuses the node, H5Lvisit
                      fails after the links before it (main's phm then listed those silently)
  selfref.h5          valid: /bearing1/self is a hard link to /bearing1 (a cycle HDF5 allows; libhdf5
                      visits the group once because its header counts 2 links)
  selfref_count1.h5   the same with the header's link count set to 1: libhdf5 recursed without end
  chunk_btree.h5      valid: /x = 0..399 in 200 chunks of 2, whose B-tree (type 1) has two levels
  chunk_btree_self.h5 its root lists itself as its second child (main's phm: SIGSEGV in libhdf5)
"""
import ctypes
import struct

import h5py
import numpy as np

O = L = 8  # h5py's sizes of offsets and lengths


def btree_file(name):
    fcpl = h5py.h5p.create(h5py.h5p.FILE_CREATE)
    # h5py has no set_sym_k; its libhdf5 is the system's, so the C function works on its property list
    assert ctypes.CDLL("libhdf5_serial.so.103").H5Pset_sym_k(ctypes.c_int64(fcpl.id), 1, 1) >= 0
    fapl = h5py.h5p.create(h5py.h5p.FILE_ACCESS)
    fapl.set_libver_bounds(h5py.h5f.LIBVER_EARLIEST, h5py.h5f.LIBVER_LATEST)
    with h5py.File(h5py.h5f.create(name.encode(), h5py.h5f.ACC_TRUNC, fcpl=fcpl, fapl=fapl)) as f:
        for k in range(12):
            f.create_dataset("d%02d" % k, data=np.array([float(k), k + 0.5]))


def root_tree(raw):  # the root group's B-tree: the first "TREE" (written first, right after the root header)
    at = raw.find(b"TREE")
    assert raw[at + 5] >= 1, "want a root node above the leaves"
    return at


def patched(src, dst, edit):
    raw = bytearray(open(src, "rb").read())
    edit(raw)
    open(dst, "wb").write(raw)


btree_file("group_btree.h5")
raw = open("group_btree.h5", "rb").read()
tree = root_tree(raw)
first_child = tree + 8 + 2 * O + L  # key 0, then child 0
snod = raw.find(b"SNOD")
patched("group_btree.h5", "btree_self.h5", lambda b: struct.pack_into("<Q", b, first_child + O + L, tree))
patched("group_btree.h5", "btree_level.h5", lambda b: b.__setitem__(tree + 5, 5))
patched("group_btree.h5", "btree_entries.h5", lambda b: struct.pack_into("<H", b, tree + 6, 3))
patched("group_btree.h5", "snod_symbols.h5", lambda b: struct.pack_into("<H", b, snod + 6, 3))
patched("group_btree.h5", "snod_name.h5", lambda b: struct.pack_into("<Q", b, snod + 8, 10**6))
patched("group_btree.h5", "snod_version.h5", lambda b: b.__setitem__(snod + 4, 7))

with h5py.File("selfref.h5", "w", libver="earliest") as f:
    g = f.create_group("bearing1")
    g.create_dataset("x", data=np.arange(4.0))
    g["self"] = g
    header = h5py.h5o.get_info(g.id).addr
raw = open("selfref.h5", "rb").read()
assert raw[header] == 1 and struct.unpack_from("<I", raw, header + 4)[0] == 2
patched("selfref.h5", "selfref_count1.h5", lambda b: struct.pack_into("<I", b, header + 4, 1))

with h5py.File("chunk_btree.h5", "w", libver="earliest") as f:
    f.create_dataset("x", data=np.arange(400.0), chunks=(2,))
raw = open("chunk_btree.h5", "rb").read()
tree = raw.find(b"TREE\x01")  # the chunk index (node type 1)
assert raw[tree + 5] == 1 and struct.unpack_from("<H", raw, tree + 6)[0] >= 2
key = 8 + 8 * 2  # chunk size, filter mask, one offset per layout dimension (rank 1 + the element)
patched("chunk_btree.h5", "chunk_btree_self.h5", lambda b: struct.pack_into("<Q", b, tree + 8 + 2 * O + key + O + key, tree))
