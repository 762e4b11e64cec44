"""Normalisation of array arguments, with errors that name the argument."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from servoqp.exceptions import SensorConfigError, StateError

_FLOAT64 = np.dtype(np.float64)

FloatArray = NDArray[np.float64]
"""A float64 array (what servoqp returns)."""

VectorLike = ArrayLike
"""Anything ``numpy.asarray`` turns into a vector (what servoqp accepts)."""


def contiguous(array: NDArray[Any]) -> FloatArray:
    """``array`` as a compiled loop takes it: float64, C-contiguous, writeable (copied if not).

    (Checked, not converted, where it already is: the arrays a step makes are.)
    """
    flags = array.flags
    if array.dtype is _FLOAT64 and flags.c_contiguous and flags.writeable:
        return array
    return np.array(array, dtype=np.float64, order="C")


def all_finite(vector: NDArray[np.float64]) -> bool:
    """Whether every entry of a float vector is finite.

    A finite sum means every entry is finite (an overflowing sum of finite entries only sends
    the caller to its slower, exact check). Summed in Python below 32 entries: a numpy reduction
    costs more than the whole sum on such sizes.
    """
    if len(vector) < 32:
        return math.isfinite(sum(vector.tolist()))
    return math.isfinite(np.add.reduce(vector))


def as_vector(
    value: Any, size: int, name: str, *, error: type[Exception] = StateError
) -> FloatArray:
    """Return ``value`` as a finite float vector of length ``size``.

    Args:
        value: Anything ``numpy.asarray`` accepts.
        size: Required length.
        name: Name of the argument, used in the error message (e.g. ``"q"``).
        error: Exception class to raise.

    Raises:
        StateError: (or ``error``) if the shape is wrong or a value is NaN or infinite.
    """
    if (
        type(value) is np.ndarray
        and value.dtype is _FLOAT64
        and value.shape == (size,)
        and all_finite(value)
    ):
        return value
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise error(f"{name} must be a vector of {size} numbers, got {value!r}.") from exc
    if array.shape != (size,):
        raise error(f"{name} must be a vector of length {size}, got shape {array.shape}.")
    if not np.all(np.isfinite(array)):
        bad = [int(i) for i in np.flatnonzero(~np.isfinite(array))]
        raise error(f"{name} holds NaN or infinite values at index {bad}: {array.tolist()}.")
    return array


def as_points(value: Any, dim: int, name: str) -> FloatArray:
    """Return ``value`` as a finite ``(n, dim)`` float array (``n >= 1``).

    Raises:
        SensorConfigError: if the shape is wrong or a value is not finite.
    """
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise SensorConfigError(
            f"{name} must be an array of {dim}-D points, got {value!r}."
        ) from exc
    if array.ndim != 2 or array.shape[1] != dim or array.shape[0] < 1:
        raise SensorConfigError(
            f"{name} must have shape (n, {dim}) with n >= 1, got shape {array.shape}."
        )
    if not np.all(np.isfinite(array)):
        raise SensorConfigError(f"{name} holds NaN or infinite values.")
    return array


def positive(value: float, name: str, unit: str) -> float:
    """Return ``value`` as a float, raising if it is not finite and strictly positive."""
    number = float(value)
    if not math.isfinite(number) or number <= 0.0:
        raise SensorConfigError(f"{name} must be a positive number ({unit}), got {value!r}.")
    return number


def non_negative(value: float, name: str, unit: str) -> float:
    """Return ``value`` as a float, raising if it is not finite and >= 0."""
    number = float(value)
    if not math.isfinite(number) or number < 0.0:
        raise SensorConfigError(f"{name} must be a number >= 0 ({unit}), got {value!r}.")
    return number


def index_or_slice(indices: Any) -> slice | NDArray[np.intp]:
    """A slice for contiguous increasing indices (much cheaper to apply than an index array)."""
    array = np.asarray(indices, dtype=np.intp)
    if len(array) and np.array_equal(array, np.arange(array[0], array[0] + len(array))):
        return slice(int(array[0]), int(array[0]) + len(array))
    return array


def read_only(array: NDArray[Any]) -> NDArray[Any]:
    """``array``, made read-only (for constants shared between calls)."""
    array.flags.writeable = False
    return array
