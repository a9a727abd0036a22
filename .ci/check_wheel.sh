#!/usr/bin/env bash
# The release as a user installs it: the wheel in dist/ (`make dist`) goes into a fresh virtual
# environment with no Rust toolchain on PATH, then the main job runs from it, outside the source
# tree (so `import mrkit` cannot find python/mrkit), and the test and plot extras install.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}

wheels=(dist/mrkit-*.whl)
if [ ! -f "${wheels[0]}" ] || [ "${#wheels[@]}" -ne 1 ]; then
    echo "check_wheel: expected exactly one wheel in dist/ (run make dist): ${wheels[*]}" >&2
    exit 1
fi
wheel=$(realpath "${wheels[0]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$PYTHON" -m venv "$work/venv"
# PATH without the Rust toolchain (cargo, rustc, maturin): a wheel needs none of them.
clean_path=$(printf '%s' "$PATH" | tr ':' '\n' | grep -v -e '\.cargo' -e '\.rustup' -e '/\.venv/' \
    | paste -sd: -)
export PATH="$work/venv/bin:$clean_path"
unset CARGO_HOME RUSTUP_HOME PYTHONPATH VIRTUAL_ENV
for tool in cargo rustc maturin; do
    if command -v "$tool" >/dev/null; then
        echo "check_wheel: $tool is still on PATH ($(command -v "$tool"))" >&2
        exit 1
    fi
done

cd "$work"
python -m pip install --quiet --upgrade pip
python -m pip install --quiet "$wheel"
version=$(python -c "import mrkit; print(mrkit.__version__)")
python -c "import mrkit, sys; assert mrkit.__file__.startswith(sys.prefix), mrkit.__file__"
test "$(mrkit --version)" = "mrkit $version"
mrkit exercises > exercises.txt
tail -n 1 exercises.txt
python -m pip install --quiet "${wheel}[test,plot]"
python -c "import matplotlib, pytest, hypothesis, modern_robotics, pinocchio, toppra, ompl"
echo "check_wheel: the test and plot extras installed and import"
echo "check_wheel: $(basename "$wheel") installs and runs (mrkit $version)"
