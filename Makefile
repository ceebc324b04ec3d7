# toppath: two commands on a fresh machine.
#   make demo   installs what is missing, builds, runs the main example
#   make test   installs what is missing, builds, runs fmt, clippy and every test
SHELL := /bin/bash
APT_PACKAGES := coinor-libipopt-dev libclang-dev pkg-config
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: deps demo test bench doc header

deps:
	@missing=""; for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	else echo "make deps: system packages present ($(APT_PACKAGES))"; fi
	@command -v cargo >/dev/null || { echo "make deps: cargo is missing; install Rust from https://rustup.rs"; exit 1; }

demo: deps
	@mkdir -p out
	cargo run --release --example box_conveyor -- --out out --json out/box_conveyor.json
	cargo run --release --example two_robots -- --out out --json out/two_robots.json
	cargo run --release --example hs071
	cargo run --release --example free_space -- --n 400 --json out/free_space.json --csv out/free_space.csv

test: deps
	cargo fmt --all -- --check
	cargo clippy --all-targets -- -D warnings
	cargo test --all-targets
	cargo test --doc
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps

# Regenerates include/toppath.h from src/capi/ (commit it with the change).
header:
	TOPPATH_BLESS_HEADER=1 cargo test --test capi_header

bench: deps
	cargo run --release --example bench_nlp_callbacks
	cargo run --release --example bench_dynamics
	cargo run --release --example bench_free_space
	cargo run --release --example bench_collision

doc: deps
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
