#!/usr/bin/env bash
# CI step of the Python package: the abi3 wheel built once (`maturin build --release`, kept in
# $CARGO_TARGET_DIR/wheels/ as the artefact), installed into a fresh virtual environment
# with the test dependencies from the package registry, then pytest against the installed
# wheel. Fails on any error, and when pytest collects no test (its exit status 5). Among the
# tests: the ANFIS exports against pyfuzzylite (tests/test_anfis.py: a trained model's FLL
# evaluated by pyfuzzylite equals its prediction to 1e-12), `run.mcap` read by `mcap` with
# `mcap-ros2-support` and by `rosbags` (tests/test_mcap.py: every value equal to timeseries.csv),
# and `fractrack node` talking to Cyclone DDS's Python binding (tests/test_ros2_node.py: the
# Lyapunov law, a tracker config against the package's own tracker, a fault's /diagnostics
# report; in a network namespace of its own: `unshare -rn`; skipped, saying so, where that is
# not permitted).
#
#   bash crates/python/ci.sh          # from anywhere; FRACTRACK_VENV=DIR to place the test
#                                     # venv (cleared first)
#
# Two environments: a build one with maturin only (kept between runs), and the test one,
# cleared every run, that holds the wheel and what the tests need but no maturin and no
# editable install: the tests see the package as a user who installs the wheel does.
#
# Measured on the 2-core machine under load, dependencies already built, the extension's
# crate rebuilt, warm pip cache: the former step (`maturin develop --release` into one venv,
# pytest on the editable install) 81 s: registry installs ~20 s, build 43 s, pytest 15 s;
# this one 77 s: wheel 37 s, fresh venv with the wheel and the test packages 27 s, pytest 9 s.
# From a cold target directory the former step took 594 s (270 s of them the build).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
venv="${FRACTRACK_VENV:-$CARGO_TARGET_DIR/python-venv}"
build_venv="$CARGO_TARGET_DIR/python-build-venv"
wheels="$CARGO_TARGET_DIR/wheels"
python="${PYTHON:-python3}"
t0=$(date +%s)

echo "== python: maturin build --release (the abi3 wheel, into $wheels)"
"$python" -m venv "$build_venv"
"$build_venv/bin/python" -m pip install --quiet --upgrade pip "maturin>=1.5,<2"
rm -f "$wheels"/fractrack-*.whl
start=$(date +%s)
(cd "$here" && "$build_venv/bin/maturin" build --release --locked --quiet --out "$wheels" \
    --interpreter "$build_venv/bin/python")
shopt -s nullglob
built=("$wheels"/fractrack-*-abi3-*.whl)
shopt -u nullglob
if [ "${#built[@]}" -ne 1 ]; then
    echo "expected one abi3 wheel in $wheels, found: ${built[*]:-none}" >&2
    exit 1
fi
wheel="${built[0]}"
echo "   $(basename "$wheel") built in $(( $(date +%s) - start )) s"

echo "== python: a fresh venv $venv, the wheel and the test dependencies"
start=$(date +%s)
"$python" -m venv --clear "$venv"
# shellcheck disable=SC1091
source "$venv/bin/activate"
python -m pip install --quiet --upgrade pip
python -m pip install --quiet "$wheel[pandas]" pytest "dask[distributed]" \
    scikit-fuzzy pyfuzzylite differint control matplotlib mcap mcap-ros2-support rosbags \
    cyclonedds
python -m pip check
installed=$(cd / && python -c 'import fractrack, os; print(os.path.dirname(fractrack.__file__))')
case "$installed" in
    "$venv"/*) echo "   fractrack from $installed" ;;
    *) echo "fractrack is imported from $installed, not from the wheel in $venv" >&2; exit 1 ;;
esac
echo "   installed in $(( $(date +%s) - start )) s"

# the CLI binary the equality test compares with (a release build, as the rest of CI)
cargo build --release --locked --bin fractrack --manifest-path "$root/Cargo.toml" --quiet

echo "== python: pytest (against the installed wheel)"
start=$(date +%s)
set +e
(cd "$here" && FRACTRACK_REQUIRE_REFERENCES=1 python -m pytest -q tests)
status=$?
set -e
echo "   pytest in $(( $(date +%s) - start )) s; the Python step in $(( $(date +%s) - t0 )) s"
if [ "$status" -eq 5 ]; then
    echo "pytest collected no test" >&2
    exit 1
fi
exit "$status"
