#!/usr/bin/env python3
"""The whole system's interfaces are up: run by test/rostest/semantic_places.test.

The door and object detectors get no depth clouds or images from the shipped bag, and they are lazy, so their
outputs are only advertised; the services of the classifier, localizer and fusion must answer their names.
Checked through the master (rospy), within ~timeout seconds.
"""
import time
import unittest

import rospy
import rostest

TOPICS = ['/doors', '/door_markers', '/objects', '/place', '/amcl_pose', '/particlecloud', '/labels']
SERVICES = ['/global_localization', '/request_nomotion_update', '/place_classifier/reset',
            '/semantic_fusion/get_place', '/semantic_fusion/save_map', '/semantic_fusion/load_map']


class SystemInterfaces(unittest.TestCase):
    def test_topics_advertised(self):
        timeout = rospy.get_param('~timeout', 30.0)
        deadline = time.time() + timeout
        missing = TOPICS
        while missing and time.time() < deadline:
            published = {name for name, _ in rospy.get_published_topics()}
            missing = [t for t in TOPICS if t not in published]
            time.sleep(0.5)
        self.assertEqual(missing, [], 'not advertised after %.0f s: %s' % (timeout, missing))

    def test_services_up(self):
        timeout = rospy.get_param('~timeout', 30.0)
        for name in SERVICES:
            try:
                rospy.wait_for_service(name, timeout=timeout)
            except rospy.ROSException:
                self.fail('service %s not up after %.0f s' % (name, timeout))


if __name__ == '__main__':
    rospy.init_node('system_interfaces')
    rostest.rosrun('semantic_places', 'system_interfaces', SystemInterfaces)
