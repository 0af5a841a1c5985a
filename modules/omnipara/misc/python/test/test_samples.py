#!/usr/bin/env python3
# This file is part of the omnipara module. It is subject to the license terms in the
# LICENSE file found in the top-level directory of this distribution.
"""Tests of the Python program for the main job, samples/python/unwarp_video.py, run as a user
runs it (a subprocess of this interpreter) on the bundled data."""
import os
import re
import shlex
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import cv2 as cv

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), *[os.pardir] * 5))
DATA_DIR = os.environ.get("OMNIPARA_DATA_DIR", os.path.join(REPO, "data"))
PROGRAM = os.path.join(REPO, "samples", "python", "unwarp_video.py")
REAL_DIR = os.path.join(REPO, os.pardir, "shared", "real")


def run(*args):
    return subprocess.run([sys.executable, PROGRAM, *args], capture_output=True, text=True,
                          timeout=600)


def read_frames(path):
    capture = cv.VideoCapture(path)
    frames = []
    while True:
        ok, frame = capture.read()
        if not ok:
            return frames
        frames.append(frame)


class UnwarpVideoTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def test_bundled_video_gives_the_views_of_the_cpp_program(self):
        # The views and the facts of OmniparaUnwarpSample.BundledVideoGivesThePerspectiveAnd
        # PanoramaOfTheReadme: the panorama shows the scene's blocks in the order of their
        # azimuths, red at -165 degrees (column 43), cyan at +15 (column 555); mirrored, red
        # would be at +165.
        result = run("--camera=" + os.path.join(DATA_DIR, "demo_video_camera.yml"),
                     "--input=" + os.path.join(DATA_DIR, "demo_video.mp4"),
                     "--output=" + self.path("demo.avi"))
        self.assertEqual(result.returncode, 0, result.stderr)
        perspective = read_frames(self.path("demo_0_perspective.avi"))
        panorama = read_frames(self.path("demo_1_panorama.avi"))
        self.assertEqual(len(perspective), 100)
        self.assertEqual(len(panorama), 100)
        self.assertEqual(perspective[0].shape, (480, 640, 3))
        self.assertEqual(panorama[0].shape, (256, 1024, 3))
        row = panorama[0][38].astype(int)  # 3 degrees above the horizon
        b, g, r = row[:, 0], row[:, 1], row[:, 2]
        red = np.flatnonzero((r > 150) & (g < 90) & (b < 90))
        cyan = np.flatnonzero((b > 150) & (g > 150) & (r < 90))
        self.assertGreater(red.size, 10)
        self.assertGreater(cyan.size, 10)
        self.assertAlmostEqual(red.mean(), 43, delta=15)
        self.assertAlmostEqual(cyan.mean(), 555, delta=15)

    def video_of(self, picture):
        """A video of three frames, each the picture: a video of its camera."""
        image = cv.imread(picture)
        video = self.path(os.path.splitext(os.path.basename(picture))[0] + ".avi")
        writer = cv.VideoWriter(video, cv.VideoWriter_fourcc(*"MJPG"), 10,
                                (image.shape[1], image.shape[0]))
        for _ in range(3):
            writer.write(image)
        writer.release()
        return video

    def test_calibrates_from_a_picture_and_unwarps_a_video_of_its_camera(self):
        picture = os.path.join(DATA_DIR, "render", "corridor.png")
        video = self.video_of(picture)
        result = run("--image=" + picture, "--save-camera=" + self.path("camera.yml"),
                     "--input=" + video, "--output=" + self.path("out.mkv"),
                     "--view=panorama:elev=-60..10,size=360x90")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("calibrated from 1 picture(s)", result.stdout)
        # The render's camera (data/render/corridor.yml.gz): f = 40, center (159.5, 127.5).
        # This picture gives f 0.55 % and the center 0.85 px off; the bounds are 1.5 times that.
        truth = cv.FileStorage(os.path.join(DATA_DIR, "render", "corridor.yml.gz"),
                               cv.FILE_STORAGE_READ)
        trueK = truth.getNode("camera_matrix").mat()
        K, _, _, _ = cv.omnipara.readCameraFile(self.path("camera.yml"), D=None)
        self.assertLess(abs(K[0, 0] / trueK[0, 0] - 1), 0.0083)
        self.assertLess(np.hypot(K[0, 2] - trueK[0, 2], K[1, 2] - trueK[1, 2]), 1.3)
        frames = read_frames(self.path("out_0_panorama.mkv"))
        self.assertEqual(len(frames), 3)
        self.assertEqual(frames[0].shape, (90, 360, 3))
        self.assertGreater(frames[0].std(), 10)

    def test_the_mask_is_used_with_the_polarity_asked_for(self):
        # A disc mask of the render's mirror (radius 2f about the center) drawn with the disc
        # zero: as given, the usable pixels are the outside of the mirror, where no line image
        # is; with --invert-mask they are the mirror.
        picture = os.path.join(DATA_DIR, "render", "corridor.png")
        truth = cv.FileStorage(os.path.join(DATA_DIR, "render", "corridor.yml.gz"),
                               cv.FILE_STORAGE_READ)
        trueK = truth.getNode("camera_matrix").mat()
        image = cv.imread(picture, cv.IMREAD_GRAYSCALE)
        disc = np.full(image.shape, 255, np.uint8)
        cv.circle(disc, (round(trueK[0, 2]), round(trueK[1, 2])), round(trueK[0, 0]), 0, cv.FILLED)
        mask = self.path("disc_zero.png")
        self.assertTrue(cv.imwrite(mask, disc))
        video = self.video_of(picture)
        args = ["--image=" + picture, "--mask=" + mask, "--input=" + video,
                "--output=" + self.path("out.avi"), "--view=panorama:size=90x30"]
        refused = run(*args)
        self.assertEqual(refused.returncode, 1, refused.stdout)
        self.assertEqual(len(refused.stderr.strip().splitlines()), 1, refused.stderr)
        self.assertIn("line images found", refused.stderr)
        inverted = run(*args, "--invert-mask")
        self.assertEqual(inverted.returncode, 0, inverted.stderr)
        self.assertIn("calibrated from 1 picture(s)", inverted.stdout)

    def test_draws_its_progress_on_a_terminal_only(self):
        camera = "--camera=" + os.path.join(DATA_DIR, "demo_video_camera.yml")
        args = [camera, "--input=" + os.path.join(DATA_DIR, "demo_video.mp4"),
                "--output=" + self.path("demo.avi"), "--view=panorama:size=64x16"]
        plain = run(*args)
        self.assertEqual(plain.returncode, 0, plain.stderr)
        self.assertEqual(plain.stderr, "")
        # Under script(1) stderr is a terminal; the transcript comes out on script's stdout.
        command = " ".join(shlex.quote(word) for word in [sys.executable, PROGRAM, *args])
        tty = subprocess.run(["script", "-qec", command, "/dev/null"], capture_output=True,
                             text=True, timeout=600)
        self.assertEqual(tty.returncode, 0, tty.stdout)
        self.assertIn("100/100 frames", tty.stdout)
        self.assertIn("[" + "#" * 40 + "]", tty.stdout)

    def test_calibrates_a_real_camera_where_its_pictures_are(self):
        picture = os.path.join(REAL_DIR, "img_para_002.png")
        reference = os.path.join(REAL_DIR, "img_para_chessboard_reference.yml")
        if not os.path.exists(picture) or not os.path.exists(reference):
            self.skipTest(picture + " is not here")
        camera = self.path("camera.yml")
        result = run("--image=" + picture, "--distortion=radial", "--save-camera=" + camera,
                     "--input=" + self.video_of(picture), "--output=" + self.path("out.avi"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(len(read_frames(self.path("out_1_panorama.avi"))), 3)
        # The chessboard's comparison, as a user runs it: from one picture, the center within
        # 2.5 px and the rays within 3 px of the chessboard's. The library's call gives 1.61
        # and 2.84 px on this picture with this model (2.60 and 3.40 px with the detector's
        # axisMergeAngle = 0). Without the radial distortion k1 would be 0.
        compare = subprocess.run([sys.executable, os.path.join(REAL_DIR, "compare_to_reference.py"),
                                  camera], capture_output=True, text=True, timeout=60)
        self.assertEqual(compare.returncode, 0, compare.stderr)
        found = re.search(r"center off by ([\d.]+) px.* land ([\d.]+) px", compare.stdout)
        self.assertIsNotNone(found, compare.stdout)
        center, rays = float(found.group(1)), float(found.group(2))
        self.assertLess(center, 2.5, compare.stdout)
        self.assertLess(rays, 3.0, compare.stdout)
        _, D, _, _ = cv.omnipara.readCameraFile(camera, D=None)
        self.assertLess(np.asarray(D).ravel()[0], -0.01)

    def test_refuses_bad_input_in_one_line_before_any_work(self):
        camera = "--camera=" + os.path.join(DATA_DIR, "demo_video_camera.yml")
        video = "--input=" + os.path.join(DATA_DIR, "demo_video.mp4")
        cases = {
            "no such file": [camera, "--input=" + self.path("none.mp4"), "--output=" + self.path("o.avi")],
            "fov must be in (0, 180)": [camera, video, "--output=" + self.path("o.avi"),
                                        "--view=perspective:fov=200"],
            "the kind must be": [camera, video, "--output=" + self.path("o.avi"), "--view=fisheye"],
            "the extension must be": [camera, video, "--output=" + self.path("o.gif")],
            "go with --image": [camera, video, "--output=" + self.path("o.avi"), "--distortion=full"],
            "cannot read the camera file": ["--camera=" + self.path("none.yml"), video,
                                            "--output=" + self.path("o.avi")],
        }
        for expected, args in cases.items():
            with self.subTest(expected):
                result = run(*args)
                self.assertEqual(result.returncode, 1, result.stderr)
                lines = result.stderr.strip().splitlines()
                self.assertEqual(len(lines), 1, result.stderr)
                self.assertIn(expected, lines[0])
                self.assertEqual(os.listdir(self.tmp.name), [])


if __name__ == "__main__":
    unittest.main()
