"""``borrowed``: a reference-count-free view of an array inside compiled code (numba intrinsic).

numba increments and decrements (atomically) the reference count of every array a compiled function
passes down to another; on a hot path with a dozen arrays that is most of the time (the event loop's
and the smooth pieces' right-hand sides).  A kernel takes borrowed views of its arguments once, at
its top; its caller keeps the arrays alive for the whole call.  Imported only by the compiled kernels.
"""

from __future__ import annotations

from numba.core.extending import intrinsic
from numba.np.arrayobj import populate_array


@intrinsic
def borrowed(typingctx, arr):
    """A view of ``arr`` without its reference count (no meminfo).  The caller keeps ``arr`` alive."""

    def codegen(context, builder, sig, args):
        src = context.make_array(sig.args[0])(context, builder, args[0])
        out = context.make_array(sig.return_type)(context, builder)
        populate_array(out, data=src.data, shape=src.shape, strides=src.strides, itemsize=src.itemsize,
                       meminfo=None)
        return out._getvalue()

    return arr(arr), codegen
