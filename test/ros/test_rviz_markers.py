#!/usr/bin/env python3
"""rviz renders place_markers: run under xvfb-run by test/rostest/rviz_markers.test.

1. /place_markers carries a "<label> <n>%" text marker and a path whose colours are palette colours.
2. rviz with ~config: screenshots (import -window root) every 2 s until the palette colours of the markers cover
   at least ~min_class_pixels pixels; rviz must still be running then.
3. Control: rviz with the same config, the MarkerArray display disabled, as long as run 2 took plus 4 s: at most
   ~max_control_pixels pixels of those colours (the grid, TF and scan colours are not near them). Both shots must
   show the scan (its orange, 255; 80; 0 in the config), so that a blank or half-drawn window cannot pass.
The screenshots go next to the test's XML result (build/test_results/semantic_places/).
"""
import os
import sys
import time

import rospy
import rostest
from visualization_msgs.msg import Marker, MarkerArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rviz_screenshot  # noqa: E402 (test/ros is not a package)

# The palette of config/place_classifier.yaml, 8-bit sRGB (round(255 * value)).
PALETTE = {
    'corridor': (255, 217, 0),
    'doorway': (255, 0, 255),
    'room': (26, 102, 255),
}
SCAN_ORANGE = (255, 80, 0)  # the LaserScan display's colour in rviz/semantic_places.rviz
MIN_SCAN_PIXELS = 50
TOLERANCE = 40  # per channel: antialiased edges of the points and text still count, the scan orange does not


def palette_pixels(png):
    """Pixels near each palette colour in png (ImageMagick histogram: one line per distinct colour)."""
    counts = {name: 0 for name in PALETTE}
    counts['scan'] = 0
    for n, rgb in rviz_screenshot.colour_histogram(png):
        for name, ref in list(PALETTE.items()) + [('scan', SCAN_ORANGE)]:
            if rviz_screenshot.near(rgb, ref, TOLERANCE):
                counts[name] += n
    return counts


def marker_pixels(counts):
    """Pixels of the most visible class colour."""
    return max(counts[name] for name in PALETTE)


class RvizMarkers(rviz_screenshot.RvizScreenshotTest):

    TMP_PREFIX = 'rviz_markers_'

    def test_rviz_renders_place_markers(self):
        config = rospy.get_param('~config')
        min_pixels = rospy.get_param('~min_class_pixels', 50)
        max_control = rospy.get_param('~max_control_pixels', 20)

        # 1. The markers themselves (our subscription wakes the lazy publisher).
        msgs = []
        sub = rospy.Subscriber('/place_markers', MarkerArray, msgs.append)
        deadline = time.time() + 20.0
        path = None
        while time.time() < deadline and path is None:
            for m in list(msgs):
                found = [k for k in m.markers if k.ns == 'place_path' and len(k.points) >= 10]
                if found:
                    path, text = found[0], [k for k in m.markers if k.ns == 'place_label'][0]
            time.sleep(0.1)
        sub.unregister()
        self.assertIsNotNone(path, 'no /place_markers path of >= 10 points within 20 s')
        self.assertEqual(text.type, Marker.TEXT_VIEW_FACING)
        self.assertEqual(text.header.frame_id, 'base_link')
        self.assertRegex(text.text, r'^(corridor|doorway|room) \d{1,3}%$')
        self.assertEqual(path.type, Marker.POINTS)
        self.assertEqual(path.header.frame_id, 'odom')
        self.assertEqual(len(path.colors), len(path.points))
        for c in path.colors:
            rgb = tuple(int(round(255 * v)) for v in (c.r, c.g, c.b))
            self.assertIn(rgb, PALETTE.values())

        # 2. rviz with the shipped config.
        counts, shot, elapsed = self.shootUntil(
            config, 'rviz_markers.png', palette_pixels,
            lambda c: marker_pixels(c) >= min_pixels and c['scan'] >= MIN_SCAN_PIXELS, 25.0)
        rospy.loginfo('markers shot %s after %.1f s: palette pixels %s', shot, elapsed, counts)
        self.assertGreaterEqual(counts['scan'], MIN_SCAN_PIXELS, 'rviz shows no scan (%s) in %s' % (counts, shot))
        self.assertGreaterEqual(marker_pixels(counts), min_pixels,
                                'rviz shows no place_markers colours (%s) in %s' % (counts, shot))

        # 3. Control: the same config and scene without the marker display.
        control_shot = self.shootControl(config, 'rviz/MarkerArray', 'rviz_markers_control.png', elapsed + 4.0)
        control_counts = palette_pixels(control_shot)
        rospy.loginfo('control shot %s: palette pixels %s', control_shot, control_counts)
        self.assertGreaterEqual(control_counts['scan'], MIN_SCAN_PIXELS,
                                'control rviz shows no scan (%s) in %s' % (control_counts, control_shot))
        self.assertLessEqual(sum(control_counts[name] for name in PALETTE), max_control,
                             'palette colours without markers (%s) in %s' % (control_counts, control_shot))


if __name__ == '__main__':
    rospy.init_node('rviz_markers_test')
    rostest.rosrun('semantic_places', 'rviz_markers', RvizMarkers)
