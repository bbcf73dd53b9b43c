#!/usr/bin/env python3
"""Soak test of the whole system (issue 10, item 4): run by test/rostest/soak.test and `make soak`.

launch/semantic_places.launch runs in one nodelet manager (classifier + HMM, localizer, door and object detectors,
fusion). This node generates the shipped world (generate_world --seed 1) and a long simulated run in it into a temporary folder (simulate_run, fixed
seed: ~duration x ~rate seconds of bag), classifies it offline once (`evaluate --predictions-out`), then plays it at
~rate x real time (`rosbag play --clock`) and, while it plays:

- samples the manager's resident memory (/proc/<pid>/status VmRSS) every ~sample_period s;
- counts the scans on /scan and the labels on /place (queue sizes of the nodelets: drops are allowed, bounded);
- records the raw label of every /place message, to compare with the offline label of the same scan (by stamp);
- watches /amcl_pose (and its lag behind the newest scan, in bag seconds) and /labels (fusion).

At the end it checks: the manager is the same live process (no crash, no respawn) and still lists all its nodelets;
memory growth from the end of the warm-up (first ~warmup_fraction of the run) to the end below ~max_growth; drop
fraction (scans without a /place) below ~max_drop; every received raw label equal to the offline one; the localizer,
fusion and classifier still answering (outputs in the last part of the run, services). The memory curve goes to
~csv_out and a summary to ~summary_out (JSON) when given.
"""
import json
import os
import shutil
import signal
import statistics
import subprocess
import tempfile
import threading
import time
import unittest
import xmlrpc.client

import rosbag
import rosgraph
import rospy
import rostest
import rospkg
from geometry_msgs.msg import PoseWithCovarianceStamped
from sensor_msgs.msg import LaserScan
from visualization_msgs.msg import MarkerArray

from semantic_places.msg import PlaceClassification
from semantic_places.srv import GetPlace

NODELETS = ['/laser_features', '/place_classifier', '/semantic_localization', '/door_detector', '/object_detector',
            '/semantic_fusion']


def stamp_key(stamp):
    return stamp.secs * 1000000000 + stamp.nsecs


def read_rss_kib(pid):
    """VmRSS of the process in KiB, or None when it is gone."""
    try:
        with open('/proc/%d/status' % pid) as f:
            for line in f:
                if line.startswith('VmRSS:'):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def node_pid(name):
    """The pid of a ROS node (its getPid XML-RPC call), or None."""
    try:
        uri = rosgraph.Master('/soak').lookupNode(name)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/soak')
        return pid if code == 1 else None
    except Exception:  # noqa: BLE001 - the node is not up (yet)
        return None


