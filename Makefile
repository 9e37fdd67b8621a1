# des-auv — two commands: `make demo` and `make test`. Everything else is set up on demand.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test bench lint clean setup graphviz spin

setup: $(STAMP) graphviz spin

# Graphviz's dot draws the diagrams: Debian's package when it is missing and apt-get can
# be used, else a one-line hint.
graphviz:
	@command -v dot >/dev/null 2>&1 || { \
	  if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	    echo "installing Debian's graphviz (for diagrams)"; \
	    apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive \
	      apt-get install -y -qq graphviz >/dev/null; \
	  fi; \
	  command -v dot >/dev/null 2>&1 || \
	    { echo "hint: diagrams need Graphviz: install it (Debian: apt-get install graphviz)"; \
	      exit 2; }; }

# SPIN (and a C compiler for its verifiers: tcc builds pan.c some 40× faster than gcc, so the
# cross-check costs seconds, not minutes) cross-checks the livelock and deadlock verdicts in
# the tests: Debian's packages when they are missing and apt-get can be used; without SPIN
# and a compiler those tests are skipped, saying so.
spin:
	@{ command -v spin >/dev/null 2>&1 && command -v tcc >/dev/null 2>&1; } || { \
	  if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	    echo "installing Debian's spin, tcc and gcc (the SPIN cross-check)"; \
	    apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive \
	      apt-get install -y -qq spin tcc gcc >/dev/null 2>&1 || true; \
	  fi; \
	  command -v spin >/dev/null 2>&1 || \
	    echo "hint: the SPIN cross-check needs spin and a C compiler (Debian: apt-get install spin tcc gcc); its tests will be skipped"; \
	  command -v tcc >/dev/null 2>&1 || ! command -v spin >/dev/null 2>&1 || \
	    echo "hint: without tcc the SPIN cross-check compiles with gcc, minutes slower (Debian: apt-get install tcc)"; }

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 10))' || \
	  { echo "hint: des-auv needs Python >= 3.10 (found $$($(PYTHON) --version 2>&1))"; exit 2; }
	@test -x $(PY) || $(PYTHON) -m venv $(VENV) || \
	  { echo "hint: cannot create a virtualenv; on Debian: apt-get install python3-venv"; exit 2; }
	$(PY) -m pip install -q --disable-pip-version-check -e '.[test,oracles,dev,plots,campaign]' || \
	  { echo "hint: pip could not install the dependencies (is PyPI reachable?)"; exit 2; }
	@touch $(STAMP)

demo: $(STAMP) graphviz
	@mkdir -p out
	$(PY) proofs/paper_claims.py --out out
	$(PY) proofs/synthesis_study.py > out/synthesis.txt
	$(PY) proofs/derive_supervisor.py > out/derived_supervisor.txt
	@echo
	@$(VENV)/bin/des-auv check specs/G.yaml || test $$? -eq 1  # exit 1: G fails, as the paper says
	@echo
	$(VENV)/bin/des-auv verify specs/Gc.yaml --supervisor specs/M.yaml
	@echo
	@echo "== the paper's theorems, certified and checked by proofs/checker.py (certificates in proofs/certs/)"
	$(VENV)/bin/des-auv prove proofs/theorems.yaml
	@echo
	@echo "== closed loop: the paper's two scenarios, with and without the supervisor (figures in out/sim/)"
	$(VENV)/bin/des-auv simulate paper_two_cubes -o out/sim/two_cubes
	$(VENV)/bin/des-auv simulate paper_two_cubes --no-supervisor -o out/sim/two_cubes_G
	$(VENV)/bin/des-auv simulate paper_semi_closed -o out/sim/semi_closed
	$(VENV)/bin/des-auv simulate paper_semi_closed --no-supervisor -o out/sim/semi_closed_G

# two workers (pytest-xdist): the suite's two halves on this 2-core machine's two cores
test: $(STAMP) graphviz spin lint
	$(PY) -m pytest -n 2

bench: $(STAMP)
	$(PY) benchmarks/run.py

lint: $(STAMP)
	$(VENV)/bin/ruff check des_auv sim tests benchmarks proofs docs tools
	$(VENV)/bin/mypy

clean:
	rm -rf out .pytest_cache .hypothesis build *.egg-info
