#!/usr/bin/env python3
"""The localizer applied the fusion's semantic grid: run by test/rostest/fused_localization.test.

The fusion publishes /semantic_grid (semantic_places/SemanticGrid), and the localizer (~semantic_source fusion)
publishes the grid it applied on ~semantic_grid (nav_msgs/OccupancyGrid: the most probable model class per cell, -1
where uniform) with some cells labelled. Within ~timeout seconds (wall). Only messages of Debian's Python packages
are decoded (the package's own Python messages are not on the test environment's path): /semantic_grid is checked
by its type through rospy.AnyMsg; its content is covered by test_fused_semantic_grid.
"""
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid


class FusedGridApplied(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.grid_type = None
        self.applied = None
        rospy.Subscriber('/semantic_grid', rospy.AnyMsg, self.on_grid, queue_size=1)
        rospy.Subscriber('/semantic_localization/semantic_grid', OccupancyGrid, self.on_applied, queue_size=1)

    def on_grid(self, msg):
        with self.lock:
            self.grid_type = msg._connection_header.get('type')

    def on_applied(self, msg):
        with self.lock:
            if any(v >= 0 for v in msg.data):
                self.applied = msg

    def test_grid_published_and_applied(self):
        timeout = rospy.get_param('~timeout', 50.0)
        deadline = time.time() + timeout
        while time.time() < deadline and (self.grid_type is None or self.applied is None):
            time.sleep(0.2)
        self.assertEqual(self.grid_type, 'semantic_places/SemanticGrid', 'no /semantic_grid after %.0f s' % timeout)
        self.assertIsNotNone(self.applied, 'the localizer published no applied grid with a labelled cell')
        a = self.applied
        self.assertEqual(len(a.data), a.info.width * a.info.height)
        self.assertEqual(a.header.frame_id, 'map')
        # laser_360's classes: corridor (0), doorway (1), room (2)
        self.assertTrue(all(-1 <= v <= 2 for v in a.data))


if __name__ == '__main__':
    rospy.init_node('fused_grid_applied')
    rostest.rosrun('semantic_places', 'fused_grid_applied', FusedGridApplied)