class Soak(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pkg = rospkg.RosPack().get_path('semantic_places')
        cls.duration = float(rospy.get_param('~duration', 75.0))  # wall seconds of playback
        # Loop mode: a ~loop_bag_seconds bag played with `rosbag play -l` for ~duration (needs the nodelets' reset on
        # time going backwards); otherwise one bag of duration x rate seconds played once.
        cls.loop = bool(rospy.get_param('~loop', False))
        cls.loop_bag_seconds = float(rospy.get_param('~loop_bag_seconds', 60.0))
        cls.max_filtered_diff = float(rospy.get_param('~max_filtered_diff', 0.05))
        cls.rate = float(rospy.get_param('~rate', 10.0))
        cls.seed = int(rospy.get_param('~seed', 20))
        cls.world_seed = int(rospy.get_param('~world_seed', 1))  # the world of test/data/sim_world
        cls.model = rospy.get_param('~model', os.path.join(cls.pkg, 'models/laser_360.yaml'))
        cls.manager = rospy.get_param('~manager', '/semantic_places_manager')
        cls.sample_period = float(rospy.get_param('~sample_period', 2.0))
        cls.warmup_fraction = float(rospy.get_param('~warmup_fraction', 0.2))
        cls.max_growth = float(rospy.get_param('~max_growth', 0.05))
        cls.max_drop = float(rospy.get_param('~max_drop', 0.05))
        cls.csv_out = rospy.get_param('~csv_out', '')
        cls.summary_out = rospy.get_param('~summary_out', '')
        cls.tmp = tempfile.mkdtemp(prefix='soak_')
        cls.bag = os.path.join(cls.tmp, 'soak.bag')
        cls.lock = threading.Lock()
        cls.scans = 0
        cls.places = 0  # /place messages received
        cls.stamps_seen = set()
        cls.differ = []  # stamps whose raw label differs from the offline one
        cls.unknown = []  # stamps that are no scan of the bag
        cls.loop_index = 0  # bag loops seen on /place (a stamp going backwards starts the next)
        cls.last_place_stamp = None
        cls.filtered = []  # per loop: stamp key -> filtered label
        cls.place_wall = []
        cls.pose_wall = []
        cls.pose_lag = []  # bag seconds between the newest scan seen and each amcl_pose (the localizer's backlog)
        cls.last_scan_stamp = 0.0
        cls.labels_wall = []
        cls.samples = []  # (wall seconds since start of playback, RSS KiB)
        cls.soak()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @staticmethod
    def tool(name, *args):
        subprocess.run(['rosrun', 'semantic_places', name] + list(args), check=True, stdout=subprocess.DEVNULL,
                       timeout=900)

    @classmethod
    def soak(cls):
        bag_seconds = cls.loop_bag_seconds if cls.loop else cls.duration * cls.rate
        t0 = time.time()
        world = os.path.join(cls.tmp, 'world')
        cls.tool('generate_world', '--seed', str(cls.world_seed), '--out', world)
        cls.tool('simulate_run', '--world', world, '--out', cls.bag, '--duration', '%.1f' % bag_seconds,
                 '--seed', str(cls.seed), '--camera', '--compression', 'lz4')
        predictions = os.path.join(cls.tmp, 'predictions.jsonl')
        cls.tool('evaluate', '--model', cls.model, '--bag', cls.bag, '--topic', '/scan', '--predictions-out',
                 predictions)
        # Offline raw label of every scan, by stamp (the predictions are in bag order).
        stamps = []
        first_pose = None
        with rosbag.Bag(cls.bag) as b:
            for topic, msg, _ in b.read_messages(topics=['/scan', '/ground_truth/pose']):
                if topic == '/scan':
                    stamps.append(stamp_key(msg.header.stamp))
                elif first_pose is None:
                    first_pose = msg
        with open(predictions) as f:
            raw = [json.loads(line)['raw'] for line in f if line.strip()]
        assert len(raw) == len(stamps), 'evaluate wrote %d predictions for %d scans' % (len(raw), len(stamps))
        cls.offline = dict(zip(stamps, raw))
        cls.bag_scans = len(stamps)
        rospy.loginfo('soak: %d scans in a %.0f s bag (%.0f s to generate and classify offline)', len(stamps),
                      bag_seconds, time.time() - t0)

        # The manager and its nodelets are up.
        deadline = time.time() + 60.0
        cls.pid = None
        while cls.pid is None and time.time() < deadline:
            cls.pid = node_pid(cls.manager)
            time.sleep(0.5)
        assert cls.pid is not None, 'manager %s not up' % cls.manager
        rospy.wait_for_service(cls.manager + '/load_nodelet', timeout=60.0)
        rospy.wait_for_service('/semantic_fusion/get_place', timeout=60.0)

        rospy.Subscriber('/scan', LaserScan, cls.on_scan, queue_size=1000)
        rospy.Subscriber('/place', PlaceClassification, cls.on_place, queue_size=1000)
        rospy.Subscriber('/amcl_pose', PoseWithCovarianceStamped, cls.on_pose, queue_size=100)
        rospy.Subscriber('/labels', MarkerArray, cls.on_labels, queue_size=10)
        cls.rss_start = read_rss_kib(cls.pid)
        # The localizer starts at the bag's first true pose (the launch's initial pose is for the shipped bag).
        if first_pose is not None:
            init = rospy.Publisher('/initialpose', PoseWithCovarianceStamped, queue_size=1, latch=True)
            msg = PoseWithCovarianceStamped()
            msg.header.frame_id = 'map'
            msg.header.stamp = first_pose.header.stamp
            msg.pose.pose = first_pose.pose
            msg.pose.covariance[0] = msg.pose.covariance[7] = 0.25
            msg.pose.covariance[35] = 0.0685
            init.publish(msg)
        time.sleep(2.0)  # subscriptions connected

        play = subprocess.Popen(['rosbag', 'play', '--clock', '-q', '-r', str(cls.rate)] + (['-l'] if cls.loop else [])
                                + [cls.bag], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        cls.play_start = time.time()
        next_sample = cls.play_start
        while play.poll() is None:
            now = time.time()
            if now >= next_sample:
                rss = read_rss_kib(cls.pid)
                if rss is None:
                    break  # the manager died: checked below
                cls.samples.append((now - cls.play_start, rss))
                next_sample += cls.sample_period
            if cls.loop and now - cls.play_start >= cls.duration:
                play.send_signal(signal.SIGINT)
                break
            if now - cls.play_start > cls.duration * 1.5 + 60.0:
                play.kill()
                break
            time.sleep(0.1)
        play.wait()
        cls.play_end = time.time()
        rss = read_rss_kib(cls.pid)
        if rss is not None:
            cls.samples.append((cls.play_end - cls.play_start, rss))
        time.sleep(2.0)  # the last messages in flight
        cls.write_outputs()

    @classmethod
    def on_scan(cls, msg):
        with cls.lock:
            cls.scans += 1
            cls.last_scan_stamp = msg.header.stamp.to_sec()  # the newest (loop mode: restarts each loop)

    @classmethod
    def on_place(cls, msg):
        def label(i):
            return msg.class_names[i] if 0 <= i < len(msg.class_names) else None
        key = stamp_key(msg.header.stamp)
        with cls.lock:
            cls.places += 1
            cls.place_wall.append(time.time())
            if cls.last_place_stamp is not None and key < cls.last_place_stamp:
                cls.loop_index += 1
            cls.last_place_stamp = key
            while len(cls.filtered) <= cls.loop_index:
                cls.filtered.append({})
            cls.filtered[cls.loop_index][key] = label(msg.filtered_label)
            cls.stamps_seen.add(key)
            if key not in cls.offline:
                cls.unknown.append(key)
            elif cls.offline[key] != label(msg.raw_label):
                cls.differ.append(key)

    @classmethod
    def on_pose(cls, msg):
        with cls.lock:
            cls.pose_wall.append(time.time())
            cls.pose_lag.append(cls.last_scan_stamp - msg.header.stamp.to_sec())

    @classmethod
    def on_labels(cls, _msg):
        with cls.lock:
            cls.labels_wall.append(time.time())

    @classmethod
    def memory(cls):
        """(warm-up RSS, last RSS, max RSS after warm-up, growth fraction): medians of 3 samples at each end."""
        run = cls.samples[-1][0] if cls.samples else 0.0
        warm_end = cls.warmup_fraction * run
        after = [s for s in cls.samples if s[0] >= warm_end]
        if len(after) < 2:
            return None
        warm = statistics.median([s[1] for s in after[:3]])
        last = statistics.median([s[1] for s in after[-3:]])
        peak = max(s[1] for s in after)
        return warm, last, peak, (last - warm) / float(warm)

    @classmethod
    def drop_fraction(cls):
        """Scans without a /place: of the bag's scans (played once), or of the scans seen on /scan (loop mode)."""
        scans = cls.scans if cls.loop else cls.bag_scans
        return 1.0 - cls.places / float(scans) if scans else 1.0

    @classmethod
    def filtered_differences(cls):
        """Per later complete loop: fraction of its stamps whose HMM-filtered label differs from loop 1's."""
        if len(cls.filtered) < 3:  # loop 0 (first), 1.., the last one is cut short
            return []
        first = cls.filtered[0]
        out = []
        for loop in cls.filtered[1:-1]:
            common = [k for k in loop if k in first]
            out.append(sum(1 for k in common if loop[k] != first[k]) / float(max(len(common), 1)))
        return out

    @classmethod
    def write_outputs(cls):
        mem = cls.memory()
        summary = {
            'bag_seconds': cls.loop_bag_seconds if cls.loop else cls.duration * cls.rate, 'rate': cls.rate,
            'loop': cls.loop, 'loops_seen': cls.loop_index + 1,
            'wall_seconds': round(cls.play_end - cls.play_start, 1), 'bag_scans': cls.bag_scans,
            'scans_seen': cls.scans, 'places': cls.places, 'drop_fraction': round(cls.drop_fraction(), 4),
            'label_mismatches': len(cls.differ), 'unknown_stamps': len(cls.unknown),
            'filtered_diff_per_loop': [round(d, 4) for d in cls.filtered_differences()],
            'rss_kib': {'start': cls.rss_start, 'first_sample': cls.samples[0][1] if cls.samples else None,
                        'warm': mem[0] if mem else None, 'last': mem[1] if mem else None,
                        'max_after_warmup': mem[2] if mem else None,
                        'max': max(s[1] for s in cls.samples) if cls.samples else None},
            'growth_after_warmup': round(mem[3], 4) if mem else None,
            'amcl_poses': len(cls.pose_wall), 'label_arrays': len(cls.labels_wall),
            'localizer_lag_bag_s': {
                'median': round(statistics.median(cls.pose_lag), 2) if cls.pose_lag else None,
                'p95': round(sorted(cls.pose_lag)[int(0.95 * (len(cls.pose_lag) - 1))], 2) if cls.pose_lag else None,
                'max': round(max(cls.pose_lag), 2) if cls.pose_lag else None},
        }
        cls.summary = summary
        rospy.loginfo('soak: %s', json.dumps(summary))
        if cls.csv_out:
            os.makedirs(os.path.dirname(os.path.abspath(cls.csv_out)), exist_ok=True)
            with open(cls.csv_out + '.tmp', 'w') as f:
                f.write('wall_s,rss_kib\n')
                for t, rss in cls.samples:
                    f.write('%.1f,%d\n' % (t, rss))
            os.replace(cls.csv_out + '.tmp', cls.csv_out)
        if cls.summary_out:
            os.makedirs(os.path.dirname(os.path.abspath(cls.summary_out)), exist_ok=True)
            with open(cls.summary_out + '.tmp', 'w') as f:
                json.dump(summary, f, indent=1)
            os.replace(cls.summary_out + '.tmp', cls.summary_out)

    def test_manager_alive_and_nodelets_loaded(self):
        self.assertIsNotNone(read_rss_kib(self.pid), 'manager (pid %d) died during the soak' % self.pid)
        self.assertEqual(node_pid(self.manager), self.pid, 'manager restarted (respawned) during the soak')
        # Every nodelet is still registered with the master (its loader node is bound to the nodelet: it exits when
        # the manager unloads it or dies).
        nodes = self.nodes()
        self.assertEqual(sorted(n for n in NODELETS if n not in nodes), [])

    @staticmethod
    def nodes():
        pubs, subs, srvs = rosgraph.Master('/soak').getSystemState()
        return {n for _, names in pubs + subs + srvs for n in names}

    def test_memory_bounded(self):
        mem = self.memory()
        self.assertIsNotNone(mem, 'too few memory samples: %s' % self.samples)
        self.assertLess(mem[3], self.max_growth,
                        'RSS grew %.1f %% after the warm-up (%d -> %d KiB, max %d)' %
                        (100 * mem[3], mem[0], mem[1], mem[2]))

    def test_drops_within_policy(self):
        self.assertGreater(self.bag_scans, 0)
        drop = self.drop_fraction()
        self.assertLess(drop, self.max_drop, '%d /place for %d scans (%.1f %% dropped)' %
                        (self.places, self.scans if self.loop else self.bag_scans, 100 * drop))

    def test_labels_unchanged(self):
        self.assertEqual(self.unknown, [], '%d /place stamps are not scans of the bag' % len(self.unknown))
        self.assertEqual(len(self.differ), 0, '%d of %d raw labels differ from offline evaluate (first stamps %s)' %
                         (len(self.differ), self.places, sorted(self.differ)[:5]))
        if self.loop:
            # Every loop of the bag gives the same raw labels (above); the HMM-filtered ones may differ on a few
            # scans after each reset (the first odom tf of a loop, docs/reliability.md).
            self.assertGreaterEqual(self.loop_index, 2, 'fewer than 3 loops seen')
            for i, d in enumerate(self.filtered_differences()):
                self.assertLessEqual(d, self.max_filtered_diff, 'loop %d: %.1f %% of the filtered labels differ '
                                     'from loop 1' % (i + 2, 100 * d))

    def test_every_part_still_answering(self):
        # Outputs in the last quarter of the playback, and the services answer. /labels is published only when a
        # room's label changes (it is counted in the summary, not required late in the run).
        since = self.play_end - 0.25 * (self.play_end - self.play_start)
        for name, stamps in (('/place', self.place_wall), ('/amcl_pose', self.pose_wall)):
            self.assertTrue(any(t >= since for t in stamps), '%s silent in the last quarter of the run' % name)
        # After the bag has ended: the simulated clock has stopped, the fusion must still answer (a tf wait in
        # ROS time used to block its queue for ever).
        answer = []
        caller = threading.Thread(target=lambda: answer.append(
            rospy.ServiceProxy('/semantic_fusion/get_place', GetPlace)()), daemon=True)
        caller.start()
        caller.join(10.0)
        self.assertTrue(answer, '/semantic_fusion/get_place did not answer within 10 s of the end of the bag')
        self.assertTrue(answer[0].success, answer[0].message)
        published = {n for n, _ in rospy.get_published_topics()}
        for t in ('/doors', '/objects'):
            self.assertIn(t, published)


if __name__ == '__main__':
    rospy.init_node('soak')
    rostest.rosrun('semantic_places', 'soak', Soak)
