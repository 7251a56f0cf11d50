"""LLVM-level helpers of the compiled kernel: addresses as pointers, calls through them."""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.extending import intrinsic


@intrinsic
def as_f64_ptr(typingctx, address):
    """Reinterpret an integer address as a ``double*`` (LLVM inttoptr)."""
    sig = types.CPointer(types.float64)(types.int64)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(signature.return_type))

    return sig, codegen


RUN_TABLE_SYMBOL = "seatmj_run_table"
"""The run table's symbol: :mod:`seatmj.kernel.abi` registers the table's address under
it (``llvmlite.binding.add_symbol``), so compiled code finds the table of the process it
runs in, and the callback can be cached (no address compiled in)."""


@intrinsic
def run_table(typingctx):
    """The run table's ``int64_t*`` (an external global, resolved when the code is linked)."""
    sig = types.CPointer(types.int64)()

    def codegen(context, builder, signature, args):
        module = builder.module
        table = module.globals.get(RUN_TABLE_SYMBOL)
        if table is None:
            table = ir.GlobalVariable(module, ir.IntType(64), name=RUN_TABLE_SYMBOL)
            table.linkage = "external"
        return builder.bitcast(table, ir.IntType(64).as_pointer())

    return sig, codegen


@intrinsic
def pointer_value(typingctx, pointer):
    """The address a ``void*`` holds, as an integer (LLVM ptrtoint)."""
    sig = types.int64(types.voidptr)

    def codegen(context, builder, signature, args):
        return builder.ptrtoint(args[0], ir.IntType(64))

    return sig, codegen


@intrinsic
def call_law(typingctx, address, t, stroke, rate, rel_vel, abs_vel, floor_vel, floor_accel, p):
    """Call the law whose C callback is at ``address`` (``seatmj.laws.base.LAW_SIGNATURE``)."""
    f64 = types.float64
    sig = f64(types.int64, f64, f64, f64, f64, f64, f64, f64, types.CPointer(f64))

    def codegen(context, builder, signature, args):
        double = ir.DoubleType()
        fnty = ir.FunctionType(double, [double] * 7 + [double.as_pointer()])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        return builder.call(fn, args[1:])

    return sig, codegen


@intrinsic
def call_observer(typingctx, address, dt, resisting, lagged, floor_accel, p):
    """Call a law's observer at ``address`` (``seatmj.laws.base.OBSERVER_SIGNATURE``)."""
    f64 = types.float64
    sig = f64(types.int64, f64, f64, f64, f64, types.CPointer(f64))

    def codegen(context, builder, signature, args):
        double = ir.DoubleType()
        fnty = ir.FunctionType(double, [double] * 4 + [double.as_pointer()])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        return builder.call(fn, args[1:])

    return sig, codegen
