"""Structures of arrays copied and reset in one go: one buffer, every array a view of it.

A batch's runs take their data this way (:class:`adaptarm.inputs.Memo`); the
structures are :mod:`adaptarm.structures`'.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


def arrays(structure, prefix: str = ""):
    """Every array in a structure (named tuples, nested), as ``(dotted name, array)``."""
    for name, value in zip(structure._fields, structure, strict=True):
        if isinstance(value, np.ndarray):
            yield prefix + name, value
        elif hasattr(value, "_fields"):
            yield from arrays(value, f"{prefix}{name}.")


#: Byte alignment of each array in a :class:`Packed` buffer (a cache line).
PACK_ALIGN = 64


class Packed(NamedTuple):
    """Structures of arrays (named tuples, nested) whose arrays are views of one buffer.

    Copied or reset in one go (:func:`clone`, :func:`reset`): a batch's runs take their
    data this way (:class:`adaptarm.inputs.Memo`). Each array keeps its type (a record
    array stays one), dtype, shape and alignment, so the compiled loop sees the types
    that fresh arrays have.
    """

    parts: tuple            #: the structures
    buffer: np.ndarray      #: (bytes,) uint8, every array's memory
    offsets: tuple          #: each array's byte offset in ``buffer``, in :func:`arrays` order


def pack(parts: tuple) -> Packed:
    """A copy of ``parts`` (structures of arrays) as a :class:`Packed`."""
    leaves = [a for part in parts for _, a in arrays(part)]
    offsets, size = [], 0
    for a in leaves:
        size = -(-size // PACK_ALIGN) * PACK_ALIGN
        offsets.append(size)
        size += a.nbytes
    buffer = _aligned(size)
    for a, off in zip(leaves, offsets, strict=True):
        buffer[off:off + a.nbytes] = np.frombuffer(a.tobytes(), np.uint8)
    return _views(parts, buffer, tuple(offsets))


def clone(packed: Packed) -> Packed:
    """A copy of a :class:`Packed`, in a buffer of its own."""
    buffer = _aligned(packed.buffer.size)
    np.copyto(buffer, packed.buffer)
    return _views(packed.parts, buffer, packed.offsets)


def reset(packed: Packed, template: Packed) -> Packed:
    """``packed`` made equal to ``template`` (a :func:`clone` of it) in place; returns it."""
    np.copyto(packed.buffer, template.buffer)
    return packed


def _aligned(size: int) -> np.ndarray:
    """Zeros, ``size`` bytes, from an address that is a multiple of :data:`PACK_ALIGN`."""
    raw = np.zeros(size + PACK_ALIGN, np.uint8)
    start = -raw.__array_interface__["data"][0] % PACK_ALIGN
    return raw[start:start + size]


def _views(parts, buffer, offsets) -> Packed:
    at = iter(offsets)

    def rebuild(structure):
        return type(structure)(*(
            np.ndarray.__new__(type(v), v.shape, v.dtype, buffer, next(at))
            if isinstance(v, np.ndarray) else rebuild(v) if hasattr(v, "_fields") else v
            for v in structure))

    return Packed(tuple(rebuild(p) for p in parts), buffer, offsets)
