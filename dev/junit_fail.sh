#!/usr/bin/env bash
# Writes one failed JUnit test case DIR/check-NAME.xml with MESSAGE, so that a step of `make test` that could not
# run at all (e.g. the fuzz or sanitizer build failed) counts as a failure in catkin_test_results instead of
# silently producing no result.
set -euo pipefail
name=${1:?usage: junit_fail.sh NAME DIR MESSAGE}
dir=${2:?usage: junit_fail.sh NAME DIR MESSAGE}
msg=${3:-failed}
mkdir -p "$dir"
esc=$(printf '%s' "$msg" | sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g' -e 's/"/\&quot;/g')
cat >"$dir/check-$name.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="checks.$name" tests="1" failures="1" errors="0" skipped="0">
  <testcase classname="checks" name="$name"><failure message="$esc"/></testcase>
</testsuite>
XML
echo "check $name: FAILED ($msg)"
