"""Reading the tables of a sweep dataset (`freeplay sweep --out DIR`) as pyarrow Tables."""

import os
from typing import Union

from . import _native

PathLike = Union[str, "os.PathLike[str]"]


def read(dir: PathLike, table: str = "map"):
    """The table ``table`` of the dataset directory ``dir`` as a ``pyarrow.Table``.

    ``table`` is "map" (one row per grid point: velocity in m/s, a0_ratio, class, ...),
    "bifurcation" (the section points of the bifurcation diagram), "branches" (the
    continued LCO branches) or "boundaries" (the continued stability boundaries, one
    curve per part file). The rows of every part file ``DIR/<table>/part-NNNNN.parquet``
    in part order, as the CLI reads them; the schema's metadata is the first part's.
    Convert with ``pl.from_arrow(t)`` (polars) or ``t.to_pandas()``.

    Raises InputError when ``dir`` has no such table.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    files = _native.part_files(os.fspath(dir), table)
    parts = [pq.read_table(f) for f in files]
    first = parts[0].schema
    return pa.concat_tables([p.replace_schema_metadata(first.metadata) for p in parts])
