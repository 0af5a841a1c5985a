#!/usr/bin/env python3
# This file is part of the omnipara module. It is subject to the license terms in the
# LICENSE file found in the top-level directory of this distribution.
"""Tests that the cv2 with cv2.omnipara replaces the system's: every name of the system's cv2
is in it, and it reads and writes pictures and videos.

Run by scripts/test_python.sh in a virtual environment where the wheel is installed; the
names of the system's cv2 come in the file OMNIPARA_SYSTEM_CV2_NAMES (one dotted name a line,
written by that script with the system's interpreter).
"""
import os
import tempfile
import types
import unittest

import numpy as np
import cv2 as cv

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), *[os.pardir] * 5))
DATA_DIR = os.environ.get("OMNIPARA_DATA_DIR", os.path.join(REPO, "data"))
REAL_DIR = os.path.join(REPO, os.pardir, "shared", "real")


def resolve(dotted):
    """The object a dotted name cv2.a.b names, or None."""
    value = cv
    for part in dotted.split(".")[1:]:
        value = getattr(value, part, None)
        if value is None:
            return None
    return value


class ModulesTest(unittest.TestCase):
    def test_has_every_name_of_the_system_cv2(self):
        path = os.environ.get("OMNIPARA_SYSTEM_CV2_NAMES")
        if not path:
            self.skipTest("OMNIPARA_SYSTEM_CV2_NAMES is not set (scripts/test_python.sh sets it)")
        with open(path) as names:
            expected = [line.strip() for line in names if line.strip()]
        self.assertGreater(len(expected), 2000, "the system's cv2 listed too few names")
        missing = [name for name in expected if resolve(name) is None]
        self.assertEqual(missing, [], "%d names of the system's cv2 are missing" % len(missing))

    def test_is_the_systems_version_with_omnipara_and_omnidir(self):
        self.assertEqual(cv.__version__, "4.6.0")
        for module in ("omnipara", "omnidir", "fisheye", "aruco", "dnn", "ximgproc"):
            self.assertIsInstance(getattr(cv, module), types.ModuleType, module)
        self.assertTrue(callable(cv.omnidir.calibrate))
        self.assertTrue(callable(cv.omnipara.calibrateFromPictures))


class PictureFilesTest(unittest.TestCase):
    def roundtrip(self, extension, lossless):
        rng = np.random.default_rng(7)
        # Smooth content, so that JPEG's error is small where it is not exact.
        y, x = np.mgrid[0:48, 0:64]
        image = np.dstack([x * 3, y * 4, (x + y) * 2]).astype(np.uint8)
        image[10:20, 10:30] = rng.integers(0, 256, (10, 20, 3), dtype=np.uint8) // 8 + 100
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "picture" + extension)
            self.assertTrue(cv.imwrite(path, image), extension)
            self.assertGreater(os.path.getsize(path), 0)
            back = cv.imread(path, cv.IMREAD_UNCHANGED)
        self.assertIsNotNone(back, extension)
        self.assertEqual(back.shape, image.shape)
        error = np.abs(back.astype(int) - image.astype(int))
        if lossless:
            self.assertEqual(error.max(), 0, extension)
        else:
            self.assertLess(error.mean(), 3.0, extension)

    def test_png(self):
        self.roundtrip(".png", lossless=True)

    def test_tiff(self):
        self.roundtrip(".tiff", lossless=True)

    def test_jpeg(self):
        self.roundtrip(".jpg", lossless=False)

    def test_reads_the_bundled_render(self):
        image = cv.imread(os.path.join(DATA_DIR, "render", "corridor.png"), cv.IMREAD_GRAYSCALE)
        self.assertIsNotNone(image)
        self.assertEqual(image.ndim, 2)
        self.assertGreater(image.std(), 10)

    def test_reads_the_real_pictures_where_they_exist(self):
        path = os.path.join(REAL_DIR, "img_para_002.png")
        if not os.path.exists(path):
            self.skipTest(path + " is not here")
        image = cv.imread(path)
        self.assertEqual(image.shape, (1024, 1280, 3))


class VideoFilesTest(unittest.TestCase):
    def test_has_ffmpeg_for_files_and_v4l_for_devices(self):
        registry = cv.videoio_registry
        self.assertTrue(registry.hasBackend(cv.CAP_FFMPEG))
        self.assertTrue(registry.hasBackend(cv.CAP_V4L2))
        self.assertIn(cv.CAP_FFMPEG, registry.getStreamBackends())

    def test_reads_every_frame_of_the_demo_video(self):
        capture = cv.VideoCapture(os.path.join(DATA_DIR, "demo_video.mp4"))
        self.assertTrue(capture.isOpened())
        expected = int(capture.get(cv.CAP_PROP_FRAME_COUNT))
        width = int(capture.get(cv.CAP_PROP_FRAME_WIDTH))
        height = int(capture.get(cv.CAP_PROP_FRAME_HEIGHT))
        frames = []
        while True:
            ok, frame = capture.read()
            if not ok:
                break
            self.assertEqual(frame.shape, (height, width, 3))
            frames.append(frame)
        self.assertGreater(expected, 0)
        self.assertEqual(len(frames), expected)
        # Decoded pictures, not blank buffers: content, and motion from the first to the last.
        self.assertGreater(frames[-1].std(), 5)
        self.assertGreater(np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean(), 1)

    def test_writes_a_video_it_reads_back(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "video.avi")
            writer = cv.VideoWriter(path, cv.VideoWriter_fourcc(*"MJPG"), 10, (64, 48))
            self.assertTrue(writer.isOpened())
            for i in range(5):
                writer.write(np.full((48, 64, 3), 40 * i, np.uint8))
            writer.release()
            capture = cv.VideoCapture(path)
            values = []
            while True:
                ok, frame = capture.read()
                if not ok:
                    break
                values.append(frame.mean())
        self.assertEqual(len(values), 5)
        np.testing.assert_allclose(values, [0, 40, 80, 120, 160], atol=3)


if __name__ == "__main__":
    unittest.main()
