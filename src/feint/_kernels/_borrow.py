"""Borrowed arrays: numba counts references on every array it passes or assigns, an atomic
add and subtract each time, and a kernel that hands a tuple of arrays (a
:class:`~feint._kernels.problem.Problem`) to a helper once per candidate or move pays it for
every member. A *borrowed* copy holds the same arrays with no reference (a null meminfo), on
which numba's counting is a no-op the compiler removes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

from numba import types
from numba.extending import intrinsic


def _borrowed_typing(typingctx: Any, tup: Any) -> Any:
    if not isinstance(tup, types.BaseTuple):
        return None
    members: Any = tup  # its member types
    arrays = [i for i, ty in enumerate(members) if isinstance(ty, types.Array)]

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        out = args[0]
        for i in arrays:
            ary = context.make_array(members[i])(context, builder, builder.extract_value(out, i))
            ary.meminfo = ary.meminfo.type(None)  # the null pointer
            out = builder.insert_value(out, ary._getvalue(), i)
        return out

    return tup(tup), codegen


def _keep_alive_typing(typingctx: Any, obj: Any) -> Any:
    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        return context.get_dummy_value()

    return types.none(obj), codegen


_T = TypeVar("_T")

#: ``borrowed(tup)``: ``tup`` (a tuple) with each of its arrays replaced by the same array
#: holding no reference (a null meminfo), for code that would otherwise count references on
#: every use. Valid only while the arrays it borrows from live: a kernel borrows from its
#: arguments (which its caller holds) and from buffers it keeps to the end with
#: :func:`keep_alive`.
borrowed = cast(Callable[[_T], _T], intrinsic(_borrowed_typing))
#: ``keep_alive(obj)``: a use of ``obj`` that does nothing: numba releases a value after its
#: last use, and the arrays of a :func:`borrowed` copy must outlive the copy.
keep_alive = cast(Callable[[object], None], intrinsic(_keep_alive_typing))
