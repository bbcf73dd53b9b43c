#!/usr/bin/env bash
# Runs the core unit tests built with ASan + UBSan (fuzz/CMakeLists.txt, target sanitize_tests) and writes their
# gtest JUnit files to RESULT_DIR, so that catkin_test_results counts them next to the normal build's results.
#   usage: run_sanitized_tests.sh BUILD_DIR RESULT_DIR
set -uo pipefail
build=${1:?usage: run_sanitized_tests.sh BUILD_DIR RESULT_DIR}
out=${2:?result dir}
build=$(cd "$build" && pwd)
mkdir -p "$out" "$build/logs"
status=0
mapfile -t tests < <(cd "$build" && ls san_test_* 2>/dev/null | sort)
if [ ${#tests[@]} -eq 0 ]; then
  echo "run_sanitized_tests: no san_test_* in $build (make sanitize builds them)" >&2
  exit 2
fi
for t in "${tests[@]}"; do
  start=$(date +%s)
  (cd "$build" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    "./$t" --gtest_output="xml:$out/$t.xml") >"$build/logs/$t.log" 2>&1
  rc=$?
  if [ $rc -ne 0 ]; then
    echo "sanitize $t: FAILED (exit $rc, $(( $(date +%s) - start )) s, log $build/logs/$t.log)"
    grep -E 'ERROR: (Address|Leak)Sanitizer|runtime error|FAILED' "$build/logs/$t.log" | head -n 20
    # A sanitizer abort leaves no gtest XML: write one so the failure is counted.
    if ! grep -q '<testsuites' "$out/$t.xml" 2>/dev/null || grep -q 'Sanitizer' "$build/logs/$t.log"; then
      {
        echo '<?xml version="1.0" encoding="UTF-8"?>'
        echo "<testsuite name=\"sanitize.$t\" tests=\"1\" failures=\"1\" errors=\"0\" skipped=\"0\">"
        echo "  <testcase classname=\"sanitize\" name=\"$t\"><failure message=\"exit $rc\"><![CDATA["
        tail -c 20000 "$build/logs/$t.log" | sed 's/]]>/]] >/g'
        echo "]]></failure></testcase>"
        echo "</testsuite>"
      } >"$out/$t-sanitizer.xml"
    fi
    status=1
  else
    echo "sanitize $t: ok ($(( $(date +%s) - start )) s)"
  fi
done
exit $status
