# toppath: two commands on a fresh machine.
#   make demo   installs what is missing, builds, runs the main example
#   make test   installs what is missing, builds, runs fmt, clippy and every test
SHELL := /bin/bash
APT_PACKAGES := coinor-libipopt-dev libclang-dev g++ valgrind
VENV := .venv
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: deps robot-data demo test bench doc capi capi-threads capi-helgrind header fuzz python-deps python-test

# The C API (src/capi/, include/toppath.h) from C++: examples/cpp/main.cpp is compiled against
# the committed header and linked with the libraries of cargo's test profile (the profile
# `cargo test` builds, so `make test` compiles nothing twice): target/debug/libtoppath.so and
# target/debug/libtoppath.a. The static library needs Ipopt and the system libraries that
# `cargo rustc -- --print native-static-libs` lists.
CAPI_LIB_DIR := $(CURDIR)/target/debug
CAPI_BUILD := target/capi
CAPI_CXXFLAGS := -std=c++17 -O1 -g -Wall -Wextra -Wpedantic -Werror -Iinclude
CAPI_SHARED_LINK := -L$(CAPI_LIB_DIR) -ltoppath -Wl,-rpath,$(CAPI_LIB_DIR)
CAPI_STATIC_LINK := $(CAPI_LIB_DIR)/libtoppath.a -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc
# Memcheck: any error or definite/possible leak fails; examples/cpp/valgrind.supp silences
# only third-party noise (see the file). --fair-sched=yes: MUMPS's SCOTCH ordering (the
# free-space solves) spin-waits between its threads, which valgrind's default scheduler starves
# (box_conveyor ran for more than 6 minutes instead of 23 s).
VALGRIND := valgrind --fair-sched=yes --error-exitcode=1 --leak-check=full \
	--errors-for-leak-kinds=definite,possible --suppressions=examples/cpp/valgrind.supp

deps:
	@missing=""; for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	else echo "make deps: system packages present ($(APT_PACKAGES))"; fi
	@command -v cargo >/dev/null || { echo "make deps: cargo is missing; install Rust from https://rustup.rs"; exit 1; }
	@$(MAKE) --no-print-directory robot-data

# Third-party robot descriptions with collision meshes for the mesh tests and
# scenarios/panda_meshes.toml: PyPI's example-robot-data (its data only, no Python
# dependencies) in the project's virtual environment, and descriptions/example-robot-data
# linked to its package folder (package://example-robot-data/... resolves through
# package_dirs = ["../descriptions"]). Nothing of it is committed.
ROBOT_DATA := example-robot-data==6.0.0
robot-data:
	@test -x $(VENV)/bin/python || python3 -m venv $(VENV)
	@$(VENV)/bin/python -c "import importlib.metadata as m; m.version('example-robot-data')" 2>/dev/null \
	  || $(VENV)/bin/pip install -q --no-deps $(ROBOT_DATA)
	@mkdir -p descriptions
	@ln -sfn "$$($(VENV)/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix/share/example-robot-data" descriptions/example-robot-data
	@test -f descriptions/example-robot-data/robots/panda_description/urdf/panda.urdf \
	  || { echo "make robot-data: descriptions/example-robot-data has no panda_description"; exit 1; }

demo: deps
	@mkdir -p out
	cargo run --release --example box_conveyor -- --out out --json out/box_conveyor.json
	cargo run --release --example two_robots -- --out out --json out/two_robots.json
	cargo run --release --example hs071
	cargo run --release --example free_space -- --n 400 --json out/free_space.json --csv out/free_space.csv
	cargo run --release --example online_box -- --solver both --out out --json out/online_box.json

test: deps
	cargo fmt --all -- --check
	cargo clippy --all-targets -- -D warnings
	cargo test --all-targets
	cargo test --doc
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
	$(MAKE) --no-print-directory capi
	$(MAKE) --no-print-directory python-test

# The Python package (python/, PyO3 + maturin): pip builds it into the project's virtual
# environment .venv (maturin and the test packages come from PyPI) with its own target folder;
# its tests compare with the CLI that `cargo test` built, and run the README's Python quick
# start and the Python examples (pictures into target/python-examples).
PYTHON_TARGET := $(CURDIR)/target/python
python-deps: deps
	@test -x $(VENV)/bin/python || python3 -m venv $(VENV)
	$(VENV)/bin/pip install -q numpy pytest toppra matplotlib

python-test: python-deps
	cargo fmt --manifest-path python/Cargo.toml -- --check
	CARGO_TARGET_DIR=$(PYTHON_TARGET) cargo clippy --manifest-path python/Cargo.toml -- -D warnings
	CARGO_TARGET_DIR=$(PYTHON_TARGET) $(VENV)/bin/pip install -q ./python
	cargo build --profile test --bin toppath
	TOPPATH_BIN=$(CURDIR)/target/debug/toppath $(VENV)/bin/python -m pytest -q python/tests
	@mkdir -p target/python-examples
	$(VENV)/bin/python examples/python/quick_start.py --out target/python-examples/quick_start.png
	$(VENV)/bin/python examples/python/box_conveyor.py --out target/python-examples/box_conveyor_tau1.png

