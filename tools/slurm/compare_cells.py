#!/usr/bin/env python3
"""Compare two sweeps' cells.parquet value by value (used by tools/slurm/run.sh).

    python3 tools/slurm/compare_cells.py A/cells.parquet B/cells.parquet

Needs pyarrow. Rows are matched by their cell key (grid, height, period, strategy and seed
indices), never by file order. Every column must be in both files with the same type; floats
must be equal bit for bit (NaN matches NaN, null matches null), everything else exactly.
Prints the number of cells and columns compared and the largest absolute and relative
difference; exits 1 on any difference, 2 on unreadable input.
"""
import math
import sys

try:
    import pyarrow.parquet as pq
except ImportError:
    sys.exit("compare_cells.py: needs pyarrow (pip install pyarrow)")

KEY = ["grid_index", "height_index", "period_index", "strategy_index", "seed_index"]


def rows(path):
    try:
        table = pq.read_table(path)
    except Exception as e:  # noqa: BLE001 - any read error is reported with the file
        print(f"compare_cells.py: {path}: {e}", file=sys.stderr)
        sys.exit(2)
    missing = [k for k in KEY if k not in table.schema.names]
    if missing:
        print(f"compare_cells.py: {path}: no column {', '.join(missing)}", file=sys.stderr)
        sys.exit(2)
    recs = table.to_pylist()
    by_key = {}
    for r in recs:
        k = tuple(r[c] for c in KEY)
        if k in by_key:
            print(f"compare_cells.py: {path}: cell {k} twice", file=sys.stderr)
            sys.exit(2)
        by_key[k] = r
    return table.schema, by_key


def same(a, b):
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or a == b
    return a == b


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sa, a = rows(sys.argv[1])
    sb, b = rows(sys.argv[2])
    bad = []
    cols_a = {f.name: str(f.type) for f in sa}
    cols_b = {f.name: str(f.type) for f in sb}
    if cols_a != cols_b:
        only_a = sorted(set(cols_a) - set(cols_b))
        only_b = sorted(set(cols_b) - set(cols_a))
        retyped = sorted(c for c in set(cols_a) & set(cols_b) if cols_a[c] != cols_b[c])
        bad.append(f"columns differ: only in A {only_a}, only in B {only_b}, types {retyped}")
    if set(a) != set(b):
        bad.append(
            f"cells differ: {len(set(a) - set(b))} only in A, {len(set(b) - set(a))} only in B"
        )
    cols = [c for c in cols_a if c in cols_b]
    max_abs = 0.0
    max_rel = 0.0
    values = 0
    for k in sorted(set(a) & set(b)):
        for c in cols:
            x, y = a[k][c], b[k][c]
            values += 1
            if isinstance(x, float) and isinstance(y, float) and not (
                math.isnan(x) or math.isnan(y)
            ):
                d = abs(x - y)
                max_abs = max(max_abs, d)
                if d > 0:
                    max_rel = max(max_rel, d / max(abs(x), abs(y)))
            if not same(x, y):
                if len(bad) < 10:
                    bad.append(f"cell {k} column {c}: {x!r} against {y!r}")
    print(
        f"cells.parquet: {len(a)} cells against {len(b)}, {len(cols)} columns, "
        f"{values} values compared; max |difference| {max_abs:g}, max relative {max_rel:g}"
    )
    if bad:
        for line in bad:
            print(f"  DIFFERENT: {line}")
        sys.exit(1)
    print("  identical: every value")


if __name__ == "__main__":
    main()
