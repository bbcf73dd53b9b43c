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
import sys

import rospy
import rostest
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rviz_screenshot  # noqa: E402 (test/ros is not a package)

PARTICLE_GREEN = (120, 255, 0)  # the PoseArray display's colour in rviz/localization.rviz (chartreuse)
MAP_FREE_GREY = (192, 192, 192)  # free cells of the Map display (alpha 0.7 over the background), as rendered
MIN_MAP_PIXELS = 10000
TOLERANCE = 40  # per channel: antialiased arrow edges still count, the map greys do not


def colour_pixels(png):
    """Pixels near the particle green and near the map's free grey in png (ImageMagick histogram)."""
    counts = {'particles': 0, 'map': 0}
    for n, rgb in rviz_screenshot.colour_histogram(png):
        if rviz_screenshot.near(rgb, PARTICLE_GREEN, TOLERANCE):
            counts['particles'] += n
        if rviz_screenshot.near(rgb, MAP_FREE_GREY, 8):
            counts['map'] += n
    return counts


class RvizLocalization(rviz_screenshot.RvizScreenshotTest):

    TMP_PREFIX = 'rviz_localization_'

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
        counts, shot, elapsed = self.shootUntil(
            config, self.shot_name + '.png', colour_pixels,
            lambda c: c['particles'] >= min_pixels and c['map'] >= MIN_MAP_PIXELS, 25.0)
        rospy.loginfo('particles shot %s after %.1f s: pixels %s', shot, elapsed, counts)
        self.assertGreaterEqual(counts['map'], MIN_MAP_PIXELS, 'rviz shows no map (%s) in %s' % (counts, shot))
        self.assertGreaterEqual(counts['particles'], min_pixels,
                                'rviz shows no particle cloud (%s) in %s' % (counts, shot))

        # 3. Control: the same config and scene without the PoseArray display.
        control_shot = self.shootControl(config, 'rviz/PoseArray', self.shot_name + '_control.png', elapsed + 4.0)
        control_counts = colour_pixels(control_shot)
        rospy.loginfo('control shot %s: pixels %s', control_shot, control_counts)
        self.assertGreaterEqual(control_counts['map'], MIN_MAP_PIXELS,
                                'control rviz shows no map (%s) in %s' % (control_counts, control_shot))
        self.assertLessEqual(control_counts['particles'], max_control,
                             'particle green without the cloud display (%s) in %s' % (control_counts, control_shot))


if __name__ == '__main__':
    rospy.init_node('rviz_localization_test')
    rostest.rosrun('semantic_places', 'rviz_localization', RvizLocalization)
