#!/usr/bin/env python3
"""Compare two freeplay datasets as their users read them, with DuckDB and pyarrow.

    python3 scripts/compare-datasets.py OLD_DIR NEW_DIR

For every table present in OLD_DIR (map, bifurcation, branches): the rows (every column
but elapsed_s, compared as a multiset by DuckDB and in file order by pyarrow), the column
names and types, and the key-value metadata keys of the first part file. Exit 0 when all
agree, 1 otherwise. Needs `pip install duckdb pyarrow`.
"""
import glob
import os
import sys

import duckdb
import pyarrow.dataset as ds
import pyarrow.parquet as pq


def duck(directory, table):
    con = duckdb.connect()
    files = f"read_parquet('{directory}/{table}/part-*.parquet')"
    columns = con.execute(f"DESCRIBE SELECT * FROM {files}").fetchall()
    names = ", ".join(f'"{c[0]}"' for c in columns if c[0] != "elapsed_s")
    rows = con.execute(f"SELECT {names} FROM {files}").fetchall()
    return [(c[0], c[1]) for c in columns], sorted(map(repr, rows))


def metadata_keys(directory, table):
    first = sorted(glob.glob(f"{directory}/{table}/part-*.parquet"))[0]
    return set(pq.read_metadata(first).metadata or {})


def main(old, new):
    ok = True
    for table in ("map", "bifurcation", "branches"):
        if not os.path.isdir(f"{old}/{table}"):
            continue
        (types_a, rows_a), (types_b, rows_b) = duck(old, table), duck(new, table)
        a = ds.dataset(f"{old}/{table}", format="parquet").to_table()
        b = ds.dataset(f"{new}/{table}", format="parquet").to_table()
        keep = [c for c in a.column_names if c != "elapsed_s"]
        same_duck = types_a == types_b and rows_a == rows_b
        same_arrow = a.schema == b.schema and a.select(keep).equals(b.select(keep))
        same_keys = metadata_keys(old, table) == metadata_keys(new, table)
        ok &= same_duck and same_arrow and same_keys
        print(
            f"{table}: {len(rows_a)} rows, {len(types_a)} columns; "
            f"DuckDB rows and types equal: {same_duck}; "
            f"pyarrow schema and rows equal: {same_arrow}; metadata keys equal: {same_keys}"
        )
    return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
