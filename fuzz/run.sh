#!/usr/bin/env bash
# Bounded coverage-guided fuzzing on the stable toolchain: libFuzzer (libfuzzer-sys) with
# SanitizerCoverage enabled through stable -C flags (no nightly, no cargo-fuzz needed).
# Usage: fuzz/run.sh [seconds per target, default 60] [targets...]
# New inputs go to fuzz/artifacts/<target>/corpus (not committed); crashes to
# fuzz/artifacts/<target>/crash-*; the committed seeds in fuzz/corpus/<target> are only read.
set -euo pipefail
cd "$(dirname "$0")"
secs=${1:-60}
shift || true
targets=${*:-"urdf dh_toml dh_json model_bytes urdf_export"}
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
 -Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
 -Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing -Cdebug-assertions -Coverflow-checks"
triple=$(rustc -vV | sed -n "s/^host: //p")
# --target keeps RUSTFLAGS off build scripts and proc macros (they must not be instrumented).
cargo build --release --quiet --target-dir target --target "$triple"
status=0
for t in $targets; do
  mkdir -p artifacts/$t/corpus
  echo "== fuzz target $t for ${secs}s"
  # -rss_limit_mb keeps a runaway allocation a reported crash, not a killed CI machine.
  if ! ./target/$triple/release/$t artifacts/$t/corpus corpus/$t -max_total_time="$secs" -max_len=65536 \
      -rss_limit_mb=2048 -timeout=10 -artifact_prefix=artifacts/$t/ -print_final_stats=1 2>artifacts/$t/log; then
    status=1
    echo "!! $t found a crash:"; ls artifacts/$t/crash-* artifacts/$t/oom-* artifacts/$t/timeout-* 2>/dev/null || true
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb|Done [0-9]+ runs" artifacts/$t/log || tail -5 artifacts/$t/log
done
exit $status
