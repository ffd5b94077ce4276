#!/usr/bin/env bash
# Check python/denavit/_core.pyi against the compiled module (needs mypy: pip install mypy).
# pyo3 classes are "disjoint bases" (PEP 800); that marker is not written in the stub.
set -euo pipefail
cd "$(dirname "$0")/../.."
exec python -m mypy.stubtest denavit._core --allowlist tests/python/stubtest_allowlist.txt --ignore-disjoint-bases "$@"
