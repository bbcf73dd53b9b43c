#!/usr/bin/env python3
"""The localizer applied the fusion's semantic grid: run by test/rostest/fused_localization.test.

The fusion publishes /semantic_grid (semantic_places/SemanticGrid) with observed rooms whose BetP rows sum to 1, and
the localizer (~semantic_source fusion) publishes the grid it applied on ~semantic_grid (nav_msgs/OccupancyGrid:
the most probable model class per cell, -1 where uniform), with some cells labelled. Within ~timeout seconds (wall).
"""
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from semantic_places.msg import SemanticGrid


class FusedGridApplied(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.grid = None
        self.applied = None
        rospy.Subscriber('/semantic_grid', SemanticGrid, self.on_grid, queue_size=1)
        rospy.Subscriber('/semantic_localization/semantic_grid', OccupancyGrid, self.on_applied, queue_size=1)

    def on_grid(self, msg):
        with self.lock:
            if sum(msg.observed) > 0:
                self.grid = msg

    def on_applied(self, msg):
        with self.lock:
            if any(v >= 0 for v in msg.data):
                self.applied = msg

    def test_grid_published_and_applied(self):
        timeout = rospy.get_param('~timeout', 50.0)
        deadline = time.time() + timeout
        while time.time() < deadline and (self.grid is None or self.applied is None):
            time.sleep(0.2)
        self.assertIsNotNone(self.grid, 'no /semantic_grid with an observed room after %.0f s' % timeout)
        g = self.grid
        k = len(g.classes)
        self.assertEqual(len(g.room_ids), g.width * g.height)
        self.assertEqual(len(g.probabilities), len(g.observed) * k)
        for r, seen in enumerate(g.observed):
            if seen:
                self.assertAlmostEqual(sum(g.probabilities[r * k:(r + 1) * k]), 1.0, places=4)
        self.assertIsNotNone(self.applied, 'the localizer published no applied grid with a labelled cell')
        a = self.applied
        self.assertEqual(len(a.data), a.info.width * a.info.height)
        # laser_360's classes: corridor, doorway, room
        self.assertTrue(all(-1 <= v <= 2 for v in a.data))


if __name__ == '__main__':
    rospy.init_node('fused_grid_applied')
    rostest.rosrun('semantic_places', 'fused_grid_applied', FusedGridApplied)
