#!/usr/bin/env python3
"""The whole system on a real bag in rviz on its own Xvfb: run by test/rostest/system_real_bag.test.

Skips (with the reason) when ~data ($SEMANTIC_PLACES_DATA) is empty or lacks the Intel bag and map.
1. The system's outputs on the Intel bag: /map (the labelled drawing, frame map), /particlecloud (frame map),
   /place (the classifier's labels) and /place_markers.
2. rviz with ~config (rviz/semantic_places_system.rviz), the bag playing: screenshots every 2 s until the map's free
   grey covers MIN_MAP_PIXELS and the label colours (the fusion's room fills and the classifier's place markers)
   2 x ~min_label_pixels; rviz must keep running.
3. The particle cloud, with the bag paused: a filter that has converged on the real scans is a few pixels wide under
   the mean pose's arrow at this zoom (0 green pixels in most shots), so whether a shot of a playing bag shows it
   depends on the moment. The tester pauses the bag, waits for the last scan to pass the pipeline, resets the filter
   to a wide Gaussian (the launch's initial covariance) around its estimate on /initialpose, checks the new cloud's
   spread on /particlecloud, and the same rviz must then show ~min_particle_pixels of the particle green
   (120; 255; 0). With no scans the filter does not update, so the cloud stays as published.
4. Control: the same config with the PoseArray and every MarkerArray display disabled. Still paused (the wide cloud
   on the latched topic): the map stays, the particle green goes (at most 20 pixels). Then the bag resumes and the
   place markers flow again: the label colours are at least ~min_label_pixels fewer than in step 2.
The screenshots go next to the test's XML result (build/test_results/semantic_places/).
"""
import math
import os
import subprocess
import sys
import time

import rospy
import rostest
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid
from semantic_places.msg import PlaceClassification
from std_srvs.srv import SetBool
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rviz_screenshot  # noqa: E402 (test/ros is not a package)

PARTICLE_GREEN = (120, 255, 0)  # the PoseArray display's colour in the config
MAP_FREE_GREY = (192, 192, 192)  # free cells of the Map display, as rendered
# The PlaceClassifier's place_markers palette (src/nodelets/place_classifier_nodelet.cpp): corridor, room, doorway.
LABEL_COLOURS = [(255, 217, 0), (25, 102, 255), (255, 0, 255)]
MIN_MAP_PIXELS = 10000
TOLERANCE = 40
# The wide cloud of step 3: the launch's initial covariance (system_real_bag.test), and the spread its particles must
# have on /particlecloud before the shot (a converged filter has about 0.2-0.6 m on this bag).
WIDE_VARIANCE_XY = 4.0
WIDE_VARIANCE_YAW = 1.0
MIN_WIDE_SPREAD = 1.0


def cloud_spread(cloud):
    """The root mean square distance of cloud's particles from their mean, in metres."""
    n = len(cloud.poses)
    mx = sum(p.position.x for p in cloud.poses) / n
    my = sum(p.position.y for p in cloud.poses) / n
    return math.sqrt(sum((p.position.x - mx) ** 2 + (p.position.y - my) ** 2 for p in cloud.poses) / n)


def colour_pixels(png):
    """Pixels near the particle green, the map's free grey and the label colours in png."""
    counts = {'particles': 0, 'map': 0, 'labels': 0}
    for n, rgb in rviz_screenshot.colour_histogram(png):
        if rviz_screenshot.near(rgb, PARTICLE_GREEN, TOLERANCE):
            counts['particles'] += n
        if rviz_screenshot.near(rgb, MAP_FREE_GREY, 8):
            counts['map'] += n
        if any(rviz_screenshot.near(rgb, c, TOLERANCE) for c in LABEL_COLOURS):
            counts['labels'] += n
    return counts


