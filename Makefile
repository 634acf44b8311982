# freeplay — common tasks. `make run` and `make test` are the two set-up commands.
CARGO ?= cargo
BIN := target/release/freeplay

.PHONY: all build run test bench fmt lint clean

all: build

build:
	$(CARGO) build --release -p freeplay-cli

# The main job on the built-in default (the seed's flexible K_α = 2400 model's modes for
# now; the sweep engine replaces it with sweeps/default.json).
run: build
	$(BIN) modes sweeps/models/flexible-ka2400.json

# Unit tests of every crate and the end-to-end tests that run the freeplay binary.
test: build
	$(CARGO) test --workspace --release

bench:
	$(CARGO) bench --workspace

fmt:
	$(CARGO) fmt --all

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets --release -- -D warnings

clean:
	$(CARGO) clean
