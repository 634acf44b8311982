"""Write the seed airfoil's pitch history as CSV (t, alpha/s) from `freeplay simulate`
Parquet run files, for `freeplay classify` from data alone (tests/tests/classify.rs).

    freeplay simulate sweeps/models/rigid-ka800.json --velocity 205 --a0-ratio 1 --output run205.parquet
    freeplay simulate sweeps/models/rigid-ka800.json --velocity 200 --a0-ratio 1 --output run200.parquet
    python3 tests/data/classify/airfoil_csv.py run205.parquet tests/data/classify/airfoil_ka800_205.csv
    python3 tests/data/classify/airfoil_csv.py run200.parquet tests/data/classify/airfoil_ka800_200.csv

Keeps t >= 0.8 s every second sample (2e-4 s; the run is sampled every 1e-4 s), alpha
divided by the freeplay half-gap s (metadata `gap_rad`), 7 significant digits. Needs
pyarrow.
"""

import sys

import pyarrow.parquet as pq

src, dst = sys.argv[1], sys.argv[2]
table = pq.read_table(src)
meta = {k.decode(): v.decode() for k, v in table.schema.metadata.items()}
gap = float(meta["gap_rad"])
t = table.column("t").to_pylist()
alpha = table.column("alpha").to_pylist()
with open(dst, "w") as f:
    f.write(
        f"# freeplay simulate rigid-ka800.json --velocity {meta['velocity']} --a0-ratio {meta['a0_ratio']}"
        f" (freeplay {meta['freeplay_version']}); class by the model: {meta['class']}\n"
    )
    f.write("t,alpha_s\n")
    for i, (ti, ai) in enumerate(zip(t, alpha)):
        if ti >= 0.8 - 1e-12 and i % 2 == 0:
            f.write(f"{ti:.4f},{ai / gap:.7g}\n")