# The C API end to end: the header is valid C99; the C++ example, built against the shared and
# the static library, runs on box_conveyor.toml (tests/capi_cpp.rs compares its T with the Rust
# API's) and on a free-space scenario; the README's C++ excerpt compiles and runs; the re-plan
# loop examples/cpp/replan.cpp runs on box_conveyor.toml to s = 1 (about 1 s); valgrind
# memcheck runs the example on box_conveyor.toml again (about 30 s of the 35 s) and the re-plan
# loop for 3 cycles (about 16 s). `--lib --tests` resolves
# features as `cargo test` does (dev-dependencies included), so the library is the one
# `cargo test` already built. The committed header's freshness is tests/capi_header.rs.
capi: deps
	cargo build --profile test --lib --tests
	@mkdir -p $(CAPI_BUILD)
	$(CC) -std=c99 -fsyntax-only -Wall -Wextra -Wpedantic -Werror -x c include/toppath.h
	$(CXX) $(CAPI_CXXFLAGS) examples/cpp/main.cpp -o $(CAPI_BUILD)/toppath_example $(CAPI_SHARED_LINK)
	$(CXX) $(CAPI_CXXFLAGS) examples/cpp/main.cpp -o $(CAPI_BUILD)/toppath_example_static $(CAPI_STATIC_LINK)
	$(CAPI_BUILD)/toppath_example scenarios/box_conveyor.toml
	sed -n '/^```cpp$$/,/^```$$/p' README.md | sed '1d;$$d' > $(CAPI_BUILD)/readme_quick_start.inc
	$(CXX) $(CAPI_CXXFLAGS) -I$(CAPI_BUILD) examples/cpp/readme_quick_start.cpp -o $(CAPI_BUILD)/readme_quick_start $(CAPI_SHARED_LINK)
	$(CAPI_BUILD)/readme_quick_start
	$(CAPI_BUILD)/toppath_example_static scenarios/ur5_free_space.toml --intervals 20 --rows 2
	$(CXX) $(CAPI_CXXFLAGS) examples/cpp/replan.cpp -o $(CAPI_BUILD)/toppath_replan $(CAPI_SHARED_LINK)
	$(CAPI_BUILD)/toppath_replan scenarios/box_conveyor.toml
	TOPPATH_CPP_EXAMPLE=$(CURDIR)/$(CAPI_BUILD)/toppath_example cargo test --test capi_cpp -- --ignored
	$(VALGRIND) $(CAPI_BUILD)/toppath_example scenarios/box_conveyor.toml --rows 2
	$(VALGRIND) $(CAPI_BUILD)/toppath_replan scenarios/box_conveyor.toml --cycles 3
	$(MAKE) --no-print-directory capi-threads

# The C API from 4 std::threads with their own handles (examples/cpp/threads.cpp, 2 solves each
# of box_conveyor.toml, every result equal to the serial one byte for byte), the driver built
# with ThreadSanitizer (gcc -fsanitize=thread, Debian's libtsan2): about 25 s, 60 s at load 7.
# Only the driver is instrumented (toppath, Ipopt and MUMPS are not; Rust's ThreadSanitizer
# needs a nightly toolchain), so this checks the driver's use of the API and the pthread calls
# TSan intercepts; helgrind (below) sees every access. tests/capi_threads.rs is the Rust test of
# the same property with both scenarios.
capi-threads: deps
	cargo build --profile test --lib --tests
	@mkdir -p $(CAPI_BUILD)
	$(CXX) $(CAPI_CXXFLAGS) -fsanitize=thread examples/cpp/threads.cpp -o $(CAPI_BUILD)/toppath_threads_tsan $(CAPI_SHARED_LINK) -pthread
	TSAN_OPTIONS=halt_on_error=1 $(CAPI_BUILD)/toppath_threads_tsan scenarios/box_conveyor.toml --threads 4 --solves 2

# The same driver under valgrind's helgrind, 4 threads x 1 solve; not part of `make test`: it
# took 21 minutes on the project's 2-core machine at load 10 (0 errors). examples/cpp/threads.supp
# explains its one entry (Rust's futex mutex around every Ipopt call is invisible to helgrind).
capi-helgrind: deps
	cargo build --profile test --lib --tests
	@mkdir -p $(CAPI_BUILD)
	$(CXX) $(CAPI_CXXFLAGS) examples/cpp/threads.cpp -o $(CAPI_BUILD)/toppath_threads $(CAPI_SHARED_LINK) -pthread
	valgrind --tool=helgrind --fair-sched=yes --num-callers=50 --error-exitcode=1 \
	  --suppressions=examples/cpp/threads.supp \
	  $(CAPI_BUILD)/toppath_threads scenarios/box_conveyor.toml --threads 4 --solves 1

# Regenerates include/toppath.h from src/capi/ (commit it with the change).
header:
	TOPPATH_BLESS_HEADER=1 cargo test --test capi_header

bench: deps
	cargo run --release --example bench_nlp_callbacks
	cargo run --release --example bench_dynamics
	cargo run --release --example bench_free_space
	cargo run --release --example bench_collision
	cargo run --release --example bench_solvers
	cargo run --release --example bench_threads
	cargo run --release --example bench_pipeline
	cargo run --release --example bench_avoidance

# The long run of the scenario fuzzer (tests/support/scenario_fuzz.rs; its 10 000-input quick run
# is tests/scenario_fuzz.rs in `make test`). Failing inputs are written to target/scenario_fuzz/.
fuzz: deps
	cargo run --release --example bench_fuzz -- --inputs 1000000 --threads 2

doc: deps
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
