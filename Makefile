# mrkit: the two commands of the README are `make demo` and `make test`.
# Both create .venv, install the package (release build of the Rust core) and its dependencies.
# `make lint` is the contributor's gate (formatting, clippy, ruff, mypy, stubtest); CI runs it
# before `make test`. `make docs` builds the documentation site into site/; `make dist` builds the
# release (abi3 wheel and sdist in dist/) and `make dist-check` installs that wheel in a fresh
# virtual environment with no Rust toolchain on PATH and runs it.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.deps-installed
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

# Every recipe line runs with `bash -e -o pipefail`: a failing command stops the build (no step
# is skipped past with only a printed error).
SHELL := /bin/bash
.SHELLFLAGS := -e -o pipefail -c

.PHONY: demo test test-rust test-python install dev bench lint stubtest fmt clean \
        docs dist dist-check browser docs-img

# The runtime, test, lint and docs dependencies listed in pyproject.toml, one per line. tomllib is
# in the standard library from Python 3.11; on 3.10 the same parser is the `tomli` package.
define READ_DEPS
import sys
if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib
with open("pyproject.toml", "rb") as f:
    project = tomllib.load(f)["project"]
extras = project["optional-dependencies"]
print("\n".join(project["dependencies"] + extras["test"] + extras["lint"] + extras["docs"]))
endef
export READ_DEPS

# The virtual environment with the test, plot and benchmark dependencies. The stamp is written
# only when every step has succeeded, so a failed or interrupted run is repeated in full by the
# next `make`.
$(STAMP): pyproject.toml
	rm -f $(STAMP)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet "maturin>=1.9,<2" "tomli>=2; python_version < '3.11'"
	$(BIN)/python -c "$$READ_DEPS" > $(VENV)/requirements.txt
	$(BIN)/python -m pip install --quiet -r $(VENV)/requirements.txt
	touch $(STAMP)

# Editable install in release mode: the compiled module lands in python/mrkit/.
install: $(STAMP)
	$(BIN)/pip install --quiet --no-deps --no-build-isolation -e .

# Main job: the exercise book, every practice exercise of the book solved by the library.
demo: install
	$(BIN)/mrkit exercises

test: install test-rust test-python stubtest

# The core's tests on the optimised non-LTO profile: the fat-LTO release build is left to the
# extension (`make install`), so it is not built a second time for the tests.
test-rust:
	cargo test --profile dev-opt -p mrkit

test-python: install browser
	$(BIN)/python -m pytest -q

# Headless Chromium for the viewer's browser tests (Debian's package), installed where missing
# and where apt-get can (root); otherwise those tests are skipped and say why. A machine that
# has it already is left as it is.
browser:
	@if command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 \
	    || [ -n "$$MRKIT_CHROMIUM" ]; then \
	  exit 0; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "installing chromium (Debian) for the browser tests"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) \
	    || echo "chromium could not be installed: the viewer's browser tests will be skipped"; \
	else \
	  echo "no chromium and no root apt-get: the viewer's browser tests will be skipped"; \
	fi

# The viewer's screenshots in docs/img, made by the code the browser tests use.
docs-img: install browser
	$(BIN)/python -m mrkit.viewer.screenshots docs/img

# Check builds only for clippy (dev-opt: the profile `make dev` uses, no LTO). Ruff's rules and
# mypy's settings are in pyproject.toml.
PY_SOURCES := python tests benchmarks docs/_ext
lint: $(STAMP)
	cargo fmt --all -- --check
	cargo clippy --profile dev-opt --all-targets -p mrkit -p mrkit-py -- -D warnings
	$(BIN)/python -m ruff check $(PY_SOURCES)
	$(BIN)/python -m ruff format --check $(PY_SOURCES)
	$(BIN)/python -m mypy
	$(MAKE) stubtest

stubtest: install
	$(BIN)/python -m mypy.stubtest mrkit._core --allowlist stubtest-allowlist.txt

# Fast iteration: an optimised, non-LTO build of the extension copied next to the package.
dev: $(STAMP)
	cargo build --profile dev-opt -p mrkit-py
	cp target/dev-opt/lib_core.so python/mrkit/_core.abi3.so
	test -f $(VENV)/lib/python3*/site-packages/mrkit.pth 2>/dev/null || echo "$(CURDIR)/python" > $$(ls -d $(VENV)/lib/python3*/site-packages)/mrkit-dev.pth

bench: install
	$(BIN)/python benchmarks/run.py

fmt:
	cargo fmt --all

# The documentation site (mkdocs.yml): strict, so a warning (a broken link, a docstring griffe
# cannot parse) fails the build. The API reference reads the installed package's docstrings.
docs: install
	NO_MKDOCS_2_WARNING=1 $(BIN)/python -m mkdocs build --strict

# The release: one abi3 wheel (every CPython >= 3.10 on this platform) and the sdist, checked by
# twine. The version is the Cargo workspace's (Cargo.toml); maturin writes it into the metadata.
dist: $(STAMP)
	rm -rf dist
	$(BIN)/maturin build --release --out dist
	$(BIN)/maturin sdist --out dist
	$(BIN)/python -m twine check --strict dist/*

# The wheel as a user gets it: .ci/check_wheel.sh (a fresh venv, no Rust toolchain on PATH).
dist-check:
	PYTHON=$(PYTHON) bash .ci/check_wheel.sh

clean:
	rm -rf $(VENV) target python/mrkit/_core*.so site dist
