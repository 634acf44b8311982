# freeplay — common tasks. `make run` and `make test` are the two set-up commands.
CARGO ?= cargo
# The binary wherever cargo puts it (CARGO_TARGET_DIR respected).
BIN := $(or $(CARGO_TARGET_DIR),target)/release/freeplay

.PHONY: all build run test test-slurm bench fmt lint paper clean

all: build

build:
	$(CARGO) build --release -p freeplay-cli

# The main job on the built-in default: the stability map of sweeps/default.json (the
# seed's Fig. 10a, rigid K_α = 800) into results/default/ (about a minute on 2 cores).
run: build
	$(BIN) sweep sweeps/default.json --out results/default
	@echo "dataset: results/default/map/*.parquet (read it with DuckDB, polars or pyarrow; see README)"

# Regenerate the seed's figures into results/paper/ with results/paper/REPORT.md.
paper: build
	bash scripts/paper.sh --bin $(BIN)

# Unit tests of every crate and the end-to-end tests that run the freeplay binary.
test: build
	$(CARGO) test --workspace --release

# The SLURM end-to-end test (tests/tests/slurm.rs): a real single-node SLURM cluster is
# started for it by scripts/slurm-local.sh (installing Debian's slurm-wlm and munge when
# missing, which needs root) and its daemons are stopped afterwards, also on failure.
test-slurm: build
	bash scripts/slurm-local.sh run -- $(CARGO) test --release -p freeplay-e2e --test slurm -- --ignored

bench:
	$(CARGO) bench --workspace

fmt:
	$(CARGO) fmt --all

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets --release -- -D warnings
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps

clean:
	$(CARGO) clean
