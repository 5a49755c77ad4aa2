"""Importing hyperarm gives the process the command line's allocator thresholds
(hyperarm/config/process.hpp): a 48 MiB block, above glibc's largest dynamic mmap threshold
(32 MiB), is served from the heap instead of being mapped."""
import ctypes
import platform

import pytest

import hyperarm  # noqa: F401  (the import is what is tested)


class MallInfo2(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks",
                                                "fsmblks", "uordblks", "fordblks", "keepcost")]


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="the thresholds are glibc's")
def test_a_large_block_comes_from_the_heap_after_import():
    libc = ctypes.CDLL(None)
    if not hasattr(libc, "mallinfo2"):
        pytest.skip("glibc without mallinfo2")
    libc.mallinfo2.restype = MallInfo2
    libc.malloc.restype = ctypes.c_void_p
    libc.free.argtypes = [ctypes.c_void_p]
    before = libc.mallinfo2().hblks
    block = libc.malloc(48 << 20)
    assert block
    mapped = libc.mallinfo2().hblks - before
    libc.free(block)
    assert mapped == 0
