"""Screenshots of rviz on an Xvfb display (xvfb-run's, or the tester's own), shared by the rviz testers in test/ros.

Used by test_rviz_markers.py, test_rviz_localization.py, test_semantic_map_rviz.py and test_rviz_real_bag.py
(rostests rviz_markers.test, rviz_localization.test, rviz_system.test, semantic_map_rviz.test and
system_real_bag.test). A tester derives from RvizScreenshotTest and
keeps its own checks and thresholds; this module only starts and stops rviz, takes the shots (ImageMagick
`import -window root`) and reads their colour histograms (ImageMagick `convert ... histogram:info:-`).
Import it from a tester with the tester's own folder on sys.path:

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import rviz_screenshot
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

HISTOGRAM_LINE = re.compile(r'^\s*(\d+):\s*\(\s*(\d+),\s*(\d+),\s*(\d+)')


def results_dir():
    """The folder of the test's XML result (rostest passes --gtest_output=xml:<file>), else the temp folder."""
    for arg in sys.argv:
        if arg.startswith('--gtest_output=xml:'):
            return os.path.dirname(arg[len('--gtest_output=xml:'):])
    return tempfile.gettempdir()


def colour_histogram(png):
    """The colours of png as a list of (pixel count, (r, g, b)), 8 bits per channel, alpha ignored."""
    out = subprocess.run(['convert', png, '-alpha', 'off', '-depth', '8', '-format', '%c', 'histogram:info:-'],
                         check=True, capture_output=True, text=True).stdout
    histogram = []
    for line in out.splitlines():
        m = HISTOGRAM_LINE.match(line)
        if m:
            histogram.append((int(m.group(1)), tuple(int(v) for v in m.group(2, 3, 4))))
    return histogram


def near(rgb, ref, tolerance):
    """True if every channel of rgb is within tolerance of ref."""
    return all(abs(a - b) <= tolerance for a, b in zip(rgb, ref))


def disable_display(config_text, display_class):
    """config_text (an .rviz file) with every enabled display of display_class (e.g. rviz/MarkerArray) disabled."""
    return re.sub(r'(Class: %s\n(?:\s+.*\n)*?\s+Enabled: )true' % re.escape(display_class), r'\1false', config_text)


class RvizScreenshotTest(unittest.TestCase):
    """A test case that runs rviz with a private HOME and screenshots the whole Xvfb screen into results_dir().

    Subclasses set TMP_PREFIX (the prefix of their temp folder).
    """

    TMP_PREFIX = 'rviz_screenshot_'

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix=self.TMP_PREFIX)
        self.out = results_dir()
        os.makedirs(self.out, exist_ok=True)
        self.rviz = None

    def tearDown(self):
        self.stopRviz()
        shutil.rmtree(self.tmp, ignore_errors=True)

    def startRviz(self, config):
        """Starts rviz -d config; its output goes to rviz.log in the temp folder."""
        env = dict(os.environ, HOME=self.tmp)  # rviz keeps its settings in ~/.rviz: not in the user's home
        log = open(os.path.join(self.tmp, 'rviz.log'), 'ab')
        self.rviz = subprocess.Popen(['rviz', '-d', config], env=env, stdout=log, stderr=subprocess.STDOUT)

    def stopRviz(self):
        """Terminates rviz (kills it after 5 s) if it is running."""
        if self.rviz is not None and self.rviz.poll() is None:
            self.rviz.terminate()
            try:
                self.rviz.wait(5.0)
            except subprocess.TimeoutExpired:
                self.rviz.kill()
                self.rviz.wait()
        self.rviz = None

    def shoot(self, name):
        """Screenshots the whole screen to results_dir()/name; returns the path."""
        path = os.path.join(self.out, name)
        subprocess.run(['import', '-window', 'root', path], check=True, timeout=10)
        return path

    def shootUntil(self, config, name, measure, good_enough, timeout):
        """Runs rviz with config, shooting name every 2 s until good_enough(measure(shot)) or timeout seconds.

        rviz must be running at every shot and at the end; it is stopped before returning.
        Returns (the last measure, the shot's path, the seconds since rviz started).
        """
        self.startRviz(config)
        result = self.shootRunning(name, measure, good_enough, timeout)
        self.stopRviz()
        return result

    def shootRunning(self, name, measure, good_enough, timeout):
        """Shoots the running rviz to name every 2 s until good_enough(measure(shot)) or timeout seconds, and leaves
        it running; rviz must be running at every shot and at the end.
        Returns (the last measure, the shot's path, the seconds since the call).
        """
        start = time.time()
        measured, shot = None, None
        while time.time() - start < timeout:
            time.sleep(2.0)
            self.assertIsNone(self.rviz.poll(), 'rviz exited with %s' % self.rviz.returncode)
            shot = self.shoot(name)
            measured = measure(shot)
            if good_enough(measured):
                break
        elapsed = time.time() - start
        self.assertIsNone(self.rviz.poll(), 'rviz exited with %s' % self.rviz.returncode)
        return measured, shot, elapsed

    def shootControl(self, config, display_class, name, seconds):
        """The control run: config with its display_class display disabled, shot after seconds; returns the path."""
        with open(config) as f:
            text_cfg = f.read()
        control_text = disable_display(text_cfg, display_class)
        self.assertNotEqual(control_text, text_cfg, 'no enabled %s display in %s' % (display_class, config))
        control = os.path.join(self.tmp, 'control.rviz')
        with open(control, 'w') as f:
            f.write(control_text)
        self.startRviz(control)
        time.sleep(seconds)
        self.assertIsNone(self.rviz.poll(), 'control rviz exited with %s' % self.rviz.returncode)
        control_shot = self.shoot(name)
        self.stopRviz()
        return control_shot
