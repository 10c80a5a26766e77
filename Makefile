# swarmbench — the two commands of the README:
#   make reproduce   install what is missing, build in release, run every experiment, write results/
#   make test        the same set-up, then the whole test suite (the same build as reproduce)
# and for CI and contributors:
#   make lint            rustfmt --check and clippy -D warnings on every target
#   make test-no-ipopt   the planners crate without the `ipopt` feature (no libipopt needed)
#   make build-no-ipopt  the same, built only (what CI checks)

CARGO ?= cargo
RELEASE := --release --locked
BIN := $(or $(CARGO_TARGET_DIR),target)/release/swarmbench
# Debian packages the build and the runs need (installed only when missing):
#   coinor-libipopt1v5  Ipopt 3.11 runtime, for the thin binding of its C interface
#   python3             the external-planner examples (examples/external/, experiments/external_apf.toml)
APT_PACKAGES := coinor-libipopt1v5 python3
SUDO := $(shell [ "$$(id -u)" -eq 0 ] || echo sudo)
EXPERIMENTS := $(sort $(wildcard experiments/*.toml))

.PHONY: reproduce reproduce-full test deps build bench clean-results lint fmt-check test-no-ipopt build-no-ipopt solver-instances bench-peers

deps:
	@command -v $(CARGO) >/dev/null || { echo "cargo not found: install Rust (https://rustup.rs)"; exit 1; }
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -q && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	fi

# One build serves both commands: `build` compiles exactly what `make test` compiles (the
# binary and the test binaries, with one feature resolution), so `make reproduce` after
# `make test` builds nothing, and `make test` after `make reproduce` only runs the tests.
# (`cargo build` alone would resolve the dependencies' features without the tests'
# dev-dependencies and recompile a part of the tree.)
WORKSPACE_BUILD := $(CARGO) test $(RELEASE) --workspace
build: deps
	$(WORKSPACE_BUILD) --no-run

# RESULTS=/tmp/x writes elsewhere. Parallel experiments run one run per CPU, each pinned to its
# own (harness/src/platform/cpu_pinning.rs). reproduce-full runs every experiment, FULL_ONLY
# included, and flies every family's `full_instances` (the documented full set; hours on two
# cores, shardable with --shard / merge).
# FULL_ONLY: experiments too long for make reproduce's 15-minute budget on two cores (each
# takes minutes on its own); only reproduce-full runs them. Their committed results are kept,
# and the report that make reproduce writes reads them as they are (docs/experiments.md).
FULL_ONLY := family_table2_ipopt flight_sim_sensitivity model_mismatch scaling scaling_large
REPRODUCE_EXPERIMENTS := $(filter-out $(FULL_ONLY:%=experiments/%.toml),$(EXPERIMENTS))
RESULTS ?= results
reproduce: build
	@set -e; start=$$(date +%s); \
	for e in $(REPRODUCE_EXPERIMENTS); do echo "== $$e"; $(BIN) run $$e --out $(RESULTS); done; \
	$(BIN) report --experiments experiments --results $(RESULTS); \
	echo "make reproduce: $$(( $$(date +%s) - start )) s of experiments"

reproduce-full: build
	@set -e; start=$$(date +%s); \
	for e in $(EXPERIMENTS); do echo "== $$e (full set)"; $(BIN) run $$e --full --out $(RESULTS); done; \
	$(BIN) report --experiments experiments --results $(RESULTS); \
	echo "make reproduce-full: $$(( $$(date +%s) - start )) s of experiments"

# Tests wait on processes and fsync as much as on the CPU: two test threads per CPU (the root
# test binary took 83 s with 2 threads and 67 s with 4 on two cores). RUST_TEST_THREADS overrides.
test: deps
	RUST_TEST_THREADS=$${RUST_TEST_THREADS:-$$(( $$(nproc) * 2 ))} $(WORKSPACE_BUILD)

fmt-check:
	$(CARGO) fmt --all -- --check

lint: fmt-check
	$(CARGO) clippy $(RELEASE) --workspace --all-targets -- -D warnings

test-no-ipopt:
	$(CARGO) test $(RELEASE) -p planners

# The planners crate builds without the `ipopt` feature (CI: the build alone; its dev-dependencies'
# other feature set would rebuild a part of the tree for the tests).
build-no-ipopt:
	$(CARGO) build $(RELEASE) -p planners --no-default-features --features open

bench: deps
	$(CARGO) bench --locked -p harness --bench dnmpc_step --bench planner_step --bench backends

# The solver comparison: the same DNMPC NLP instances (eq. 23) solved by every
# backend of experiments/solvers/backends.toml and by a CasADi + Ipopt peer, side by side.
#   make solver-instances  dump instances from paper_3uav, sweep_m and moving_obstacle, tag them
#   make bench-peers       the set if missing, the Rust backends, the CasADi peer (in a venv), merged
# Not part of `make test` or `make reproduce`. SOLVERS_OUT=/tmp/x writes elsewhere.
SOLVERS_OUT ?= results/solvers
SOLVER_INSTANCES ?= $(SOLVERS_OUT)/instances
SOLVER_SOURCES := paper_3uav sweep_m moving_obstacle
SOLVER_DUMP_EVERY ?= 10
SOLVER_MAX_PER_GROUP ?= 20
PEERS_VENV ?= .venv-peers

solver-instances: build
	@set -e; d=$$(mktemp -d); trap 'rm -rf "$$d"' EXIT; \
	for e in $(SOLVER_SOURCES); do echo "== dumping $$e"; $(BIN) run experiments/$$e.toml --out "$$d" --dump-instances $(SOLVER_DUMP_EVERY) --force >/dev/null; done; \
	$(BIN) solvers instances --dumps "$$d" --out $(SOLVER_INSTANCES) --max-per-group $(SOLVER_MAX_PER_GROUP)

bench-peers: build
	@[ -f $(SOLVER_INSTANCES)/index.csv ] || $(MAKE) solver-instances SOLVER_INSTANCES=$(SOLVER_INSTANCES)
	@[ -x $(PEERS_VENV)/bin/python ] || { python3 -m venv $(PEERS_VENV) || { echo "python3 -m venv failed: install python3-venv"; exit 1; }; }
	@$(PEERS_VENV)/bin/python -c "import casadi, numpy" 2>/dev/null || $(PEERS_VENV)/bin/pip install -q casadi numpy
	$(BIN) solvers run --instances $(SOLVER_INSTANCES) --out $(SOLVERS_OUT)/rust
	@set -e; d=$$(mktemp -d); trap 'rm -rf "$$d"' EXIT; \
	$(PEERS_VENV)/bin/python benches/peers/casadi_dnmpc.py --instances $(SOLVER_INSTANCES) --rust-runs $(SOLVERS_OUT)/rust/runs.csv --out "$$d/casadi_ipopt.csv"; \
	$(BIN) solvers compare --instances $(SOLVER_INSTANCES) --runs $(SOLVERS_OUT)/rust/runs.csv "$$d/casadi_ipopt.csv" --out $(SOLVERS_OUT)/comparison

# test-slurm: installs munge and SLURM if missing (no recommends: 9 packages instead of 42),
# builds the binary, then tests/slurm/test_slurm.sh starts munged, slurmctld and slurmd in a
# temporary folder, runs SLURM_EXPERIMENT as a SLURM_SHARDS-task job array with
# experiments/slurm_sweep.sbatch, merges, compares with an unsharded run, and stops them.
SLURM_APT_PACKAGES := munge slurm-wlm
SLURM_EXPERIMENT ?= tests/slurm/sweep_beta2_small.toml
SLURM_SHARDS ?= 4

.PHONY: test-slurm
test-slurm: deps
	@missing=""; for p in $(SLURM_APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -q && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $$missing; \
	fi
	$(CARGO) build $(RELEASE) --bin swarmbench
	$(SUDO) tests/slurm/test_slurm.sh $(BIN) $(SLURM_EXPERIMENT) $(SLURM_SHARDS)
