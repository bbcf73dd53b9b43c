#!/usr/bin/env python3
"""rviz renders the semantic map: run under xvfb-run by test/rostest/semantic_map_rviz.test.

1. /labels carries, for at least one room, a text marker "<class> <n>%" and an outline in that class's colour (a
   colour, not a grey or white, which the map itself is drawn in); the latest message's colours are counted.
2. rviz with ~config: screenshots (import -window root) every 2 s until the colours of the labelled classes (outline
   and text are drawn opaque) cover at least ~min_class_pixels pixels; rviz must still be running then.
3. Control: rviz with the same config, the MarkerArray display disabled, as long as run 2 took plus 4 s: the label
   colours must cover at least ~min_class_pixels fewer pixels there (the layers and the map stay on in both).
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

TOLERANCE = 40  # per channel


def colour_pixels(png, colours):
    """Pixels within TOLERANCE of any of colours (ImageMagick histogram: one line per distinct colour)."""
    total = 0
    for n, rgb in rviz_screenshot.colour_histogram(png):
        if any(rviz_screenshot.near(rgb, ref, TOLERANCE) for ref in colours):
            total += n
    return total


class SemanticMapRviz(rviz_screenshot.RvizScreenshotTest):

    TMP_PREFIX = 'semantic_map_rviz_'

    def test_rviz_renders_room_labels(self):
        config = rospy.get_param('~config')
        min_pixels = rospy.get_param('~min_class_pixels', 100)

        # 1. A labelled room in /labels. Labels change as evidence arrives (the bag keeps playing), so the colours
        #    counted below are those of the latest message, not of the first.
        latest = []
        sub = rospy.Subscriber('/labels', MarkerArray, latest.append)

        def label_colours():
            found = set()
            for m in latest[-1:]:
                texts = {k.id: k for k in m.markers if k.ns == 'text' and k.text != 'unknown'}
                for k in m.markers:
                    if k.ns == 'outline' and k.id in texts:
                        self.assertEqual(k.type, Marker.LINE_STRIP)
                        self.assertEqual(k.header.frame_id, 'map')
                        self.assertRegex(texts[k.id].text, r'^[a-z_]+ \d{1,3}%$')
                        rgb = tuple(int(round(255 * v)) for v in (k.color.r, k.color.g, k.color.b))
                        # Grey and white classes (stairs, printer, ...) look like the map's own cells: not counted.
                        if max(rgb) - min(rgb) > 60:
                            found.add(rgb)
            return found

        deadline = time.time() + 30.0
        while time.time() < deadline and not label_colours():
            time.sleep(0.2)
        self.assertTrue(label_colours(), 'no room labelled with a coloured class in /labels within 30 s')

        # 2. rviz with the shipped config.
        used = {}

        def count_now(png):
            used['colours'] = label_colours()
            return colour_pixels(png, used['colours'])

        count, shot, elapsed = self.shootUntil(config, 'semantic_map_rviz.png', count_now,
                                               lambda c: c >= 2 * min_pixels, 20.0)
        colours = used['colours']
        sub.unregister()
        rospy.loginfo('labels shot %s after %.1f s: %d pixels of %s', shot, elapsed, count, sorted(colours))

        # 3. Control: the same config without the marker display.
        control_shot = self.shootControl(config, 'rviz/MarkerArray', 'semantic_map_rviz_control.png', elapsed + 4.0)
        control_count = colour_pixels(control_shot, colours)
        rospy.loginfo('control shot %s: %d pixels', control_shot, control_count)
        self.assertGreaterEqual(count - control_count, min_pixels,
                                'label colours %s: %d pixels with the markers (%s), %d without (%s)' %
                                (sorted(colours), count, shot, control_count, control_shot))


if __name__ == '__main__':
    rospy.init_node('semantic_map_rviz_test')
    rostest.rosrun('semantic_places', 'semantic_map_rviz', SemanticMapRviz)
