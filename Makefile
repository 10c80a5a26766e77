# swarmbench — the two commands of the README:
#   make reproduce   install what is missing, build in release, run every experiment, write results/
#   make test        the same set-up, then the whole test suite (same release profile: one build)
# and for CI and contributors:
#   make lint            rustfmt --check and clippy -D warnings on every target
#   make test-no-ipopt   the planners crate without the `ipopt` feature (no libipopt needed)

CARGO ?= cargo
RELEASE := --release --locked
BIN := $(or $(CARGO_TARGET_DIR),target)/release/swarmbench
# Debian packages the build and the runs need (installed only when missing):
#   coinor-libipopt1v5  Ipopt 3.11 runtime, for the thin binding of its C interface
#   python3             the external-planner examples (examples/external/, experiments/external_apf.toml)
APT_PACKAGES := coinor-libipopt1v5 python3
SUDO := $(shell [ "$$(id -u)" -eq 0 ] || echo sudo)
EXPERIMENTS := $(sort $(wildcard experiments/*.toml))

.PHONY: reproduce test deps build bench clean-results lint test-no-ipopt

deps:
	@command -v $(CARGO) >/dev/null || { echo "cargo not found: install Rust (https://rustup.rs)"; exit 1; }
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -q && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	fi

build: deps
	$(CARGO) build $(RELEASE)

reproduce: build
	@set -e; start=$$(date +%s); \
	for e in $(EXPERIMENTS); do echo "== $$e"; $(BIN) run $$e --out results; done; \
	$(BIN) report --experiments experiments --results results; \
	echo "make reproduce: $$(( $$(date +%s) - start )) s of experiments"

test: deps
	$(CARGO) test $(RELEASE) --workspace

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy $(RELEASE) --workspace --all-targets -- -D warnings

test-no-ipopt:
	$(CARGO) test $(RELEASE) -p planners --no-default-features

bench: deps
	$(CARGO) bench --locked -p harness --bench dnmpc_step --bench planner_step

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
