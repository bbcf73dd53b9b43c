#!/usr/bin/env bash
# The install space as a user gets it: `catkin_make install` into .ws/install, then, in an environment that knows
# only the install space (no devel space, no source tree on ROS_PACKAGE_PATH), roslaunch demo.launch from it: the
# nodelet plugins, nodes, launch and config files, models and the demo bag must all come from the install space.
# Written as a JUnit result (RESULT_DIR/check-install_space.xml) so that catkin_test_results counts it.
set -uo pipefail
out=${1:?usage: check_install.sh RESULT_DIR}
root=$(cd "$(dirname "$0")/.." && pwd)
ws="$root/.ws"
port=${INSTALL_CHECK_PORT:-11911}
mkdir -p "$out"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
failed=0
# A subshell, so that a failing step's exit still lets this script write the JUnit result below.
(
  echo "== catkin_make install"
  catkin_make -C "$ws" install -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DPython3_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON -j2 >/dev/null || exit 10
  echo "== roslaunch semantic_places demo.launch from $ws/install"
  env -i HOME="$HOME" PATH=/usr/bin:/bin LANG=C.UTF-8 bash -c "
    source '$ws/install/setup.bash'
    pkg=\$(rospack find semantic_places)
    echo \"package found at \$pkg\"
    case \"\$pkg\" in '$ws/install'/*) ;; *) echo 'not the install space'; exit 11;; esac
    export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME='$ws/ros_home/install_check' \
           ROS_LOG_DIR='$ws/ros_home/install_check/log'
    timeout 120 roslaunch -p $port semantic_places demo.launch rate:=8 2>&1 | grep -a -e 'raw .* -> filtered' -e ERROR -e FATAL
  " || exit 12
) >"$log" 2>&1
rc=$?
grep -q -a 'raw .* % -> filtered .* %' "$log" || failed=1
[ $rc -eq 0 ] || failed=1
f="$out/check-install_space.xml"
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo "<testsuite name=\"checks.install_space\" tests=\"1\" failures=\"$failed\" errors=\"0\" skipped=\"0\">"
  echo '  <testcase classname="checks" name="install_space">'
  if [ "$failed" -ne 0 ]; then
    echo '    <failure message="install space check failed"><![CDATA['
    head -c 20000 "$log" | sed 's/]]>/]] >/g'
    echo "(exit $rc)]]></failure>"
  fi
  echo '  </testcase>'
  echo '</testsuite>'
} >"$f"
if [ "$failed" -ne 0 ]; then echo "check install_space: FAILED"; cat "$log"; else echo "check install_space: ok ($(grep -a -m1 'raw .* -> filtered' "$log"))"; fi
exit $failed
