#!/usr/bin/env bash
# Static checks of the package, each written as a JUnit result so that catkin_test_results counts it:
#  - catkin_lint -W2 --strict
#  - clang-format-14 --dry-run --Werror on every C++ file
#  - the core libraries are free of ROS: no ROS header in include/semantic_places/core or src/core, and none of the
#    built ROS-free libraries (core, doors, fused_grid, fusion, localization, polygon_labels, pose_clusters,
#    segmentation, time_jumps, vision) links a ROS library (debian_ros_notes.md, section 4).
set -uo pipefail
out=${1:?usage: run_checks.sh RESULT_DIR}
root=$(cd "$(dirname "$0")/.." && pwd)
ws="$root/.ws"
mkdir -p "$out"
status=0

xml_escape() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g'; }

# junit NAME OK(0|1) MESSAGE-FILE
junit() {
  local name=$1 failed=$2 msgfile=$3 f="$out/check-$1.xml"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<testsuite name=\"checks.$name\" tests=\"1\" failures=\"$failed\" errors=\"0\" skipped=\"0\">"
    echo "  <testcase classname=\"checks\" name=\"$name\">"
    if [ "$failed" -ne 0 ]; then
      echo "    <failure message=\"$name failed\"><![CDATA["
      head -c 20000 "$msgfile" | sed 's/]]>/]] >/g'
      echo "]]></failure>"
    fi
    echo "  </testcase>"
    echo "</testsuite>"
  } >"$f"
  if [ "$failed" -ne 0 ]; then
    echo "check $name: FAILED"; head -n 40 "$msgfile"; status=1
  else
    echo "check $name: ok"
  fi
}

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# 1. catkin_lint. Offline it cannot reach rosdep; that notice is not a problem of the package.
catkin_lint -W2 --strict "$ws/src/semantic_places" >"$tmp/lint" 2>&1
rc=$?
junit catkin_lint $([ $rc -eq 0 ] && echo 0 || echo 1) "$tmp/lint"

# 2. Formatting.
mapfile -t cxx < <(cd "$root" && git ls-files -co --exclude-standard -- '*.cpp' '*.h' '*.hpp' 2>/dev/null || find include src test -name '*.cpp' -o -name '*.h')
(cd "$root" && clang-format-14 --dry-run --Werror "${cxx[@]}") >"$tmp/fmt" 2>&1
rc=$?
junit clang_format $([ $rc -eq 0 ] && echo 0 || echo 1) "$tmp/fmt"

# 3. No ROS in the core.
pattern='#include *[<"](ros|nodelet|pluginlib|tf2_ros|rosbag|image_transport|cv_bridge|pcl_conversions|dynamic_reconfigure|mrpt/ros1bridge|[a-z_]+_msgs)/'
(cd "$root" && grep -rnE "$pattern" include/semantic_places/core src/core) >"$tmp/core" 2>&1
if [ -s "$tmp/core" ]; then failed=1; else failed=0; fi
# Every ROS-free library of the core (one per area: its sources are in src/core, its headers in core/).
for name in core doors fused_grid fusion localization polygon_labels pose_clusters segmentation time_jumps vision; do
  lib="$ws/devel/lib/libsemantic_places_$name.so"
  if [ -f "$lib" ]; then
    ldd "$lib" | grep -iE 'ros|catkin|console_bridge' | sed "s|^|$lib: |" >>"$tmp/core" && failed=1
  else
    echo "missing $lib (build first)" >>"$tmp/core"; failed=1
  fi
done
junit core_is_ros_free $failed "$tmp/core"

exit $status
