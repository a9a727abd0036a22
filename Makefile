# mrkit: the two commands of the README are `make demo` and `make test`.
# Both create .venv, install the package (release build of the Rust core) and its dependencies.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.deps-installed
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

.PHONY: demo test test-rust test-python install dev bench stubtest fmt clean

# The virtual environment with the test, plot and benchmark dependencies.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet "maturin>=1.7,<2" $$($(PYTHON) -c "import tomllib;d=tomllib.load(open('pyproject.toml','rb'))['project'];print(' '.join(repr(x) for x in d['dependencies']+d['optional-dependencies']['test']))" | tr -d "'")
	touch $(STAMP)

# Editable install in release mode: the compiled module lands in python/mrkit/.
install: $(STAMP)
	$(BIN)/pip install --quiet --no-deps --no-build-isolation -e .

# Main job: the exercise book, every practice exercise of the seed solved by the library.
demo: install
	$(BIN)/mrkit exercises

test: install test-rust test-python stubtest

test-rust:
	cargo test --release -p mrkit

test-python: install
	$(BIN)/python -m pytest -q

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

clean:
	rm -rf $(VENV) target python/mrkit/_core*.so
