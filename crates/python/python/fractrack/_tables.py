"""Tables as dicts of columns (numpy arrays, or lists of str for text)."""

from __future__ import annotations

from typing import Any, Dict, Iterable, Mapping, Tuple


class Table(dict):  # type: ignore[type-arg]
    """A table: column name → numpy array (float64 with NaN for "none", uint64 for run
    numbers, seeds and counts) or list of str, all of one length, in file order.

    ``to_pandas()`` / ``to_polars()`` give a DataFrame when those packages are installed.
    """

    def __init__(self, columns: Iterable[Tuple[str, Any]] = ()) -> None:
        super().__init__(columns)

    def __len__(self) -> int:  # number of columns, as a dict
        return super().__len__()

    @property
    def rows(self) -> int:
        """Number of rows."""
        for v in self.values():
            return len(v)
        return 0

    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame`` (needs pandas)."""
        return to_pandas(self)

    def to_polars(self) -> Any:
        """The table as a ``polars.DataFrame`` (needs polars)."""
        return to_polars(self)


def to_pandas(columns: Mapping[str, Any]) -> Any:
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_pandas() needs pandas: pip install 'fractrack[pandas]'") from e
    return pd.DataFrame(dict(columns))


def to_polars(columns: Mapping[str, Any]) -> Any:
    try:
        import polars as pl
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_polars() needs polars: pip install 'fractrack[polars]'") from e
    return pl.DataFrame(dict(columns))


def equal(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    """Whether two tables hold the same columns and values exactly (NaN equal to NaN)."""
    import numpy as np

    if list(a) != list(b):
        return False
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, list) or isinstance(y, list):
            if list(x) != list(y):
                return False
        elif x.dtype != y.dtype or not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
            return False
    return True


Columns = Dict[str, Any]