def start_xvfb():
    """Starts Xvfb on a display it picks itself (-displayfd: no race with other X servers on the machine, which
    xvfb-run -a has) and points DISPLAY at it; returns the process."""
    read_fd, write_fd = os.pipe()
    xvfb = subprocess.Popen(['Xvfb', '-displayfd', str(write_fd), '-screen', '0', '1280x900x24', '-nolisten', 'tcp'],
                            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        display = f.readline().strip()
    if not display:
        raise RuntimeError('Xvfb did not start (exit code %s)' % xvfb.poll())
    os.environ['DISPLAY'] = ':' + display
    return xvfb


class RvizRealBag(rviz_screenshot.RvizScreenshotTest):

    TMP_PREFIX = 'rviz_real_bag_'

    @classmethod
    def setUpClass(cls):
        cls.xvfb = start_xvfb()

    @classmethod
    def tearDownClass(cls):
        cls.xvfb.terminate()
        cls.xvfb.wait(10)

    def test_real_bag_shows_map_labels_and_particles(self):
        data = rospy.get_param('~data', '')
        bag = os.path.join(data, 'scans', 'intel.bag')
        map_yaml = os.path.join(data, 'maps', 'ipa_vrf_intel', 'map.yaml')
        if not data or not os.path.exists(bag) or not os.path.exists(map_yaml):
            reason = ('SKIPPED: SEMANTIC_PLACES_DATA is not set or lacks scans/intel.bag and maps/ipa_vrf_intel: '
                      'the real-bag system test needs the shared data')
            rospy.logwarn(reason)
            print(reason)
            self.skipTest(reason)
        config = rospy.get_param('~config')
        min_particles = rospy.get_param('~min_particle_pixels', 300)
        min_labels = rospy.get_param('~min_label_pixels', 100)

        # 1. The outputs.
        grid = rospy.wait_for_message('/map', OccupancyGrid, timeout=20.0)
        self.assertEqual(grid.header.frame_id, 'map')
        self.assertAlmostEqual(grid.info.resolution, 0.043, places=3)
        cloud = rospy.wait_for_message('/particlecloud', PoseArray, timeout=20.0)
        self.assertEqual(cloud.header.frame_id, 'map')
        self.assertGreater(len(cloud.poses), 50)
        place = rospy.wait_for_message('/place', PlaceClassification, timeout=20.0)
        self.assertEqual(sorted(place.class_names), ['corridor', 'doorway', 'room'])
        self.assertGreaterEqual(place.raw_label, 0)

        # 2. rviz with the shipped config, the bag playing: the map and the label colours.
        self.startRviz(config)
        counts, shot, elapsed = self.shootRunning(
            'system_real_bag.png', colour_pixels,
            lambda c: c['map'] >= MIN_MAP_PIXELS and c['labels'] >= 2 * min_labels, 24.0)
        rospy.loginfo('real bag shot %s after %.1f s: pixels %s', shot, elapsed, counts)
        self.assertGreaterEqual(counts['map'], MIN_MAP_PIXELS, 'rviz shows no map (%s) in %s' % (counts, shot))
        self.assertGreaterEqual(counts['labels'], 2 * min_labels, 'rviz shows no labels (%s) in %s' % (counts, shot))

        # 3. The particle cloud, the bag paused and the filter reset wide.
        spread = self.pauseAndWidenCloud()
        time.sleep(2.0)  # rviz draws the new cloud
        self.assertIsNone(self.rviz.poll(), 'rviz exited with %s' % self.rviz.returncode)
        cloud_shot = self.shoot('system_real_bag_cloud.png')
        self.stopRviz()
        cloud_counts = colour_pixels(cloud_shot)
        rospy.loginfo('cloud shot %s (spread %.2f m): pixels %s', cloud_shot, spread, cloud_counts)
        self.assertGreaterEqual(cloud_counts['particles'], min_particles,
                                'rviz shows no particle cloud (%s, spread %.2f m) in %s' %
                                (cloud_counts, spread, cloud_shot))

        # 4. Control: no PoseArray, no MarkerArray displays; first paused (the wide cloud), then playing (labels).
        with open(config) as f:
            text = f.read()
        control_text = rviz_screenshot.disable_display(rviz_screenshot.disable_display(text, 'rviz/PoseArray'),
                                                       'rviz/MarkerArray')
        self.assertNotEqual(control_text, text)
        control = os.path.join(self.tmp, 'control.rviz')
        with open(control, 'w') as f:
            f.write(control_text)
        self.startRviz(control)
        time.sleep(min(elapsed, 10.0) + 2.0)
        self.assertIsNone(self.rviz.poll(), 'control rviz exited with %s' % self.rviz.returncode)
        paused_shot = self.shoot('system_real_bag_control_cloud.png')
        paused_counts = colour_pixels(paused_shot)
        rospy.loginfo('control shot %s (paused): pixels %s', paused_shot, paused_counts)
        self.assertGreaterEqual(paused_counts['map'], MIN_MAP_PIXELS,
                                'control rviz shows no map (%s) in %s' % (paused_counts, paused_shot))
        self.assertLessEqual(paused_counts['particles'], 20,
                             'particle green without the cloud display (%s) in %s' % (paused_counts, paused_shot))

        self.pausePlayback(False)
        rospy.wait_for_message('/place_markers', MarkerArray, timeout=20.0)
        time.sleep(2.0)
        self.assertIsNone(self.rviz.poll(), 'control rviz exited with %s' % self.rviz.returncode)
        control_shot = self.shoot('system_real_bag_control.png')
        self.stopRviz()
        control_counts = colour_pixels(control_shot)
        rospy.loginfo('control shot %s (playing): pixels %s', control_shot, control_counts)
        self.assertGreaterEqual(counts['labels'] - control_counts['labels'], min_labels,
                                'place label colours: %d pixels with the markers (%s), %d without (%s)' %
                                (counts['labels'], shot, control_counts['labels'], control_shot))

    def pausePlayback(self, pause):
        """Pauses (True) or resumes (False) rosbag play through its pause_playback service."""
        rospy.wait_for_service('/play/pause_playback', timeout=10.0)
        response = rospy.ServiceProxy('/play/pause_playback', SetBool)(pause)
        self.assertTrue(response.success, 'rosbag play refused pause=%s: %s' % (pause, response.message))

    def pauseAndWidenCloud(self):
        """Pauses the bag, lets the last scan through, resets the filter to a wide Gaussian around its estimate and
        returns the spread (m) of the cloud it then publishes, which must be at least MIN_WIDE_SPREAD."""
        self.pausePlayback(True)
        time.sleep(2.0)  # a scan already played goes through the features, the classifier and the filter
        estimate = rospy.wait_for_message('/amcl_pose', PoseWithCovarianceStamped, timeout=10.0)  # latched
        wide = PoseWithCovarianceStamped()
        wide.header.frame_id = 'map'
        wide.pose.pose = estimate.pose.pose
        wide.pose.covariance[0] = wide.pose.covariance[7] = WIDE_VARIANCE_XY
        wide.pose.covariance[35] = WIDE_VARIANCE_YAW
        clouds = []
        sub = rospy.Subscriber('/particlecloud', PoseArray, clouds.append)
        # Latched: the localizer gets the one message however long the connection takes.
        self.initial_pose_pub = rospy.Publisher('/initialpose', PoseWithCovarianceStamped, queue_size=1, latch=True)
        self.initial_pose_pub.publish(wide)
        deadline = time.time() + 10.0
        while time.time() < deadline and not (clouds and cloud_spread(clouds[-1]) >= MIN_WIDE_SPREAD):
            time.sleep(0.1)
        sub.unregister()
        self.assertTrue(clouds, 'no /particlecloud after /initialpose')
        spread = cloud_spread(clouds[-1])
        self.assertGreaterEqual(spread, MIN_WIDE_SPREAD, 'the cloud after /initialpose is %.2f m wide' % spread)
        return spread

if __name__ == '__main__':
    rospy.init_node('rviz_real_bag_test')
    rostest.rosrun('semantic_places', 'system_real_bag', RvizRealBag)
