#!/bin/sh
# `make bench`: every benchmark once, then docs/benchmarks.md and docs/bench_scaling.png are rewritten.
# Usage: bench/run_all.sh [BUILD_DIR] [--realtime-seconds S]   (BUILD_DIR default: build; its bench/ holds
# the C++ benchmarks). Takes about 5 minutes, most of it the two 60 s real-time runs.
set -e
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=build
case "$1" in ""|-*) ;; *) BUILD=$1; shift ;; esac
case "$BUILD" in /*) ;; *) BUILD=$ROOT/$BUILD ;; esac
export SAFEDOOR_SOURCE_DIR="$ROOT" SAFEDOOR_BENCH_BIN_DIR="$BUILD/bench"
exec "${BENCH_PYTHON:-$ROOT/.venv/bin/python}" "$ROOT/bench/run_all.py" "$@"
