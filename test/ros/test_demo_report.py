#!/usr/bin/env python3
"""launch/demo.launch ends with the PlaceAccuracy report: run by test/rostest/demo.test.

Waits for ~report (written atomically by the PlaceAccuracy node once the bag has ended and the input has been idle)
and checks it: at least ~min_scored_fraction of the ~expected_scans scans scored (the first ones may be published
before the pipeline subscribed), raw accuracy within 1.5 points of ~expected_raw_accuracy (the offline figure; a
missed scan moves it by ~0.17 points), and filtered confusion counts summing to the same number of scans.
"""
import json
import os
import time
import unittest

import rospy
import rostest


class DemoReport(unittest.TestCase):
    def test_report(self):
        path = rospy.get_param('~report')
        expected = rospy.get_param('~expected_scans')
        fraction = rospy.get_param('~min_scored_fraction')
        accuracy = rospy.get_param('~expected_raw_accuracy')
        if os.path.exists(path):
            os.remove(path)  # a report of an earlier run must not count
        deadline = time.time() + 80.0
        while not os.path.exists(path) and time.time() < deadline:
            time.sleep(0.5)
        self.assertTrue(os.path.exists(path), 'no report at %s after 80 s' % path)
        with open(path) as f:
            report = json.load(f)
        raw, filtered = report['raw'], report['filtered']
        scored = sum(sum(row) for row in raw['confusion'])
        self.assertGreaterEqual(scored, fraction * expected, 'only %d of %d scans scored' % (scored, expected))
        self.assertLessEqual(scored, expected)
        self.assertEqual(sum(sum(row) for row in filtered['confusion']), scored)
        self.assertAlmostEqual(raw['accuracy'], accuracy, delta=0.015)
        self.assertGreater(filtered['accuracy'], 0.5)


if __name__ == '__main__':
    rospy.init_node('demo_report')
    rostest.rosrun('semantic_places', 'demo_report', DemoReport)
