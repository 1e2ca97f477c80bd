"""A NumPy ``Generator`` in compiled code, without numba's cost per call.

numba accepts a ``numpy.random.Generator`` as a kernel argument and draws from it
with NumPy's own algorithms on the generator's own state (the same numbers, and the
Python object sees them drawn). But it unboxes the argument on every call through
``ctypes`` (three ``ctypes.cast``): about 18 us a call here, as much as the scripted
human's whole compiled step. :func:`generator_pointers` takes those pointers once
(per episode), and :func:`generator_from` rebuilds the generator inside a kernel from
them for nothing. The caller keeps the Python generator alive while they are in use
(the pointers are its bit generator's state and functions).

With ``NUMBA_DISABLE_JIT=1`` there is no compiled code to pass pointers to: the
callers pass the generator itself (:data:`POINTERS`).
"""

from __future__ import annotations

import ctypes

import numba
import numpy as np
from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

POINTERS = not numba.config.DISABLE_JIT  # False: pass the Generator itself


def generator_pointers(rng: np.random.Generator) -> np.ndarray:
    """The pointers of ``rng``'s bit generator, in the order of numba's model:
    state address, state, next_uint64, next_uint32, next_double, bit generator."""
    c = rng.bit_generator.ctypes
    address = ctypes.c_void_p

    def pointer(f):
        return ctypes.cast(f, address).value

    return np.array(
        [
            c.state_address,
            c.state.value,
            pointer(c.next_uint64),
            pointer(c.next_uint32),
            pointer(c.next_double),
            c.bit_generator.value,
        ],
        dtype=np.uint64,
    )


@intrinsic
def generator_from(typingctx, pointers):
    """The Generator of :func:`generator_pointers`' array, as numba's own value (no
    Python object behind it, and no reference to count)."""
    if not (isinstance(pointers, types.Array) and pointers.dtype == types.uint64):
        return None
    generator = types.NumPyRandomGeneratorType("generator")
    bit_generator = types.NumPyRandomBitGeneratorType("bit_generator")

    def codegen(context, builder, signature, args):
        array = context.make_array(signature.args[0])(context, builder, args[0])

        def entry(i):
            return builder.load(cgutils.gep(builder, array.data, i))

        bits = cgutils.create_struct_proxy(bit_generator)(context, builder)
        bits.parent = cgutils.get_null_value(context.get_value_type(types.pyobject))
        for i, name in enumerate(
            (
                "state_address",
                "state",
                "fnptr_next_uint64",
                "fnptr_next_uint32",
                "fnptr_next_double",
                "bit_generator",
            )
        ):
            setattr(bits, name, entry(i))
        out = cgutils.create_struct_proxy(generator)(context, builder)
        out.bit_generator = bits._getvalue()
        meminfo = context.get_value_type(types.MemInfoPointer(types.voidptr))
        out.meminfo = ir.Constant(meminfo, None)  # no reference to count
        out.parent = cgutils.get_null_value(context.get_value_type(types.pyobject))
        return out._getvalue()

    return generator(pointers), codegen
