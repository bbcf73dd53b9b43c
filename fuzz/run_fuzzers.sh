#!/usr/bin/env bash
# Runs every libFuzzer harness built in BUILD_DIR for a share of TOTAL_SECONDS, starting from its committed corpus
# fuzz/corpus/<harness>/ (read only: new inputs go to BUILD_DIR/work/<harness>/), and writes one JUnit result per
# harness to RESULT_DIR so that catkin_test_results counts it. A crash, leak, timeout (a hang), out-of-memory or
# sanitizer report fails the harness; the reproducer is in BUILD_DIR/artifacts/<harness>/.
#   usage: run_fuzzers.sh BUILD_DIR RESULT_DIR TOTAL_SECONDS [HARNESS...]
set -uo pipefail
build=${1:?usage: run_fuzzers.sh BUILD_DIR RESULT_DIR TOTAL_SECONDS [HARNESS...]}
out=${2:?result dir}
build=$(cd "$build" && pwd)
total=${3:?total seconds}
shift 3
root=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
if [ $# -gt 0 ]; then
  harnesses=("$@")
else
  mapfile -t harnesses < <(cd "$build" && ls fuzz_* 2>/dev/null | sort)
fi
if [ ${#harnesses[@]} -eq 0 ]; then
  echo "run_fuzzers: no harness in $build (make fuzz-build first)" >&2
  exit 2
fi
per=$(( total / ${#harnesses[@]} ))
[ "$per" -lt 1 ] && per=1
status=0
for h in "${harnesses[@]}"; do
  corpus="$root/corpus/$h"
  work="$build/work/$h"
  art="$build/artifacts/$h"
  log="$build/logs/$h.log"
  mkdir -p "$work" "$art" "$(dirname "$log")"
  if [ ! -x "$build/$h" ] || [ ! -d "$corpus" ]; then
    echo "fuzz $h: missing binary or corpus $corpus" >"$log"; rc=2; elapsed=0
  else
    echo "fuzz $h: ${per} s from $corpus"
    start=$(date +%s)
    # -timeout: one input taking > 10 s is a hang; -rss_limit_mb: more than 2.5 GB is an out-of-memory finding.
    (cd "$build" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "./$h" -max_total_time="$per" -timeout=10 -rss_limit_mb=2560 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$art/" "$work" "$corpus") >"$log" 2>&1
    rc=$?
    elapsed=$(( $(date +%s) - start ))
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  cov=$(grep -oE 'DONE +cov: [0-9]+ ft: [0-9]+' "$log" | tail -n 1 | grep -oE 'cov: [0-9]+ ft: [0-9]+')
  f="$out/fuzz-$h.xml"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<testsuite name=\"fuzz.$h\" tests=\"1\" failures=\"$([ $rc -eq 0 ] && echo 0 || echo 1)\" errors=\"0\" skipped=\"0\" time=\"$elapsed\">"
    echo "  <testcase classname=\"fuzz\" name=\"$h\" time=\"$elapsed\">"
    echo "    <system-out>executions: ${execs:-0}, ${cov:-no coverage figure}, ${elapsed} s</system-out>"
    if [ $rc -ne 0 ]; then
      echo "    <failure message=\"$h exited with $rc\"><![CDATA["
      tail -c 20000 "$log" | sed 's/]]>/]] >/g'
      echo "]]></failure>"
    fi
    echo "  </testcase>"
    echo "</testsuite>"
  } >"$f"
  if [ $rc -ne 0 ]; then
    echo "fuzz $h: FAILED (exit $rc, log $log, artifacts in $art)"; tail -n 40 "$log"; status=1
  else
    echo "fuzz $h: ok, ${execs:-0} executions, ${cov:-?}, ${elapsed} s"
  fi
done
exit $status
