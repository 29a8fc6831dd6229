"""exp and sine-cosine written out in arithmetic, so that a loop over simulations calling them
compiles to SIMD instructions: numba's pip llvmlite has no vector math library (SVML), and a
call to libm's exp or sin keeps its loop scalar. Within 2 ulp of numpy's (tests/test_engines.py).
"""

from __future__ import annotations

import numpy as np
from numba import types
from numba.core.extending import intrinsic

from .interfaces import kernel_function

LOG2_E = 1.4426950408889634
LN2_HIGH, LN2_LOW = 6.93147180369123816490e-01, 1.90821492927058770002e-10  # ln 2, high bits exact
TWO_OVER_PI = 0.6366197723675814
# pi/2 as four parts of 33 bits (Cody-Waite, fdlibm's): k times each part is exact for |k| < 2^20
HALF_PI_1, HALF_PI_2 = 1.57079632673412561417e+00, 6.07710050630396597660e-11
HALF_PI_3, HALF_PI_4 = 2.02226624871116645580e-21, 8.47842766036889956997e-32


@intrinsic
def _bits_as_float(typingctx, bits):
    """The float64 whose IEEE bits are the int64 `bits` (a register move, no memory)."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], context.get_value_type(types.float64))

    return types.float64(types.int64), codegen


@intrinsic
def _float_bits(typingctx, value):
    """The IEEE bits of the float64 `value`, as an int64."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], context.get_value_type(types.int64))

    return types.int64(types.float64), codegen


SHIFTER = 6755399441055744.0  # 1.5 * 2^52: an integer k in (-2^51, 2^51) added to it is 2^51 + k in the low bits


@kernel_function
def _low_bits(k):  # pragma: no cover - compiled
    """2^51 + k in the low 52 bits of an int64, for an integer-valued float k (so k mod 2^n for n <= 51):
    AVX2 has no vector conversion of a double to a 64-bit integer, but adds and bit moves vectorise."""
    return _float_bits(k + SHIFTER) & 0xFFFFFFFFFFFFF


@kernel_function
def exp(x):  # pragma: no cover - compiled
    """e^x: x = k ln 2 + r with |r| <= ln 2 / 2, e^r by its Taylor series to r^13, 2^k from k's bits.
    Saturates at e^-708 and e^709 (no subnormals, no inf); NaN gives NaN."""
    clamped = min(max(x, -708.0), 709.0)
    k = np.floor(clamped * LOG2_E + 0.5)
    r = (clamped - k * LN2_HIGH) - k * LN2_LOW
    p = 1.0 / 6227020800.0
    p = p * r + 1.0 / 479001600.0
    p = p * r + 1.0 / 39916800.0
    p = p * r + 1.0 / 3628800.0
    p = p * r + 1.0 / 362880.0
    p = p * r + 1.0 / 40320.0
    p = p * r + 1.0 / 5040.0
    p = p * r + 1.0 / 720.0
    p = p * r + 1.0 / 120.0
    p = p * r + 1.0 / 24.0
    p = p * r + 1.0 / 6.0
    p = p * r + 0.5
    p = p * r + 1.0
    p = p * r + 1.0
    result = p * _bits_as_float(((_low_bits(k) + 1023) & 0x7FF) << 52)
    return result if x == x else x


@kernel_function
def sincos(x):  # pragma: no cover - compiled
    """(sin x, cos x) for |x| < 1e6: x = k pi/2 + r with |r| <= pi/4, each by its Taylor series
    (to r^17 and r^18), then the quadrant k mod 4 picks and signs them."""
    k = np.floor(x * TWO_OVER_PI + 0.5)
    r = (((x - k * HALF_PI_1) - k * HALF_PI_2) - k * HALF_PI_3) - k * HALF_PI_4
    r2 = r * r
    s = -1.0 / 355687428096000.0
    s = s * r2 + 1.0 / 1307674368000.0
    s = s * r2 - 1.0 / 6227020800.0
    s = s * r2 + 1.0 / 39916800.0
    s = s * r2 - 1.0 / 362880.0
    s = s * r2 + 1.0 / 5040.0
    s = s * r2 - 1.0 / 120.0
    s = s * r2 + 1.0 / 6.0
    sine = r - r * r2 * s  # r - r^3/3! + r^5/5! - ...
    c = 1.0 / 6402373705728000.0
    c = c * r2 - 1.0 / 20922789888000.0
    c = c * r2 + 1.0 / 87178291200.0
    c = c * r2 - 1.0 / 479001600.0
    c = c * r2 + 1.0 / 3628800.0
    c = c * r2 - 1.0 / 40320.0
    c = c * r2 + 1.0 / 720.0
    c = c * r2 - 1.0 / 24.0
    c = c * r2 + 0.5
    cosine = 1.0 - r2 * c  # 1 - r^2/2! + r^4/4! - ...
    quadrant = _low_bits(k) & 3
    swapped = (quadrant & 1) == 1
    s_out = cosine if swapped else sine
    c_out = sine if swapped else cosine
    s_out = -s_out if quadrant >= 2 else s_out
    c_out = -c_out if quadrant == 1 or quadrant == 2 else c_out
    return s_out, c_out
