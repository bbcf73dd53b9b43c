#!/usr/bin/env python3
"""rviz renders the particle cloud of SemanticLocalization: run under xvfb-run by test/rostest/rviz_localization.test.

1. /particlecloud (geometry_msgs/PoseArray, frame map, latched) carries a spread-out cloud, /amcl_pose is latched.
2. rviz with ~config: screenshots (import -window root) every 2 s until the particles' green (120; 255; 0 in the
   config) covers at least ~min_particle_pixels pixels and the map's free-cell grey (192; 192; 192 as rendered) is
   visible (so that a blank or half-drawn window cannot pass); rviz must still be running then.
3. Control: the same config with the PoseArray display disabled, as long as run 2 took plus 4 s: at most
   ~max_control_pixels green pixels, and the map still visible.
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
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped

PARTICLE_GREEN = (120, 255, 0)  # the PoseArray display's colour in rviz/localization.rviz (chartreuse)
MAP_FREE_GREY = (192, 192, 192)  # free cells of the Map display (alpha 0.7 over the background), as rendered
MIN_MAP_PIXELS = 10000
TOLERANCE = 40  # per channel: antialiased arrow edges still count, the map greys do not
HISTOGRAM_LINE = re.compile(r'^\s*(\d+):\s*\(\s*(\d+),\s*(\d+),\s*(\d+)')


def results_dir():
    for arg in sys.argv:
        if arg.startswith('--gtest_output=xml:'):
            return os.path.dirname(arg[len('--gtest_output=xml:'):])
    return tempfile.gettempdir()


def colour_pixels(png):
    """Pixels near the particle green and near the map's free grey in png (ImageMagick histogram)."""
    out = subprocess.run(['convert', png, '-alpha', 'off', '-depth', '8', '-format', '%c', 'histogram:info:-'],
                         check=True, capture_output=True, text=True).stdout
    counts = {'particles': 0, 'map': 0}
    for line in out.splitlines():
        m = HISTOGRAM_LINE.match(line)
        if not m:
            continue
        n, rgb = int(m.group(1)), tuple(int(v) for v in m.group(2, 3, 4))
        if all(abs(a - b) <= TOLERANCE for a, b in zip(rgb, PARTICLE_GREEN)):
            counts['particles'] += n
        if all(abs(a - b) <= 8 for a, b in zip(rgb, MAP_FREE_GREY)):
            counts['map'] += n
    return counts


class RvizLocalization(unittest.TestCase):

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='rviz_localization_')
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

    def test_rviz_renders_particle_cloud(self):
        config = rospy.get_param('~config')
        self.shot_name = rospy.get_param('~shot_name', 'rviz_localization')
        min_pixels = rospy.get_param('~min_particle_pixels', 200)
        max_control = rospy.get_param('~max_control_pixels', 20)

        # 1. The topics themselves.
        cloud = rospy.wait_for_message('/particlecloud', PoseArray, timeout=20.0)
        self.assertEqual(cloud.header.frame_id, 'map')
        self.assertGreater(len(cloud.poses), 50)
        xs = [p.position.x for p in cloud.poses]
        self.assertGreater(max(xs) - min(xs), 4.0, 'the cloud is not spread around the initial pose')
        pose = rospy.wait_for_message('/amcl_pose', PoseWithCovarianceStamped, timeout=5.0)
        self.assertEqual(pose.header.frame_id, 'map')

        # 2. rviz with the shipped config.
        start = time.time()
        self.startRviz(config)
        counts, shot = None, None
        while time.time() - start < 25.0:
            time.sleep(2.0)
            self.assertIsNone(self.rviz.poll(), 'rviz exited with %s' % self.rviz.returncode)
            shot = self.shoot(self.shot_name + '.png')
            counts = colour_pixels(shot)
            if counts['particles'] >= min_pixels and counts['map'] >= MIN_MAP_PIXELS:
                break
        elapsed = time.time() - start
        self.assertIsNone(self.rviz.poll(), 'rviz exited with %s' % self.rviz.returncode)
        self.stopRviz()
        rospy.loginfo('particles shot %s after %.1f s: pixels %s', shot, elapsed, counts)
        self.assertGreaterEqual(counts['map'], MIN_MAP_PIXELS, 'rviz shows no map (%s) in %s' % (counts, shot))
        self.assertGreaterEqual(counts['particles'], min_pixels,
                                'rviz shows no particle cloud (%s) in %s' % (counts, shot))

        # 3. Control: the same config and scene without the PoseArray display.
        with open(config) as f:
            text_cfg = f.read()
        control_text = re.sub(r'(Class: rviz/PoseArray\n(?:\s+.*\n)*?\s+Enabled: )true', r'\1false', text_cfg)
        self.assertNotEqual(control_text, text_cfg, 'no enabled rviz/PoseArray display in %s' % config)
        control = os.path.join(self.tmp, 'control.rviz')
        with open(control, 'w') as f:
            f.write(control_text)
        self.startRviz(control)
        time.sleep(elapsed + 4.0)
        self.assertIsNone(self.rviz.poll(), 'control rviz exited with %s' % self.rviz.returncode)
        control_shot = self.shoot(self.shot_name + '_control.png')
        self.stopRviz()
        control_counts = colour_pixels(control_shot)
        rospy.loginfo('control shot %s: pixels %s', control_shot, control_counts)
        self.assertGreaterEqual(control_counts['map'], MIN_MAP_PIXELS,
                                'control rviz shows no map (%s) in %s' % (control_counts, control_shot))
        self.assertLessEqual(control_counts['particles'], max_control,
                             'particle green without the cloud display (%s) in %s' % (control_counts, control_shot))


if __name__ == '__main__':
    rospy.init_node('rviz_localization_test')
    rostest.rosrun('semantic_places', 'rviz_localization', RvizLocalization)
