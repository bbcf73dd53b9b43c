#!/usr/bin/env python3
"""rviz renders the semantic map: run under xvfb-run by test/rostest/semantic_map_rviz.test.

1. /labels carries, for at least one room, a text marker "<class> <n>%" and an outline in that class's colour.
2. rviz with ~config: screenshots (import -window root) every 2 s until the colours of the labelled classes (outline
   and text are drawn opaque) cover at least ~min_class_pixels pixels; rviz must still be running then.
3. Control: rviz with the same config, the MarkerArray display disabled, as long as run 2 took plus 4 s: the label
   colours must cover at least ~min_class_pixels fewer pixels there (the layers and the map stay on in both).
The screenshots go next to the test's XML result (build/test_results/semantic_places/).
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
from visualization_msgs.msg import Marker, MarkerArray

TOLERANCE = 40  # per channel
HISTOGRAM_LINE = re.compile(r'^\s*(\d+):\s*\(\s*(\d+),\s*(\d+),\s*(\d+)')


def results_dir():
    for arg in sys.argv:
        if arg.startswith('--gtest_output=xml:'):
            return os.path.dirname(arg[len('--gtest_output=xml:'):])
    return tempfile.gettempdir()


def colour_pixels(png, colours):
    """Pixels within TOLERANCE of any of colours (ImageMagick histogram: one line per distinct colour)."""
    out = subprocess.run(['convert', png, '-alpha', 'off', '-depth', '8', '-format', '%c', 'histogram:info:-'],
                         check=True, capture_output=True, text=True).stdout
    total = 0
    for line in out.splitlines():
        m = HISTOGRAM_LINE.match(line)
        if not m:
            continue
        n, rgb = int(m.group(1)), tuple(int(v) for v in m.group(2, 3, 4))
        if any(all(abs(a - b) <= TOLERANCE for a, b in zip(rgb, ref)) for ref in colours):
            total += n
    return total


class SemanticMapRviz(unittest.TestCase):

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='semantic_map_rviz_')
        self.out = results_dir()
        os.makedirs(self.out, exist_ok=True)
        self.rviz = None

    def tearDown(self):
        self.stopRviz()
        shutil.rmtree(self.tmp, ignore_errors=True)

    def startRviz(self, config):
        env = dict(os.environ, HOME=self.tmp)  # rviz keeps its settings in ~/.rviz: not in the user's home
        log = open(os.path.join(self.tmp, 'rviz.log'), 'ab')
        self.rviz = subprocess.Popen(['rviz', '-d', config], env=env, stdout=log, stderr=subprocess.STDOUT)

    def stopRviz(self):
        if self.rviz is not None and self.rviz.poll() is None:
            self.rviz.terminate()
            try:
                self.rviz.wait(5.0)
            except subprocess.TimeoutExpired:
                self.rviz.kill()
                self.rviz.wait()
        self.rviz = None

    def shoot(self, name):
        path = os.path.join(self.out, name)
        subprocess.run(['import', '-window', 'root', path], check=True, timeout=10)
        return path

    def test_rviz_renders_room_labels(self):
        config = rospy.get_param('~config')
        min_pixels = rospy.get_param('~min_class_pixels', 100)

        # 1. A labelled room in /labels.
        msgs = []
        sub = rospy.Subscriber('/labels', MarkerArray, msgs.append)
        deadline = time.time() + 30.0
        colours = set()
        while time.time() < deadline and not colours:
            for m in list(msgs):
                texts = {k.id: k for k in m.markers if k.ns == 'text' and k.text != 'unknown'}
                for k in m.markers:
                    if k.ns == 'outline' and k.id in texts:
                        self.assertEqual(k.type, Marker.LINE_STRIP)
                        self.assertEqual(k.header.frame_id, 'map')
                        self.assertRegex(texts[k.id].text, r'^[a-z_]+ \d{1,3}%$')
                        colours.add(tuple(int(round(255 * v)) for v in (k.color.r, k.color.g, k.color.b)))
            time.sleep(0.2)
        sub.unregister()
        self.assertTrue(colours, 'no labelled room with an outline in /labels within 30 s')

        # 2. rviz with the shipped config.
        start = time.time()
        self.startRviz(config)
        count, shot = 0, None
        while time.time() - start < 20.0:
            time.sleep(2.0)
            self.assertIsNone(self.rviz.poll(), 'rviz exited with %s' % self.rviz.returncode)
            shot = self.shoot('semantic_map_rviz.png')
            count = colour_pixels(shot, colours)
            if count >= 2 * min_pixels:
                break
        elapsed = time.time() - start
        self.assertIsNone(self.rviz.poll(), 'rviz exited with %s' % self.rviz.returncode)
        self.stopRviz()
        rospy.loginfo('labels shot %s after %.1f s: %d pixels of %s', shot, elapsed, count, sorted(colours))

        # 3. Control: the same config without the marker display.
        with open(config) as f:
            text_cfg = f.read()
        control_text = re.sub(r'(Class: rviz/MarkerArray\n(?:\s+.*\n)*?\s+Enabled: )true', r'\1false', text_cfg)
        self.assertNotEqual(control_text, text_cfg, 'no enabled rviz/MarkerArray display in %s' % config)
        control = os.path.join(self.tmp, 'control.rviz')
        with open(control, 'w') as f:
            f.write(control_text)
        self.startRviz(control)
        time.sleep(elapsed + 4.0)
        self.assertIsNone(self.rviz.poll(), 'control rviz exited with %s' % self.rviz.returncode)
        control_shot = self.shoot('semantic_map_rviz_control.png')
        self.stopRviz()
        control_count = colour_pixels(control_shot, colours)
        rospy.loginfo('control shot %s: %d pixels', control_shot, control_count)
        self.assertGreaterEqual(count - control_count, min_pixels,
                                'label colours %s: %d pixels with the markers (%s), %d without (%s)' %
                                (sorted(colours), count, shot, control_count, control_shot))


if __name__ == '__main__':
    rospy.init_node('semantic_map_rviz_test')
    rostest.rosrun('semantic_places', 'semantic_map_rviz', SemanticMapRviz)
