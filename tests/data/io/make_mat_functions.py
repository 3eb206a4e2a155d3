#!/usr/bin/python3
"""MATLAB v5 function handles (tests/io/mat_sizes_test.cpp). Run from this folder.

mat_function_leak.mat: a fuzz_mat finding byte for byte (session 9, seed 42, after 7,304,381
executions; not written by this script): a 1 x 1 function handle (class 16) with nothing after its
name, between two other arrays. libmatio 1.5.23 reads a handle's functions with Mat_VarReadNextInfo
from where its name ends, here the next variable, and when a read fails frees its list but not the
arrays already read: LeakSanitizer reported two leaked matvar_t (322 bytes).

mat_function_handle.mat: the shape MATLAB writes, a 1 x 1 handle `fh` whose one function (here a
1 x 1 double, MATLAB stores a struct) lies in the handle's body, then a double `x` of 8 values: phm
reads `x`.
"""
import struct


def tag(kind, payload):
    return struct.pack("<II", kind, len(payload)) + payload + b"\0" * (-len(payload) % 8)


def array(cls, dims, name, data=b""):
    body = tag(6, struct.pack("<II", cls, 0)) + tag(5, struct.pack("<%di" % len(dims), *dims)) + tag(1, name)
    return tag(14, body + data)


header = b"MATLAB 5.0 MAT-file, written by make_mat_functions.py".ljust(116, b" ") + b"\0" * 8 + b"\x00\x01IM"
function = array(6, (1, 1), b"", tag(9, struct.pack("<d", 3.0)))
handle = array(16, (1, 1), b"fh", function)
x = array(6, (1, 8), b"x", tag(9, struct.pack("<8d", *range(1, 9))))
open("mat_function_handle.mat", "wb").write(header + handle + x)
