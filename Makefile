# des-auv — two commands: `make demo` and `make test`. Everything else is set up on demand.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
comma  := ,
STAMP  := $(VENV)/.installed

.PHONY: demo test test-nonumba test-latest bench lint lock clean setup graphviz spin ctools browser

# The measured environment: every package pinned with its hashes (requirements/lock.txt,
# made by `make lock`); pyproject.toml keeps compatible ranges for `pip install des-auv`.
LOCK   := requirements/lock.txt
EXTRAS := fast,test,testing,oracles,dev,plots,campaign,symbolic

setup: $(STAMP) graphviz spin ctools browser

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

# The generated C code (des-auv codegen) is checked by gcc and clang at -std=c99 -Wall
# -Wextra -Werror -pedantic, by cppcheck and by Frama-C's EVA: Debian's packages when they are
# missing and apt-get can be used; without one, its tests are skipped, saying so.
ctools:
	@{ command -v gcc >/dev/null 2>&1 && command -v clang >/dev/null 2>&1 && \
	   command -v cppcheck >/dev/null 2>&1 && command -v frama-c >/dev/null 2>&1; } || { \
	  if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	    echo "installing Debian's gcc, clang, cppcheck and frama-c-base (the generated code's checks)"; \
	    apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive \
	      apt-get install -y -qq gcc clang cppcheck frama-c-base >/dev/null 2>&1 || true; \
	  fi; \
	  for t in gcc clang cppcheck frama-c; do command -v $$t >/dev/null 2>&1 || \
	    echo "hint: the generated C code's checks need $$t (Debian: apt-get install gcc clang cppcheck frama-c-base); its tests will be skipped"; done; }

# The HTML report (des-auv report) is tested in a real browser: headless Chromium driven
# by Selenium.  Debian's chromium and chromium-driver when they are missing and apt-get
# can be used; without them the browser tests are skipped, saying so.
browser:
	@{ command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1; } || { \
	  if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	    echo "installing Debian's chromium and chromium-driver (the report's browser tests)"; \
	    apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive \
	      apt-get install -y -qq chromium chromium-driver >/dev/null 2>&1 || true; \
	  fi; \
	  { command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1; } || \
	    echo "hint: the report's browser tests need chromium and chromedriver (Debian: apt-get install chromium chromium-driver); they will be skipped"; }

$(STAMP): pyproject.toml $(LOCK)
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 10))' || \
	  { echo "hint: des-auv needs Python >= 3.10 (found $$($(PYTHON) --version 2>&1))"; exit 2; }
	@test -x $(PY) || $(PYTHON) -m venv $(VENV) || \
	  { echo "hint: cannot create a virtualenv; on Debian: apt-get install python3-venv"; exit 2; }
	$(PY) -m pip install -q --disable-pip-version-check --require-hashes -r $(LOCK) || \
	  { echo "hint: pip could not install the locked dependencies (is PyPI reachable?)"; exit 2; }
	$(PY) -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e . || \
	  { echo "hint: pip could not install des-auv itself"; exit 2; }
	@touch $(STAMP)

# Refresh the lock: the newest releases pyproject.toml's ranges admit, for every Python
# from 3.10 on and every platform (uv's universal resolution), with their hashes.
lock: $(STAMP)
	$(PY) -m pip install -q --disable-pip-version-check uv
	$(VENV)/bin/uv pip compile pyproject.toml --universal --python-version 3.10 \
	  --generate-hashes $(foreach e,$(subst $(comma), ,$(EXTRAS)),--extra $(e)) \
	  --custom-compile-command "make lock" -q -o $(LOCK)
	@echo "$(LOCK) refreshed: run make test and make bench before committing it"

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
	@echo
	@echo "== all of it on one page: out/report.html (open it in a browser; nothing to install)"
	$(VENV)/bin/des-auv report specs/G.yaml specs/Gc.yaml --supervisor specs/M.yaml \
	  --certificates proofs/certs --run out/sim/semi_closed --run out/sim/semi_closed_G \
	  --run out/sim/two_cubes --run out/sim/two_cubes_G -o out/report.html

# two workers (pytest-xdist): the suite's two halves on this 2-core machine's two cores
test: $(STAMP) graphviz spin ctools browser lint
	$(PY) -m pytest -n 2

# The whole suite as on an install without numba (the `fast` extra): numba and llvmlite
# hidden from every process (tests/support/hide_numba); every function on numpy/scipy.
test-nonumba: $(STAMP) graphviz spin ctools browser
	PYTHONPATH=$(CURDIR)/tests/support/hide_numba $(PY) -m pytest -n 2

# Not in CI: the suite and the benchmarks on the newest releases (a venv of its own),
# then what moved against the lock and against benchmarks/results.
test-latest: graphviz spin
	@test -x .venv-latest/bin/python || $(PYTHON) -m venv .venv-latest
	.venv-latest/bin/python -m pip install -q --disable-pip-version-check -U -e '.[$(EXTRAS)]'
	@mkdir -p out
	.venv-latest/bin/python tools/env_diff.py $(LOCK) | tee out/latest-versions.txt
	.venv-latest/bin/python -m pytest -n 2 || echo "test-latest: the suite FAILED on the newest releases"
	.venv-latest/bin/python benchmarks/run.py --compare trim info

bench: $(STAMP) ctools browser
	$(PY) benchmarks/run.py
	$(PY) benchmarks/codegen.py
	$(PY) benchmarks/testing.py
	$(PY) benchmarks/report.py
	$(PY) benchmarks/large.py

lint: $(STAMP)
	$(VENV)/bin/ruff check des_auv sim tests testsupport benchmarks proofs docs tools
	$(VENV)/bin/mypy

clean:
	rm -rf out .pytest_cache .hypothesis build *.egg-info .venv-latest
