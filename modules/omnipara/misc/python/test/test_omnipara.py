#!/usr/bin/env python3
# This file is part of the omnipara module. It is subject to the license terms in the
# LICENSE file found in the top-level directory of this distribution.
"""Tests of cv2.omnipara, the module as OpenCV's own Python bindings wrap it.

Run with pytest against the cv2 that scripts/build_python.sh builds (scripts/test_python.sh
installs its wheel into a virtual environment and runs them there), or from its build folder:

    PYTHONPATH=build-python/python /usr/bin/python3 -m pytest modules/omnipara/misc/python/test

The classes are plain unittest.TestCase, so OpenCV's own runner (modules/python/test) loads
them too. One class per public header; a new header gets a class of its own below, using the
helpers at the top (simulated scenes, array layouts).
"""
import os
import re
import tempfile
import unittest

import numpy as np
import cv2 as cv

op = cv.omnipara

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), *[os.pardir] * 5))
DATA_DIR = os.environ.get("OMNIPARA_DATA_DIR", os.path.join(REPO, "data"))

KNOWN_ASPECT = op.CALIB_FIX_ASPECT_RATIO | op.CALIB_FIX_SKEW
CRITERIA = (cv.TERM_CRITERIA_COUNT + cv.TERM_CRITERIA_EPS, 100, 1e-10)

# The scene frame (views, plane normals) is the camera frame (rays of projectPoints) with y
# reversed: multiplying by this takes a vector from either to the other.
CAMERA_FROM_SCENE = np.array([1.0, -1.0, 1.0])


def simulate(seed=0, **fields):
    """The paper's scene (SimulationParams' defaults) with the given fields changed."""
    params = op.SimulationParams()
    params.seed = seed
    for name, value in fields.items():
        setattr(params, name, value)
    lines, K, normals, noise_free = op.simulateLineImages(params)
    return lines, K, normals, noise_free


def layouts(points):
    """The same Nx2 or Nx3 points in the layouts a numpy user passes: contiguous, float32,
    (N, 1, C) channels, views that are not contiguous (every other row, the first columns of
    a wider array, rows with a negative stride) and Fortran order."""
    doubled = np.repeat(points, 2, axis=0)
    return {
        "float64": np.ascontiguousarray(points, dtype=np.float64),
        "float32": np.ascontiguousarray(points, dtype=np.float32),
        "channels": np.ascontiguousarray(points).reshape(-1, 1, points.shape[1]),
        "row_step": doubled[::2],
        "column_view": np.hstack([points, np.zeros_like(points)])[:, :points.shape[1]],
        "fortran": np.asfortranarray(points),
        "negative_stride": np.flipud(np.flipud(points).copy()),
    }


def random_directions(n, seed=1):
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d[:, 2] = np.abs(d[:, 2]) + 0.1  # in front of the mirror, away from the excluded half axis
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def assert_raises_cv(test, fragment, function, *args, **kwargs):
    """function raises cv2.error whose message contains fragment."""
    with test.assertRaises(cv.error) as caught:
        function(*args, **kwargs)
    test.assertIn(fragment, str(caught.exception))


def read_grey_png(path):
    """An 8-bit grey, non-interlaced PNG as a numpy array (the cv2 of the minimal build has no
    imgcodecs): the IDAT stream inflated, each row's filter undone."""
    import struct
    import zlib
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat = 8, b""
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, colour, interlace) == (8, 0, 0), path
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(height, width + 1)
    out = np.zeros((height, width), np.int32)
    for y in range(height):
        kind, row = raw[y, 0], raw[y, 1:].astype(np.int32)
        up = out[y - 1] if y > 0 else np.zeros(width, np.int32)
        if kind == 0:
            out[y] = row
        elif kind == 2:
            out[y] = (row + up) & 255
        else:  # sub, average and Paeth depend on the left neighbour: pixel by pixel
            for x in range(width):
                left = out[y, x - 1] if x > 0 else 0
                corner = up[x - 1] if x > 0 else 0
                if kind == 1:
                    predictor = left
                elif kind == 3:
                    predictor = (left + up[x]) // 2
                else:
                    estimate = left + up[x] - corner
                    da, db, dc = abs(estimate - left), abs(estimate - up[x]), abs(estimate - corner)
                    predictor = left if da <= db and da <= dc else (up[x] if db <= dc else corner)
                out[y, x] = (row[x] + predictor) & 255
    return out.astype(np.uint8)


class ModuleTest(unittest.TestCase):
    def test_flags_keep_their_cpp_values(self):
        # calibration.hpp: powers of two, in this order; next to calib3d's flags of the same
        # names, which stay in cv2.
        self.assertEqual([op.CALIB_USE_INTRINSIC_GUESS, op.CALIB_FIX_ASPECT_RATIO,
                          op.CALIB_FIX_SKEW, op.CALIB_PAPER_ALGEBRAIC, op.CALIB_CLOSED_FORM,
                          op.CALIB_ROBUST], [1, 2, 4, 8, 16, 32])
        self.assertEqual([op.CIRCLE_FIT_ALGEBRAIC, op.CIRCLE_FIT_HYPER], [0, 1])
        self.assertTrue(hasattr(cv, "CALIB_FIX_ASPECT_RATIO"))

    def test_every_function_is_wrapped(self):
        for name in ["composeCameraMatrix", "decomposeCameraMatrix", "projectPoints",
                     "backprojectPoints", "rayDistance", "writeCameraFile", "readCameraFile",
                     "fitCircle", "fitLineImage", "lineImageConic", "lineImageNormal",
                     "lineImageDistances", "calibrateParacatadioptric", "computeCramerRaoBound",
                     "simulateLineImages", "initUnwarpMaps", "perspectiveViewMatrix",
                     "panoramaViewMatrix", "longLatViewMatrix", "longLatViewRotation",
                     "viewRotation", "detectMirrorBoundary",
                     "calibrateFromMirrorBoundary", "detectLineImages",
                     "groupParallelLineImages", "estimatePlaneOrientation",
                     "planeViewRotation", "initRectifyMaps"]:
            self.assertTrue(callable(getattr(op, name, None)), name)


class CameraTest(unittest.TestCase):
    K = op.composeCameraMatrix(120.0, (320.0, 240.0), 1.1, 0.02)

    def test_compose_and_decompose_are_inverse(self):
        K = np.asarray(self.K)
        self.assertEqual(K.shape, (3, 3))
        self.assertEqual(K.dtype, np.float64)
        f, center, aspect, skew = op.decomposeCameraMatrix(K)
        np.testing.assert_allclose([f, center[0], center[1], aspect, skew],
                                   [120, 320, 240, 1.1, 0.02], rtol=1e-12)
        # eqs. 1-2: K = [[2f alpha, 2f beta, cx], [0, 2f / alpha, cy], [0, 0, 1]]
        alpha = np.sqrt(1.1)
        np.testing.assert_allclose(K, [[240 * alpha, 240 * 0.02, 320], [0, 240 / alpha, 240],
                                       [0, 0, 1]], rtol=1e-12)

    def test_project_backproject_round_trip(self):
        rays = random_directions(50)
        pixels, jacobian, valid = op.projectPoints(rays, self.K)
        self.assertEqual(pixels.shape, (50, 1, 2))
        self.assertEqual(jacobian.shape, (100, 13))
        self.assertTrue(np.all(valid == 255))
        back = op.backprojectPoints(pixels, self.K)
        self.assertEqual(back.shape, (50, 1, 3))
        np.testing.assert_allclose(back.reshape(-1, 3), rays, atol=1e-12)

    def test_the_mirror_axis_images_at_the_center_and_the_horizon_at_2f(self):
        K = op.composeCameraMatrix(100.0, (10.0, 20.0))
        pixels, _, _ = op.projectPoints(np.array([[0.0, 0, 1], [1, 0, 0], [0, 1, 0]]), K)
        np.testing.assert_allclose(pixels.reshape(-1, 2), [[10, 20], [210, 20], [10, 220]],
                                   atol=1e-12)

    def test_ray_distance_of_a_moved_center_is_the_shift(self):
        K1 = op.composeCameraMatrix(148.6, (643.9, 520.8))
        K2 = op.composeCameraMatrix(148.6, (646.9, 524.8))
        D = np.array([-0.064, 0.0042, 0.00076, -0.00047])
        self.assertAlmostEqual(op.rayDistance(K1, D, 1.0, K2, D, 1.0), 5, places=9)
        self.assertAlmostEqual(op.rayDistance(K1, None, 1.0, K2, None, 1.0, minAngle=0,
                                              maxAngle=180), 5, places=9)
        with self.assertRaisesRegex(cv.error, "minAngle <= maxAngle"):
            op.rayDistance(K1, D, 1.0, K2, D, 1.0, minAngle=95, maxAngle=30)

    def test_a_point_behind_the_vertex_is_reported_not_raised(self):
        pixels, _, valid = op.projectPoints(np.array([[0.0, 0, -1], [0, 0, 1]]), self.K)
        self.assertEqual(valid.ravel().tolist(), [0, 255])
        self.assertTrue(np.all(np.isnan(pixels[0])))

    def test_every_layout_gives_the_same_pixels_and_keeps_the_depth(self):
        rays = random_directions(20)
        reference, _, _ = op.projectPoints(rays, self.K)
        for name, points in layouts(rays).items():
            with self.subTest(layout=name):
                pixels, _, _ = op.projectPoints(points, self.K)
                self.assertEqual(pixels.dtype, np.float32 if points.dtype == np.float32
                                 else np.float64)
                tolerance = 1e-3 if points.dtype == np.float32 else 1e-12
                np.testing.assert_allclose(pixels.reshape(-1, 2), reference.reshape(-1, 2),
                                           atol=tolerance)
                back = op.backprojectPoints(pixels, self.K)
                np.testing.assert_allclose(back.reshape(-1, 3), rays, atol=10 * tolerance)

    def test_bad_camera_matrices_raise_with_their_reason(self):
        rays = random_directions(3)
        assert_raises_cv(self, "must be 3x3", op.projectPoints, rays, np.eye(2))
        bad = np.array(self.K)
        bad[2, 0] = 1
        assert_raises_cv(self, "last row (0, 0, 1)", op.decomposeCameraMatrix, bad)
        assert_raises_cv(self, "focal length must be positive", op.composeCameraMatrix,
                         -1.0, (0.0, 0.0))
        assert_raises_cv(self, "points must be CV_32F or CV_64F", op.projectPoints,
                         rays.astype(np.int32), self.K)

    def test_camera_file_round_trip(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "camera.yml")
            deviations = np.array([0.5, 0.4, 0.3, 0.0, 0.0])
            op.writeCameraFile(path, self.K, (640, 480), 0.25, deviations)
            K, size = op.readCameraFile(path)
            np.testing.assert_allclose(K, self.K, rtol=1e-12)
            self.assertEqual(tuple(size), (640, 480))
            fs = cv.FileStorage(path, cv.FILE_STORAGE_READ)
            self.assertEqual(fs.getNode("camera_model").string(), "paracatadioptric")
            self.assertEqual(fs.getNode("xi").real(), 1.0)
            np.testing.assert_allclose(fs.getNode("std_deviations").mat().ravel(), deviations)
            fs.release()

    def test_a_missing_camera_file_raises(self):
        assert_raises_cv(self, "cannot open camera file", op.readCameraFile,
                         "/nonexistent/omnipara/camera.yml")


class LineImageTest(unittest.TestCase):
    K = op.composeCameraMatrix(120.0, (300.0, 250.0))

    def test_fit_circle_on_an_arc_in_every_layout(self):
        t = np.linspace(0.2, 1.6, 30)
        arc = np.stack([50 + 80 * np.cos(t), -20 + 80 * np.sin(t)], axis=1)
        for name, points in layouts(arc).items():
            with self.subTest(layout=name):
                A, D, E, F = op.fitCircle(points)
                self.assertGreater(A, 0)
                tolerance = 1e-3 if points.dtype == np.float32 else 1e-9
                np.testing.assert_allclose([-D / (2 * A), -E / (2 * A), 1 / (2 * A)],
                                           [50, -20, 80], atol=tolerance)
                np.testing.assert_allclose(D * D + E * E - 4 * A * F, 1, rtol=1e-9)

    def test_fit_circle_returns_a_straight_line_with_A_zero(self):
        points = np.stack([np.linspace(0, 10, 8), 2 * np.linspace(0, 10, 8) + 1], axis=1)
        A, D, E, F = op.fitCircle(points, op.CIRCLE_FIT_HYPER)
        self.assertAlmostEqual(A, 0, places=12)
        np.testing.assert_allclose(D * points[:, 0] + E * points[:, 1] + F, 0, atol=1e-9)

    def test_conic_and_normal_are_inverse_and_the_fit_recovers_the_plane(self):
        lines, K, normals, noise_free = simulate(seed=3, numLines=5)
        for i in range(5):
            n = normals[i]
            conic = op.lineImageConic(n, K)
            np.testing.assert_allclose(op.lineImageNormal(conic, K), n, atol=1e-9)
            q = np.hstack([noise_free[i], np.ones((len(noise_free[i]), 1))])
            residual = np.einsum("ij,jk,ik->i", q, np.asarray(conic), q)
            np.testing.assert_allclose(residual, 0, atol=1e-9)
            np.testing.assert_allclose(op.fitLineImage(noise_free[i], K), n, atol=1e-7)
            rms, distances = op.lineImageDistances(noise_free[i], n, K)
            self.assertEqual(distances.shape, (len(noise_free[i]), 1))
            self.assertLess(rms, 1e-9)

    def test_too_few_or_non_finite_points_raise(self):
        assert_raises_cv(self, "NaN or Inf", op.fitCircle,
                         np.array([[0.0, 1], [1, np.nan], [2, 3]]))
        assert_raises_cv(self, "points must be Nx2", op.fitCircle, np.zeros((4, 3)))


class SimulationTest(unittest.TestCase):
    def test_params_are_the_papers_and_writable(self):
        params = op.SimulationParams()
        self.assertEqual((params.numLines, params.pointsPerLine, params.focalLength,
                          params.noiseSigma, params.fieldOfView), (20, 20, 120, 1, 180))
        params.numLines = 7
        params.aspectRatio = 1.2
        self.assertEqual((params.numLines, params.aspectRatio), (7, 1.2))

    def test_scene_shapes_and_seed(self):
        lines, K, normals, noise_free = simulate(seed=5, numLines=7, pointsPerLine=9)
        self.assertEqual(len(lines), 7)
        self.assertEqual(len(noise_free), 7)
        for points in lines:
            self.assertEqual((points.shape, points.dtype), ((9, 2), np.float64))
        self.assertEqual(K.shape, (3, 3))
        self.assertEqual(normals.shape, (7, 3))
        np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1, rtol=1e-12)
        self.assertTrue(np.all(normals[:, 2] >= 0))
        again = simulate(seed=5, numLines=7, pointsPerLine=9)[0]
        other = simulate(seed=6, numLines=7, pointsPerLine=9)[0]
        self.assertTrue(all(np.array_equal(a, b) for a, b in zip(lines, again)))
        self.assertFalse(np.array_equal(lines[0], other[0]))
        # 1 px noise on each coordinate: the noisy points are around it from the true ones.
        noise = np.concatenate([a - b for a, b in zip(lines, noise_free)])
        self.assertTrue(0.7 < noise.std() < 1.3, noise.std())


class CalibrationTest(unittest.TestCase):
    @staticmethod
    def truth(K):
        f, center, aspect, skew = op.decomposeCameraMatrix(K)
        return np.array([f, center[0], center[1], aspect, skew])

    def test_calibrates_the_papers_scene_within_its_deviations(self):
        lines, trueK, _, _ = simulate(seed=0)
        rms, K, sd, per_line, inliers = op.calibrateParacatadioptric(
            lines, None, KNOWN_ASPECT, CRITERIA)
        self.assertEqual(sd.shape, (5, 1))
        self.assertEqual(per_line.shape, (20, 1))
        self.assertEqual(inliers.ravel().tolist(), [1] * 20)
        error = self.truth(K) - self.truth(trueK)
        sd = sd.ravel()
        # The fixed aspect ratio and skew are exact and their deviations zero.
        np.testing.assert_array_equal(error[3:], [0, 0])
        np.testing.assert_array_equal(sd[3:], [0, 0])
        # f, cx, cy: within 4 reported standard deviations (which are a pixel or so here).
        self.assertTrue(np.all(sd[:3] > 0) and np.all(sd[:3] < 5), sd)
        self.assertTrue(np.all(np.abs(error[:3]) < 4 * sd[:3]), (error, sd))
        # 1 px noise per coordinate: the RMS distance to the line images is near 1.
        self.assertTrue(0.7 < rms < 1.3, rms)

    def test_estimates_aspect_ratio_and_skew(self):
        lines, trueK, _, _ = simulate(seed=2, aspectRatio=1.1, skew=0.02, numLines=30)
        rms, K, sd, _, _ = op.calibrateParacatadioptric(lines, np.eye(3), 0, CRITERIA)
        error = np.abs(self.truth(K) - self.truth(trueK))
        sd = sd.ravel()
        self.assertTrue(np.all(sd > 0), sd)
        self.assertTrue(np.all(error < 4 * sd), (error, sd))

    def test_closed_form_from_python_leaves_the_deviations_empty(self):
        # The bindings request every output; the closed form has no deviations to give.
        lines, trueK, _, _ = simulate(seed=0)
        rms, K, sd, per_line, _ = op.calibrateParacatadioptric(
            lines, None, KNOWN_ASPECT | op.CALIB_CLOSED_FORM)
        self.assertIsNone(sd)
        self.assertEqual(per_line.shape, (20, 1))
        self.assertLess(abs(self.truth(K)[0] - self.truth(trueK)[0]), 10)

    def test_use_intrinsic_guess_keeps_the_fixed_values(self):
        lines, _, _, _ = simulate(seed=4, aspectRatio=1.2)
        guess = op.composeCameraMatrix(100.0, (0.0, 0.0), 1.2, 0.0)
        _, K, _, _, _ = op.calibrateParacatadioptric(
            lines, guess, KNOWN_ASPECT | op.CALIB_USE_INTRINSIC_GUESS)
        self.assertAlmostEqual(self.truth(K)[3], 1.2, places=12)

    def test_robust_rejects_an_arc_of_another_circle(self):
        lines, trueK, _, _ = simulate(seed=7)
        t = np.linspace(0, 1.5, 20)
        lines = list(lines) + [np.stack([40 * np.cos(t) + 5, 40 * np.sin(t) - 7], axis=1)]
        _, K, _, _, inliers = op.calibrateParacatadioptric(
            lines, None, KNOWN_ASPECT | op.CALIB_ROBUST)
        self.assertEqual(inliers.ravel().tolist(), [1] * 20 + [0])
        self.assertLess(abs(self.truth(K)[0] - self.truth(trueK)[0]), 5)

    def test_every_layout_of_the_line_images_gives_the_same_camera(self):
        lines, _, _, _ = simulate(seed=1, numLines=8)
        reference = op.calibrateParacatadioptric(lines, None)[1]
        for name in layouts(lines[0]):
            with self.subTest(layout=name):
                converted = [layouts(points)[name] for points in lines]
                K = op.calibrateParacatadioptric(converted, None)[1]
                tolerance = 1e-2 if name == "float32" else 1e-9
                np.testing.assert_allclose(K, reference, atol=tolerance)

    def test_reads_the_bundled_scene(self):
        fs = cv.FileStorage(os.path.join(DATA_DIR, "simulated_lines.yml"), cv.FILE_STORAGE_READ)
        self.assertTrue(fs.isOpened())
        node = fs.getNode("lines")
        lines = [node.at(i).mat() for i in range(node.size())]
        trueK = fs.getNode("true_camera_matrix").mat()
        fs.release()
        self.assertEqual(len(lines), 20)
        rms, K, sd, _, _ = op.calibrateParacatadioptric(lines, None)
        error = np.abs(self.truth(K) - self.truth(trueK))[:3]
        self.assertTrue(np.all(error < 4 * sd.ravel()[:3]), (error, sd))

    def test_bad_input_raises_with_the_line_image_at_fault(self):
        lines, _, _, _ = simulate(seed=0, numLines=4)
        assert_raises_cv(self, "need at least 3 line images, got 2",
                         op.calibrateParacatadioptric, lines[:2], None)
        short = list(lines)
        short[2] = short[2][:2]
        assert_raises_cv(self, "line image 2 has 2 points", op.calibrateParacatadioptric,
                         short, None)
        repeated = list(lines)
        repeated[1] = np.vstack([repeated[1], repeated[1][:1]])
        assert_raises_cv(self, "line image 1 has a repeated point",
                         op.calibrateParacatadioptric, repeated, None)
        assert_raises_cv(self, "unknown flags 0x400", op.calibrateParacatadioptric, lines,
                         None, 1 << 10)

    def test_cramer_rao_bound(self):
        _, K, _, noise_free = simulate(seed=0)
        sd, covariance = op.computeCramerRaoBound(noise_free, K, 1.0, KNOWN_ASPECT)
        self.assertEqual((sd.shape, covariance.shape), ((5, 1), (5, 5)))
        np.testing.assert_allclose(sd.ravel() ** 2, np.diag(covariance), rtol=1e-12)
        self.assertTrue(np.all(sd[:3] > 0) and np.all(sd[3:] == 0), sd)
        # The bound scales with the noise.
        sd2, _ = op.computeCramerRaoBound(noise_free, K, 2.0, KNOWN_ASPECT)
        np.testing.assert_allclose(sd2, 2 * sd, rtol=1e-9)
        assert_raises_cv(self, "sigma must be positive", op.computeCramerRaoBound,
                         noise_free, K, 0.0, KNOWN_ASPECT)


class UnwarpTest(unittest.TestCase):
    K = op.composeCameraMatrix(120.0, (320.0, 240.0))
    SRC_SIZE = (640, 480)

    @staticmethod
    def smooth_image(size, channels=3):
        """A smooth 8-bit image (gradients of at most 3 gray levels per pixel), so that a
        1/32-pixel difference in a coordinate moves a value by less than one level."""
        w, h = size
        x, y = np.meshgrid(np.arange(w), np.arange(h))
        planes = [(x * 0.3 + y * 0.1) % 256, 128 + 100 * np.sin(x / 40.0) * np.cos(y / 30.0),
                  (255 - y * 0.5) % 256]
        return np.dstack(planes[:channels]).astype(np.uint8)

    def perspective_maps(self, R, m1type=cv.CV_32FC1):
        size = (160, 120)
        newK = op.perspectiveViewMatrix(size, 90.0)
        map1, map2 = op.initUnwarpMaps(self.K, None, 1.0, R, newK, size, m1type)
        return size, newK, map1, map2

    def test_view_matrices_follow_their_formulas(self):
        newK = np.asarray(op.perspectiveViewMatrix((160, 120), 90.0))
        np.testing.assert_allclose(newK, [[80, 0, 79.5], [0, 80, 59.5], [0, 0, 1]], atol=1e-12)
        pano = np.asarray(op.panoramaViewMatrix((720, 101), -60.0, 10.0))
        fy = 100 / (np.tan(np.radians(10)) - np.tan(np.radians(-60)))
        np.testing.assert_allclose(pano, [[720 / (2 * np.pi), 0, 360],
                                          [0, fy, fy * np.tan(np.radians(10))], [0, 0, 1]],
                                   rtol=1e-12)
        longlat = np.asarray(op.longLatViewMatrix((360, 181), -90.0, 90.0))
        np.testing.assert_allclose(longlat, [[0, -360 / (2 * np.pi), 180],
                                             [180 / np.pi, 0, 0], [0, 0, 1]], atol=1e-12)
        np.testing.assert_allclose(op.longLatViewRotation(0), [[0, 0, 1], [-1, 0, 0], [0, -1, 0]],
                                   atol=1e-15)
        np.testing.assert_allclose(op.longLatViewRotation(30),
                                   np.asarray(op.longLatViewRotation()) @ op.viewRotation(30, 0, 0),
                                   atol=1e-15)
        np.testing.assert_allclose(op.viewRotation(0, 0, 0), np.eye(3), atol=1e-15)
        R = np.asarray(op.viewRotation(30, 40, 10))
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        self.assertAlmostEqual(np.linalg.det(R), 1, places=12)

    def test_maps_are_the_projection_of_the_view_rays(self):
        R = np.asarray(op.viewRotation(30, 40, 0))
        size, newK, map1, map2 = self.perspective_maps(R)
        self.assertEqual((map1.shape, map1.dtype), ((120, 160), np.float32))
        self.assertEqual((map2.shape, map2.dtype), ((120, 160), np.float32))
        u, v = np.meshgrid(np.arange(size[0]), np.arange(size[1]))
        pixels = np.stack([u.ravel(), v.ravel(), np.ones(u.size)], axis=1)
        # R takes the scene frame to the view's; the camera frame is the scene's with y reversed.
        rays = (R.T @ np.linalg.inv(newK) @ pixels.T).T * CAMERA_FROM_SCENE
        expected, _, valid = op.projectPoints(rays, self.K)
        self.assertTrue(np.all(valid == 255))
        expected = expected.reshape(size[1], size[0], 2)
        np.testing.assert_allclose(map1, expected[..., 0], atol=1e-3)
        np.testing.assert_allclose(map2, expected[..., 1], atol=1e-3)
        # The other map types hold the same coordinates.
        _, _, xy, none = self.perspective_maps(R, cv.CV_32FC2)
        self.assertIsNone(none)
        np.testing.assert_array_equal(xy, np.dstack([map1, map2]))

    def test_the_centre_of_a_view_along_the_axis_is_the_mirror_centre(self):
        _, _, map1, map2 = self.perspective_maps(None)
        # The four pixels around the view's center (79.5, 59.5) surround (320, 240).
        np.testing.assert_allclose(map1[59:61, 79:81].mean(), 320, atol=1e-3)
        np.testing.assert_allclose(map2[59:61, 79:81].mean(), 240, atol=1e-3)

    def test_views_take_the_scene_frame_and_the_flag_gives_omnidirs(self):
        """With R = I a view shows the source reflected top to bottom (the mirror's reflection
        undone); VIEW_CAMERA_FRAME gives cv::omnidir's maps, the source as it is: the same
        maps, their rows in reverse order."""
        size = (160, 120)
        newK = op.perspectiveViewMatrix(size, 90.0)
        scene_x, scene_y = op.initUnwarpMaps(self.K, None, 1.0, None, newK, size, cv.CV_32FC1)
        camera_x, camera_y = op.initUnwarpMaps(
            self.K, None, 1.0, None, newK, size, cv.CV_32FC1,
            view=op.VIEW_PERSPECTIVE | op.VIEW_CAMERA_FRAME)
        self.assertLess(scene_y[110, 80], 240 - 50)  # the view's bottom: the image's top
        self.assertGreater(camera_y[110, 80], 240 + 50)
        np.testing.assert_allclose(scene_x, camera_x[::-1], atol=1e-3)
        np.testing.assert_allclose(scene_y, camera_y[::-1], atol=1e-3)

    def test_unwarper_from_maps_equals_remap(self):
        _, _, map1, map2 = self.perspective_maps(np.asarray(op.viewRotation(-20, 60, 0)))
        # A view into a larger image, as apply() allows.
        big = self.smooth_image((700, 500))
        src = big[10:490, 30:670]
        self.assertFalse(src.flags["C_CONTIGUOUS"])
        unwarper = op.Unwarper.create(map1, map2, self.SRC_SIZE, cv.CV_8UC3)
        self.assertEqual(tuple(unwarper.dstSize()), (160, 120))
        self.assertEqual(tuple(unwarper.srcSize()), self.SRC_SIZE)
        self.assertEqual(unwarper.srcType(), cv.CV_8UC3)
        dst = unwarper.apply(src)
        reference = cv.remap(np.ascontiguousarray(src), map1, map2, cv.INTER_LINEAR,
                             borderMode=cv.BORDER_CONSTANT)
        self.assertEqual((dst.shape, dst.dtype), (reference.shape, np.uint8))
        self.assertLessEqual(np.abs(dst.astype(int) - reference).max(), 1)

    def test_a_view_unwarper_follows_its_rotation(self):
        size = (160, 120)
        newK = op.perspectiveViewMatrix(size, 90.0)
        src = self.smooth_image(self.SRC_SIZE, 1)[..., 0]
        unwarper = op.Unwarper.createView(self.K, None, 1.0, op.VIEW_PERSPECTIVE, newK, size,
                                          self.SRC_SIZE, cv.CV_8UC1)
        for yaw, pitch in [(0, 0), (45, 50), (-120, 70)]:
            with self.subTest(yaw=yaw, pitch=pitch):
                R = np.asarray(op.viewRotation(yaw, pitch, 0))
                unwarper.setRotation(R)
                dst = unwarper.apply(src)
                map1, map2 = op.initUnwarpMaps(self.K, None, 1.0, R, newK, size, cv.CV_32FC1)
                reference = cv.remap(src, map1, map2, cv.INTER_LINEAR,
                                     borderMode=cv.BORDER_CONSTANT)
                self.assertLessEqual(np.abs(dst.astype(int) - reference).max(), 2)

    def test_panorama_of_the_whole_field_of_view(self):
        size = (360, 90)
        pano = op.panoramaViewMatrix(size, -80.0, 0.0)
        map1, map2 = op.initUnwarpMaps(self.K, None, 1.0, None, pano, size, cv.CV_32FC1,
                                       view=op.VIEW_CYLINDRICAL)
        # The top row is the horizon: the circle of radius 2f around the mirror center.
        radius = np.hypot(map1[0] - 320, map2[0] - 240)
        np.testing.assert_allclose(radius, 240, atol=1e-2)

    def test_errors_are_raised_with_their_reason(self):
        _, _, map1, map2 = self.perspective_maps(None)
        assert_raises_cv(self, "source images must be CV_8UC1, CV_8UC3 or CV_8UC4",
                         op.Unwarper.create, map1, map2, self.SRC_SIZE, cv.CV_32FC1)
        assert_raises_cv(self, "a CV_32FC2 map1 takes an empty map2", op.Unwarper.create,
                         np.dstack([map1, map2]), map2, self.SRC_SIZE, cv.CV_8UC1)
        unwarper = op.Unwarper.create(map1, map2, self.SRC_SIZE, cv.CV_8UC1)
        assert_raises_cv(self, "no camera to turn", unwarper.setRotation, np.eye(3))
        assert_raises_cv(self, "expected a 640x480", unwarper.apply, np.zeros((10, 10), np.uint8))
        assert_raises_cv(self, "horizontalFov must be", op.perspectiveViewMatrix, (10, 10), 180.0)


class MirrorBoundaryTest(unittest.TestCase):
    CENTER = (203.37, 151.81)
    RADIUS = 131.6

    @classmethod
    def device_image(cls, size=(400, 320)):
        """A drawn device, 4x supersampled: the bright disc of the mirror with dark spokes, the
        camera's lens at its center, the black mount around the rim and the grey housing."""
        s = 4
        big = np.full((size[1] * s, size[0] * s), 40, np.uint8)
        c = (int(round((cls.CENTER[0] + 0.5 - 0.5 / s) * s * 16)),
             int(round((cls.CENTER[1] + 0.5 - 0.5 / s) * s * 16)))
        r = cls.RADIUS * s * 16
        cv.circle(big, c, int(round(1.3 * r)), 8, -1, cv.LINE_8, 4)
        cv.circle(big, c, int(round(r)), 200, -1, cv.LINE_8, 4)
        cv.circle(big, c, int(round(0.15 * r)), 5, -1, cv.LINE_8, 4)
        return cv.resize(big, size, interpolation=cv.INTER_AREA)

    def test_finds_the_rim_of_a_drawn_device(self):
        rim = op.detectMirrorBoundary(self.device_image())
        np.testing.assert_allclose(rim[:2], self.CENTER, atol=0.1)
        self.assertAlmostEqual(rim[2], self.RADIUS, delta=0.15)
        # Colour and float images give the same rim; a mask of the disc keeps it.
        image = self.device_image()
        colour = np.dstack([image] * 3)
        np.testing.assert_allclose(op.detectMirrorBoundary(colour), rim, atol=0.02)
        np.testing.assert_allclose(op.detectMirrorBoundary(image.astype(np.float32) / 255), rim,
                                   atol=0.02)
        mask = np.zeros_like(image)
        cv.circle(mask, (203, 152), 136, 255, -1)
        np.testing.assert_allclose(op.detectMirrorBoundary(image, mask), rim, atol=0.1)

    def test_the_rim_is_the_image_of_the_rays_at_half_the_field_of_view(self):
        rim = (310.2, 245.7, 230.0)
        for fov in (120.0, 180.0, 210.0):
            K = op.calibrateFromMirrorBoundary(rim, fov)
            f, center, aspect, skew = op.decomposeCameraMatrix(K)
            np.testing.assert_allclose(center, rim[:2])
            theta = np.radians(fov / 2)
            phi = np.linspace(0, 2 * np.pi, 7, endpoint=False)
            rays = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                             np.full_like(phi, np.cos(theta))], axis=1)
            pixels = op.projectPoints(rays, K)[0].reshape(-1, 2)
            np.testing.assert_allclose(np.hypot(pixels[:, 0] - rim[0], pixels[:, 1] - rim[1]),
                                       rim[2], atol=1e-9)
        f, _, _, _ = op.decomposeCameraMatrix(op.calibrateFromMirrorBoundary(rim, 180.0))
        self.assertAlmostEqual(f, 115.0)

    def test_errors_are_raised_with_their_reason(self):
        image = self.device_image()
        assert_raises_cv(self, "field of view must be in (0, 360)",
                         op.calibrateFromMirrorBoundary, (320, 240, 200), 360.0)
        assert_raises_cv(self, "positive radius", op.calibrateFromMirrorBoundary,
                         (320, 240, 0), 180.0)
        assert_raises_cv(self, "the mask is 10x10", op.detectMirrorBoundary, image,
                         np.ones((10, 10), np.uint8))
        assert_raises_cv(self, "uniform", op.detectMirrorBoundary,
                         np.full((100, 100), 7, np.uint8))


class RectificationTest(unittest.TestCase):
    """Plane orientation from sets of parallel lines (section 3.2), grouping, rectifying maps."""

    K = op.composeCameraMatrix(150.0, (320.4, 239.7))

    @classmethod
    def plane(cls, sigma=0.0, seed=0):
        """A plane facing the camera (normal N towards the viewpoint), 25 degrees from the mirror
        axis, with two families of six parallel lines 70 degrees apart."""
        rng = np.random.default_rng(seed)
        t = np.radians(25)
        N = np.array([0.0, np.sin(t), -np.cos(t)])
        e1 = np.array([1.0, 0.0, 0.0])
        e2 = np.cross(N, e1)
        lines, groups, dirs = [], [], []
        for g, phi in enumerate([0.4, 0.4 + np.radians(70)]):
            u = np.cos(phi) * e1 + np.sin(phi) * e2
            w = np.cross(N, u)
            dirs.append(u)
            for k in range(6):
                base = -1.5 * N + (0.13 + 0.6 * (k - 3)) * w
                X = base + np.linspace(-6, 6, 40)[:, None] * u
                X = X[X[:, 2] > 0.05 * np.linalg.norm(X, axis=1)]
                pixels, _, _ = op.projectPoints(X, cls.K)
                pixels = pixels.reshape(-1, 2) + rng.normal(0, sigma, (len(X), 2))
                lines.append(pixels)
                groups.append(g)
        return lines, np.array(groups, np.int32), N, dirs

    def test_every_function_is_wrapped(self):
        for name in ["estimatePlaneOrientation", "groupParallelLineImages", "planeViewRotation",
                     "initRectifyMaps"]:
            self.assertTrue(callable(getattr(op, name, None)), name)
        self.assertEqual(op.PLANE_CLOSED_FORM, 1)

    def test_normal_is_exact_without_noise(self):
        lines, groups, N, dirs = self.plane()
        for flags in (0, op.PLANE_CLOSED_FORM):
            rms, normal, std, vps, horizon = op.estimatePlaneOrientation(
                lines, groups, self.K, flags=flags)
            self.assertLess(rms, 1e-8)
            # The normal in the scene frame, N in the camera frame of the lines.
            np.testing.assert_allclose(normal.ravel(), N * CAMERA_FROM_SCENE, atol=1e-9)
            self.assertEqual(vps.shape[0], 4)
            horizon_expected = np.asarray(op.lineImageConic(N, self.K))
            self.assertLess(min(np.abs(horizon - horizon_expected).max(),
                                np.abs(horizon + horizon_expected).max()), 1e-9)
            if flags:
                self.assertIsNone(std)
            else:
                self.assertEqual(std.shape, (3, 1))
        # Vanishing points: the images of +-u, u with u_z >= 0 first.
        u = dirs[0] if dirs[0][2] >= 0 else -dirs[0]
        expected, _, _ = op.projectPoints(np.array([u, -u]), self.K)
        np.testing.assert_allclose(vps[:2].reshape(-1, 2), expected.reshape(-1, 2), atol=1e-6)

    def test_noisy_normal_is_within_its_deviation_and_float32_works(self):
        lines, groups, N, _ = self.plane(sigma=0.5, seed=3)
        lines32 = [l.astype(np.float32).reshape(-1, 1, 2) for l in lines]
        rms, normal, std, _, _ = op.estimatePlaneOrientation(lines32, groups, self.K)
        self.assertGreater(rms, 0.3)
        self.assertLess(rms, 0.7)
        err = np.arccos(np.clip(normal.ravel() @ (N * CAMERA_FROM_SCENE), -1, 1))
        self.assertLess(err, 4 * np.linalg.norm(std) + 1e-9)
        self.assertLess(np.degrees(err), 0.5)

    def test_grouping_finds_the_families(self):
        lines, groups, N, _ = self.plane(sigma=0.2, seed=4)
        params = op.LineGroupingParams()
        self.assertEqual((params.angleTolerance, params.minLines, params.maxGroups), (0.5, 3, 0))
        count, found, directions = op.groupParallelLineImages(lines, self.K, params=params)
        self.assertEqual(count, 2)
        found = found.ravel()
        self.assertEqual(found.dtype, np.int32)
        same = found == found[0]
        np.testing.assert_array_equal(same, groups == groups[0])
        self.assertEqual(directions.shape[0], 2)
        _, normal, _, _, _ = op.estimatePlaneOrientation(lines, found, self.K)
        self.assertLess(np.degrees(np.arccos(np.clip(normal.ravel() @ (N * CAMERA_FROM_SCENE),
                                                     -1, 1))), 0.5)

    def test_rectify_maps_look_straight_at_the_plane(self):
        _, _, N, _ = self.plane()
        R = np.asarray(op.planeViewRotation(N, 30.0))
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(R[2], -N, atol=1e-12)
        size = (200, 150)
        map1, map2, newK, R2 = op.initRectifyMaps(self.K, N, size, 90.0, cv.CV_32FC1, angle=30.0,
                                                  offset=(0.1, 0.0))
        self.assertEqual(map1.shape, (150, 200))
        np.testing.assert_allclose(R2, R, atol=1e-15)
        np.testing.assert_allclose(newK, [[90, 0, 99.5 - 9], [0, 90, 74.5], [0, 0, 1]], atol=1e-12)
        ref1, ref2 = op.initUnwarpMaps(self.K, None, 1.0, R, newK, size, cv.CV_32FC1)
        np.testing.assert_array_equal(map1, ref1)
        np.testing.assert_array_equal(map2, ref2)
        unwarper = op.Unwarper.create(map1, map2, (640, 480), cv.CV_8UC1)
        self.assertEqual(unwarper.apply(np.zeros((480, 640), np.uint8)).shape, (150, 200))

    def test_errors_are_raised_with_their_reason(self):
        lines, groups, _, _ = self.plane()
        assert_raises_cv(self, "at least two sets", op.estimatePlaneOrientation, lines,
                         np.zeros(len(lines), np.int32), self.K)
        family = [l for l, g in zip(lines, groups) if g == 0]
        assert_raises_cv(self, "directions of the sets coincide", op.estimatePlaneOrientation,
                         family, np.arange(len(family), dtype=np.int32) % 2, self.K)
        assert_raises_cv(self, "coincide, so the axis", op.estimatePlaneOrientation,
                         [lines[0], lines[0].copy(), lines[-1], lines[-2]],
                         np.array([0, 0, 1, 1], np.int32), self.K)
        params = op.LineGroupingParams()
        params.minLines = 2
        assert_raises_cv(self, "minLines must be at least 3", op.groupParallelLineImages, lines,
                         self.K, params=params)
        assert_raises_cv(self, "scale must be positive", op.initRectifyMaps, self.K,
                         np.array([0.0, 0.0, -1.0]), (10, 10), 0.0, cv.CV_32FC1)
        assert_raises_cv(self, "normal must be finite and not zero", op.planeViewRotation,
                         np.zeros(3))


class ContractsTest(unittest.TestCase):
    """Every numpy layout of an argument gives exactly what the contiguous float64 one gives
    (the same numbers: float32 data is compared with its float64 copy), and what cannot be used
    raises cv2.error naming the function and what it expected."""
    K = op.composeCameraMatrix(120.0, (320.0, 240.0), 1.1, 0.02)

    @staticmethod
    def float_exact(a):
        """a rounded to float32, as float64: every layout then holds the same values."""
        return np.asarray(a, dtype=np.float32).astype(np.float64)

    @staticmethod
    def point_layouts(points):
        """Non-contiguous and float32 layouts beyond layouts(): steps in both axes, transposed
        copies, a column of a wider (N, M, 2) array, row vectors."""
        out = layouts(points)
        n, c = points.shape
        wide = np.zeros((n, 3, c))
        wide[:, 1, :] = points
        tripled = np.zeros((3 * n, 2 * c), np.float32)
        tripled[::3, ::2] = points
        out.update({
            "transposed_twice": np.ascontiguousarray(points.T).T,
            "row_vector": np.ascontiguousarray(points).reshape(1, -1, c),
            "channel_column_of_wider": wide[:, 1:2, :],
            "steps_in_both_axes": tripled[::3, ::2],
            "float32_fortran": np.asfortranarray(points, dtype=np.float32),
        })
        return out

    def points(self):
        lines, _, _, _ = simulate(seed=4, numLines=6, pointsPerLine=12)
        return [self.float_exact(m) for m in lines]

    def test_the_layouts_are_what_they_say(self):
        points = self.points()[0]
        for name, a in self.point_layouts(points).items():
            with self.subTest(layout=name):
                if name not in ("float64", "float32", "channels", "row_vector"):
                    self.assertFalse(a.flags["C_CONTIGUOUS"])
                np.testing.assert_array_equal(a.reshape(-1, 2), points)

    def test_fits_are_identical_for_every_layout(self):
        points = self.points()[0]
        circle = op.fitCircle(points)
        normal = op.fitLineImage(points, self.K)
        rms, distances = op.lineImageDistances(points, normal, self.K)
        for name, a in self.point_layouts(points).items():
            with self.subTest(layout=name):
                np.testing.assert_array_equal(op.fitCircle(a), circle)
                np.testing.assert_array_equal(op.fitLineImage(a, self.K), normal)
                rms_a, distances_a = op.lineImageDistances(a, normal, self.K)
                self.assertEqual(rms_a, rms)
                np.testing.assert_array_equal(distances_a, distances)

    def test_rays_are_identical_for_every_layout_in_the_depth_of_the_points(self):
        points = self.points()[1]
        rays = op.backprojectPoints(points, self.K).reshape(-1, 3)
        for name, a in self.point_layouts(points).items():
            with self.subTest(layout=name):
                back = op.backprojectPoints(a, self.K)
                self.assertEqual(back.dtype, a.dtype)
                np.testing.assert_array_equal(back.reshape(-1, 3), rays.astype(a.dtype))

    def test_calibration_is_identical_for_a_mixed_list_of_layouts(self):
        lines = self.points()
        criteria = (cv.TERM_CRITERIA_COUNT, 20, 0)
        rms, K, deviations, errors, _ = op.calibrateParacatadioptric(lines, None, KNOWN_ASPECT,
                                                                     criteria)
        names = list(self.point_layouts(lines[0]))
        mixed = [self.point_layouts(m)[names[i % len(names)]] for i, m in enumerate(lines)]
        rms2, K2, deviations2, errors2, _ = op.calibrateParacatadioptric(mixed, None,
                                                                         KNOWN_ASPECT, criteria)
        self.assertEqual(rms2, rms)
        np.testing.assert_array_equal(K2, K)
        np.testing.assert_array_equal(deviations2, deviations)
        np.testing.assert_array_equal(errors2, errors)

    def test_camera_matrices_in_any_layout_are_the_same_camera(self):
        points = self.points()[2]
        K = np.asarray(self.K)
        big = np.zeros((6, 7))
        big[1:4, 2:5] = K
        expected = op.fitLineImage(points, K)
        for name, k in {"fortran": np.asfortranarray(K), "view": big[1:4, 2:5],
                        "transposed_twice": np.ascontiguousarray(K.T).T}.items():
            with self.subTest(layout=name):
                self.assertFalse(k.flags["C_CONTIGUOUS"])
                np.testing.assert_array_equal(op.fitLineImage(points, k), expected)
        K32 = K.astype(np.float32)
        np.testing.assert_array_equal(op.fitLineImage(points, K32),
                                      op.fitLineImage(points, K32.astype(np.float64)))

    def test_unwarp_arguments_in_any_layout_give_the_same_maps(self):
        size = (64, 48)
        newK = np.asarray(op.perspectiveViewMatrix(size, 100.0))
        D = np.array([0.01, -0.002, 0.001, 0.0005])
        rvec = np.array([0.3, -0.5, 0.2])
        expected, _ = op.initUnwarpMaps(self.K, D, 1.0, rvec, newK, size, cv.CV_32FC2)
        wide = np.zeros((4, 3))
        wide[:, 1] = D
        rwide = np.zeros((3, 3))
        rwide[:, 2] = rvec
        for name, (d, r, nk) in {
                "columns_of_wider": (wide[:, 1:2], rwide[:, 2:3], np.asfortranarray(newK)),
                "row_vectors": (D.reshape(1, 4), rvec.reshape(1, 3), newK),
                "strided": (np.repeat(D, 2)[::2], np.repeat(rvec, 3)[::3], newK)}.items():
            with self.subTest(layout=name):
                maps, _ = op.initUnwarpMaps(self.K, d, 1.0, r, nk, size, cv.CV_32FC2)
                np.testing.assert_array_equal(maps, expected)

    def test_unwarper_takes_any_layout_of_maps_and_images(self):
        size = (64, 48)
        newK = op.perspectiveViewMatrix(size, 100.0)
        map1, map2 = op.initUnwarpMaps(self.K, None, 1.0, op.viewRotation(10, 60, 0), newK,
                                       size, cv.CV_32FC1)
        src = UnwarpTest.smooth_image((640, 480))
        expected = op.Unwarper.create(map1, map2, (640, 480), cv.CV_8UC3).apply(src)
        for name, (m1, m2) in {"fortran": (np.asfortranarray(map1), np.asfortranarray(map2)),
                               "views": (np.pad(map1, 2)[2:-2, 2:-2],
                                         np.pad(map2, 2)[2:-2, 2:-2])}.items():
            with self.subTest(maps=name):
                self.assertFalse(m1.flags["C_CONTIGUOUS"])
                dst = op.Unwarper.create(m1, m2, (640, 480), cv.CV_8UC3).apply(src)
                np.testing.assert_array_equal(dst, expected)
        unwarper = op.Unwarper.create(map1, map2, (640, 480), cv.CV_8UC3)
        doubled = np.repeat(np.repeat(src, 2, axis=0), 2, axis=1)
        for name, image in {"steps": doubled[::2, ::2], "flipped_twice": np.flipud(
                                np.flipud(src).copy()),
                            "transposed_twice": np.ascontiguousarray(
                                src.transpose(1, 0, 2)).transpose(1, 0, 2)}.items():
            with self.subTest(image=name):
                self.assertFalse(image.flags["C_CONTIGUOUS"])
                np.testing.assert_array_equal(unwarper.apply(image), expected)

    def test_what_cannot_be_used_raises_naming_the_function(self):
        points = self.points()[0]
        assert_raises_cv(self, "fitLineImage: points must be Nx2", op.fitLineImage,
                         np.ascontiguousarray(points.T), self.K)
        assert_raises_cv(self, "fitLineImage: camera matrix K must be 3x3", op.fitLineImage,
                         points, np.eye(4))
        bad = np.array(self.K)
        bad[0, 2] = np.nan
        assert_raises_cv(self, "backprojectPoints: camera matrix K contains NaN or Inf",
                         op.backprojectPoints, points, bad)
        assert_raises_cv(self, "calibrateParacatadioptric: line image 1", 
                         op.calibrateParacatadioptric,
                         [points, points.astype(np.int32), points], None)
        assert_raises_cv(self, "initUnwarpMaps: the maps' size must have sides in",
                         op.initUnwarpMaps, self.K, None, 1.0, None, np.eye(3),
                         (100000, 100000), cv.CV_32FC1)
        assert_raises_cv(self, "perspectiveViewMatrix: the size must have sides in",
                         op.perspectiveViewMatrix, (40000, 30000), 90.0)
        assert_raises_cv(self, "initUnwarpMaps: the maps' size must have at most",
                         op.initUnwarpMaps, self.K, None, 1.0, None, np.eye(3),
                         (32767, 32767), cv.CV_32FC1)
        unwarper = op.Unwarper.create(*op.initUnwarpMaps(
            self.K, None, 1.0, None, op.perspectiveViewMatrix((8, 8), 90.0), (8, 8),
            cv.CV_32FC1), (640, 480), cv.CV_8UC3)
        assert_raises_cv(self, "Unwarper::apply: expected a 640x480 CV_8UC3 image, got 640x480 "
                         "CV_32FC3", unwarper.apply, np.zeros((480, 640, 3), np.float32))


class DetectionTest(unittest.TestCase):
    """detectLineImages and LineImageDetectorParams (detection.hpp) on a bundled render."""

    @classmethod
    def setUpClass(cls):
        cls.image = read_grey_png(os.path.join(DATA_DIR, "render", "detect_grid.png"))
        fs = cv.FileStorage(os.path.join(DATA_DIR, "render", "detect_grid.yml.gz"),
                            cv.FILE_STORAGE_READ)
        cls.K = fs.getNode("camera_matrix").mat()

    def test_params_are_read_and_written(self):
        p = op.LineImageDetectorParams()
        self.assertEqual(p.blurSigma, 0)
        self.assertEqual((p.lowThreshold, p.highThreshold), (20, 50))
        self.assertEqual(p.minArcLength, 25)
        p.inlierThreshold = 0.75
        p.maxLineImages = 7
        self.assertEqual((p.inlierThreshold, p.maxLineImages), (0.75, 7))

    def test_stripe_correction_params(self):
        p = op.LineImageDetectorParams()
        self.assertEqual((p.stripeCorrection, p.imageBlurSigma), (True, -1))
        p.stripeCorrection = False
        p.imageBlurSigma = 0.5
        self.assertEqual((p.stripeCorrection, p.imageBlurSigma), (False, 0.5))
        # Without the correction the edges of the grid's thin bars sit farther from their true
        # line images: the sets' mean signed offsets grow (0.033 to 0.072 px, the bounds of
        # StripeCorrection.PutsTheEdgesOfThinBarsOnTheirTrueEdges/detect_grid).
        fs = cv.FileStorage(os.path.join(DATA_DIR, "render", "detect_grid.yml.gz"),
                            cv.FILE_STORAGE_READ)
        edges = fs.getNode("edges")
        normals = [edges.at(i).getNode("normal").mat().ravel() for i in range(edges.size())
                   if not edges.at(i).getNode("points").empty()]

        def median_offset(params):
            offsets = []
            for s in op.detectLineImages(self.image, None, params=params):
                best = min((op.lineImageDistances(s, n, self.K) for n in normals),
                           key=lambda r: r[0])
                if best[0] < 1.0:
                    offsets.append(abs(float(np.mean(best[1]))))
            return float(np.median(offsets))

        corrected = median_offset(op.LineImageDetectorParams())
        self.assertLess(corrected, 0.05)
        self.assertGreater(median_offset(p), 1.8 * corrected)
        p.imageBlurSigma = 51
        assert_raises_cv(self, "imageBlurSigma", op.detectLineImages, self.image, None, params=p)

    def test_points_lie_on_true_line_images(self):
        sets = op.detectLineImages(self.image, None)
        self.assertGreaterEqual(len(sets), 30)
        lengths = [len(s) for s in sets]
        self.assertEqual(lengths, sorted(lengths, reverse=True))
        good = 0
        for s in sets:
            self.assertEqual(s.dtype, np.float64)
            self.assertEqual(s.shape[1:], (1, 2))
            normal = op.fitLineImage(s, self.K)
            rms = op.lineImageDistances(s, normal, self.K)[0]
            good += rms < 0.5
        self.assertGreaterEqual(good, 0.95 * len(sets))
        # The robust calibration of the sets lands on the true camera.
        _, K, _, _, inliers = op.calibrateParacatadioptric(sets, None, KNOWN_ASPECT | op.CALIB_ROBUST)
        self.assertAlmostEqual(K[0, 0] / 2, self.K[0, 0] / 2, delta=0.005 * self.K[0, 0] / 2)
        self.assertLess(np.hypot(K[0, 2] - self.K[0, 2], K[1, 2] - self.K[1, 2]), 1.0)

    def test_with_k_and_params(self):
        p = op.LineImageDetectorParams()
        p.maxLineImages = 5
        sets = op.detectLineImages(cv.cvtColor(self.image, cv.COLOR_GRAY2BGR), None, K=self.K,
                                   params=p)
        self.assertEqual(len(sets), 5)

    def test_errors_are_raised_with_their_reason(self):
        assert_raises_cv(self, "CV_8UC1 or CV_8UC3", op.detectLineImages,
                         self.image.astype(np.float32), None)
        assert_raises_cv(self, "the mask is", op.detectLineImages, self.image,
                         np.zeros((10, 10), np.uint8))
        bad = self.K.copy()
        bad[0, 2] = np.nan
        assert_raises_cv(self, "NaN", op.detectLineImages, self.image, None, K=bad)
        p = op.LineImageDetectorParams()
        p.minArcLength = 1
        assert_raises_cv(self, "minArcLength", op.detectLineImages, self.image, None, params=p)


class UnifiedModelTest(unittest.TestCase):
    """The camera model with xi and cv::omnidir's distortion (camera.hpp, line_image.hpp)."""
    K = op.composeCameraMatrix(180.0, (512.0, 500.0), 1.02, 0.01)
    D = np.array([-0.06, 0.005, 0.001, -0.0005])
    xi = 0.95

    def unified(self, rays):
        """The unified model of cv::omnidir, written out in numpy."""
        x, y, z = rays.T
        denom = z + self.xi * np.linalg.norm(rays, axis=1)
        mx, my = x / denom, y / denom
        k1, k2, p1, p2 = self.D
        r2 = mx * mx + my * my
        radial = 1 + k1 * r2 + k2 * r2 * r2
        dx = mx * radial + 2 * p1 * mx * my + p2 * (r2 + 2 * mx * mx)
        dy = my * radial + p1 * (r2 + 2 * my * my) + 2 * p2 * mx * my
        K = np.asarray(self.K)
        return np.stack([K[0, 0] * dx + K[0, 1] * dy + K[0, 2], K[1, 1] * dy + K[1, 2]], axis=1)

    def test_projection_follows_the_unified_model(self):
        rays = random_directions(100)
        pixels, jacobian, valid = op.projectPoints(rays, self.K, D=self.D, xi=self.xi)
        np.testing.assert_allclose(pixels.reshape(-1, 2), self.unified(rays), rtol=1e-12)
        self.assertEqual(jacobian.shape, (200, 13))
        self.assertTrue(np.all(valid == 255))
        ideal, _, _ = op.projectPoints(rays, self.K)
        self.assertGreater(np.abs(ideal - pixels).max(), 1.0)

    def test_backprojection_inverts_the_projection(self):
        rays = random_directions(100)
        pixels, _, _ = op.projectPoints(rays, self.K, D=self.D, xi=self.xi)
        back = op.backprojectPoints(pixels, self.K, D=self.D, xi=self.xi)
        np.testing.assert_allclose(back.reshape(-1, 3), rays, atol=1e-10)

    def test_line_images_are_fitted_through_the_distortion(self):
        n = np.array([0.3, -0.4, 0.8])
        n /= np.linalg.norm(n)
        e1 = np.array([0.0, 0, 1]) - n[2] * n
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        t = np.linspace(-1, 1, 40)[:, None]
        rays = np.cos(t) * e1 + np.sin(t) * e2
        pixels, _, _ = op.projectPoints(rays, self.K, D=self.D, xi=self.xi)
        np.testing.assert_allclose(op.fitLineImage(pixels, self.K, self.D, self.xi), n, atol=1e-9)
        rms, distances = op.lineImageDistances(pixels, n, self.K, self.D, self.xi)
        self.assertLess(rms, 1e-9)
        self.assertEqual(distances.shape, (40, 1))
        self.assertGreater(op.lineImageDistances(pixels, op.fitLineImage(pixels, self.K),
                                                 self.K)[0], 0.05)

    def test_detection_takes_the_rough_camera_with_its_distortion(self):
        image = read_grey_png(os.path.join(DATA_DIR, "render", "detect_grid.png"))
        fs = cv.FileStorage(os.path.join(DATA_DIR, "render", "detect_grid.yml.gz"),
                            cv.FILE_STORAGE_READ)
        K = fs.getNode("camera_matrix").mat()
        p = op.LineImageDetectorParams()
        p.maxLineImages = 10
        ideal = op.detectLineImages(image, None, K=K, params=p)
        explicit = op.detectLineImages(image, None, K, np.zeros(4), 1.0, params=p)
        self.assertEqual(len(ideal), len(explicit))
        for a, b in zip(ideal, explicit):
            np.testing.assert_array_equal(a, b)
        assert_raises_cv(self, "need the camera matrix", op.detectLineImages, image, None, None,
                         self.D, 1.0)

    def test_bad_distortion_and_xi_are_refused(self):
        rays = random_directions(3)
        # D and xi follow the outputs in Python's order of the optional arguments: by keyword.
        assert_raises_cv(self, "4 values", op.projectPoints, rays, self.K, D=np.zeros(5))
        assert_raises_cv(self, "xi", op.projectPoints, rays, self.K, xi=-1.0)
        assert_raises_cv(self, "NaN", op.backprojectPoints, np.zeros((2, 2)), self.K,
                         D=np.array([0, np.nan, 0, 0]))


class DistortionApiTest(unittest.TestCase):
    """The camera of the unified model (K, D, xi) through the camera files and the
    rectification: both forms of readCameraFile and writeCameraFile reached from Python, the
    distortion and xi written under cv::omnidir's keys, and the plane found through them."""

    K = op.composeCameraMatrix(150.0, (320.4, 239.7), 1.01, 0.003)
    D = np.array([-0.06, 0.005, 0.0015, -0.001])
    xi = 0.93

    def test_camera_file_forms_resolve_by_their_arguments(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "camera.yml")
            deviations = np.arange(1, 11) * 0.1
            # The (K, D, xi) form, positional: D an array.
            op.writeCameraFile(path, self.K, self.D, self.xi, (640, 480), 0.34, deviations)
            K, D, xi, size = op.readCameraFile(path, D=None)
            np.testing.assert_array_equal(K, self.K)
            self.assertEqual(D.shape, (1, 4))
            np.testing.assert_array_equal(D.ravel(), self.D)
            self.assertEqual(xi, self.xi)
            self.assertEqual(tuple(size), (640, 480))
            # Positional outputs reach the same form.
            K2, D2, xi2, size2 = op.readCameraFile(path, None, None)
            np.testing.assert_array_equal(D2, D)
            # cv::omnidir's keys, with their values.
            fs = cv.FileStorage(path, cv.FILE_STORAGE_READ)
            np.testing.assert_array_equal(fs.getNode("distortion_coefficients").mat().ravel(),
                                          self.D)
            self.assertEqual(fs.getNode("xi").real(), self.xi)
            np.testing.assert_array_equal(fs.getNode("std_deviations").mat().ravel(), deviations)
            fs.release()
            # The form that returns K alone refuses the camera instead of reading it as ideal.
            assert_raises_cv(self, "readCameraFile(filename, K, D, xi, imageSize)",
                             op.readCameraFile, path)

            # Keywords reach the (K, D, xi) form too (D a numpy array: OpenCV 4.6's bindings
            # take no Python list of numbers for an InputArray).
            op.writeCameraFile(path, self.K, D=np.array(self.D), xi=1.0, imageSize=(64, 48))
            _, D3, xi3, _ = op.readCameraFile(path, D=None)
            np.testing.assert_array_equal(D3.ravel(), self.D)
            self.assertEqual(xi3, 1.0)

            # The old form, positional as before, writes and reads the ideal camera.
            op.writeCameraFile(path, self.K, (640, 480), 0.25, deviations[:5])
            K4, size4 = op.readCameraFile(path)
            np.testing.assert_array_equal(K4, self.K)
            self.assertEqual(tuple(size4), (640, 480))
            _, D4, xi4, _ = op.readCameraFile(path, D=None)
            np.testing.assert_array_equal(D4, np.zeros((1, 4)))
            self.assertEqual(xi4, 1.0)
            fs = cv.FileStorage(path, cv.FILE_STORAGE_READ)
            self.assertEqual(fs.getNode("rms").real(), 0.25)
            fs.release()

    def test_camera_file_errors_name_the_key(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "camera.yml")
            assert_raises_cv(self, "xi", op.writeCameraFile, path, self.K, self.D, -1.0)
            assert_raises_cv(self, "distortion D must hold 4 values", op.writeCameraFile, path,
                             self.K, np.zeros(5), 1.0)
            assert_raises_cv(self, "stdDeviations", op.writeCameraFile, path, self.K, self.D,
                             self.xi, (0, 0), -1.0, np.ones(7))
            fs = cv.FileStorage(path, cv.FILE_STORAGE_WRITE)
            fs.write("camera_model", "paracatadioptric")
            fs.write("camera_matrix", np.asarray(self.K))
            fs.write("distortion_coefficients", np.zeros((1, 3)))
            fs.release()
            assert_raises_cv(self, "`distortion_coefficients` must hold 4 values",
                             op.readCameraFile, path, D=None)

    def test_reads_the_camera_files_of_omnidir_users(self):
        """K, D and xi as omnidir.calibrate returns them (xi a 1x1 matrix), no camera_model."""
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "omnidir.yml")
            fs = cv.FileStorage(path, cv.FILE_STORAGE_WRITE)
            fs.write("K", np.asarray(self.K))
            fs.write("D", np.asarray(self.D, np.float64).reshape(1, 4))
            fs.write("xi", np.array([[self.xi]]))
            fs.release()
            K, D, xi, size = op.readCameraFile(path, D=None)
            np.testing.assert_array_equal(K, self.K)
            np.testing.assert_array_equal(D.ravel(), np.asarray(self.D).ravel())
            self.assertEqual(xi, self.xi)

    def plane(self, D, xi, sigma=0.0, seed=0):
        """RectificationTest's plane seen through K, D and xi."""
        rng = np.random.default_rng(seed)
        t = np.radians(25)
        N = np.array([0.0, np.sin(t), -np.cos(t)])
        e1 = np.array([1.0, 0.0, 0.0])
        e2 = np.cross(N, e1)
        lines, groups = [], []
        for g, phi in enumerate([0.4, 0.4 + np.radians(70)]):
            u = np.cos(phi) * e1 + np.sin(phi) * e2
            w = np.cross(N, u)
            for k in range(6):
                base = -1.5 * N + (0.13 + 0.6 * (k - 3)) * w
                X = base + np.linspace(-6, 6, 40)[:, None] * u
                X = X[X[:, 2] > 0.05 * np.linalg.norm(X, axis=1)]
                pixels, _, _ = op.projectPoints(X, self.K, D=D, xi=xi)
                lines.append(pixels.reshape(-1, 2) + rng.normal(0, sigma, (len(X), 2)))
                groups.append(g)
        return lines, np.array(groups, np.int32), N * CAMERA_FROM_SCENE  # the scene frame's

    def test_rectification_takes_the_distortion_and_xi(self):
        lines, groups, N = self.plane(self.D, self.xi)
        rms, normal, std, vps, horizon = op.estimatePlaneOrientation(lines, groups, self.K,
                                                                     self.D, self.xi)
        self.assertLess(rms, 1e-6)
        angle = np.degrees(np.arccos(min(1.0, float(normal.ravel() @ N))))
        self.assertLess(angle, 1e-5)
        self.assertIsNone(horizon)  # no conic through distortion
        self.assertEqual(vps.shape[0], 4)
        # K alone (the form without D and xi) bends the line images: the normal is off.
        _, ignoring, _, _, ideal_horizon = op.estimatePlaneOrientation(lines, groups, self.K)
        self.assertGreater(np.degrees(np.arccos(min(1.0, float(ignoring.ravel() @ N)))), 0.5)
        self.assertEqual(ideal_horizon.shape, (3, 3))
        # Keywords and flags reach the same form.
        _, closed, _, _, _ = op.estimatePlaneOrientation(lines, groups, self.K, D=self.D,
                                                         xi=self.xi, flags=op.PLANE_CLOSED_FORM)
        self.assertLess(np.degrees(np.arccos(min(1.0, float(closed.ravel() @ N)))), 1e-5)

        count, found, directions = op.groupParallelLineImages(lines, self.K, self.D, self.xi)
        self.assertEqual(count, 2)
        found = found.ravel()
        self.assertTrue(np.all((found == found[0]) == (groups == groups[0])))
        # The form without D and xi still resolves: a label per line image.
        _, found_ideal, _ = op.groupParallelLineImages(lines, self.K)
        self.assertEqual(found_ideal.size, len(lines))

        size = (200, 150)
        map1, map2, newK, R = op.initRectifyMaps(self.K, self.D, self.xi, normal, size, 120.0,
                                                 cv.CV_32FC1)
        u1, u2 = op.initUnwarpMaps(self.K, self.D, self.xi, R, newK, size, cv.CV_32FC1)
        np.testing.assert_array_equal(map1, u1)
        np.testing.assert_array_equal(map2, u2)
        i1, _, _, _ = op.initRectifyMaps(self.K, normal, size, 120.0, cv.CV_32FC1)
        self.assertGreater(np.abs(i1 - map1).max(), 1.0)
        assert_raises_cv(self, "xi", op.estimatePlaneOrientation, lines, groups, self.K, self.D,
                         -1.0)


class DistortionCalibrationTest(unittest.TestCase):
    """calibration.hpp and simulation.hpp with xi and lens distortion."""

    DISTORTION = (-0.06, 0.005, 0.001, -0.0007)
    FULL = op.CALIB_RADIAL_DISTORTION | op.CALIB_TANGENTIAL_DISTORTION

    def test_flags_keep_their_cpp_values(self):
        self.assertEqual([op.CALIB_ESTIMATE_XI, op.CALIB_RADIAL_DISTORTION,
                          op.CALIB_TANGENTIAL_DISTORTION], [64, 128, 256])

    def test_simulation_fields(self):
        params = op.SimulationParams()
        self.assertEqual(params.xi, 1)
        self.assertEqual(tuple(params.distortion), (0, 0, 0, 0))
        params.xi = 0.9
        params.distortion = self.DISTORTION
        self.assertEqual(params.xi, 0.9)
        np.testing.assert_allclose(params.distortion, self.DISTORTION)
        # The same rays through the distorted camera: projectPoints of the ideal scene's rays.
        _, K, _, ideal = simulate(seed=3, numLines=4)
        _, K2, _, distorted = simulate(seed=3, numLines=4, xi=0.9, distortion=self.DISTORTION)
        np.testing.assert_array_equal(K, K2)
        rays = op.backprojectPoints(ideal[0], K)
        # D and xi by keyword: the optional output imagePoints comes first in Python.
        expected = op.projectPoints(rays, K, D=np.array(self.DISTORTION), xi=0.9)[0]
        np.testing.assert_allclose(expected.reshape(-1, 2), distorted[0], atol=1e-9)
        self.assertGreater(np.abs(ideal[0] - distorted[0]).max(), 1)

    def test_recovers_distortion_without_noise(self):
        _, trueK, _, clean = simulate(seed=2, noiseSigma=0, distortion=self.DISTORTION)
        criteria = (cv.TERM_CRITERIA_COUNT + cv.TERM_CRITERIA_EPS, 200, 1e-15)
        rms, K, D, xi, sd, per_line, inliers = op.calibrateParacatadioptric(
            clean, None, None, 1.0, KNOWN_ASPECT | self.FULL, criteria)
        self.assertLess(rms, 1e-8)
        self.assertEqual(D.shape, (1, 4))
        self.assertEqual(D.dtype, np.float64)
        np.testing.assert_allclose(D.ravel(), self.DISTORTION, atol=1e-6)
        np.testing.assert_allclose(K, trueK, atol=1e-5)
        self.assertEqual(xi, 1.0)
        self.assertEqual(sd.shape, (10, 1))
        self.assertEqual(per_line.shape, (20, 1))
        self.assertEqual(inliers.ravel().tolist(), [1] * 20)

    def test_xi_is_an_argument_and_a_returned_value(self):
        # CV_IN_OUT double& xi: passed in, read with CALIB_USE_INTRINSIC_GUESS, returned.
        _, trueK, _, clean = simulate(seed=4, noiseSigma=0, xi=0.85)
        criteria = (cv.TERM_CRITERIA_COUNT + cv.TERM_CRITERIA_EPS, 200, 1e-15)
        result = op.calibrateParacatadioptric(clean, None, None, 1.0,
                                              KNOWN_ASPECT | op.CALIB_ESTIMATE_XI, criteria)
        self.assertEqual(len(result), 7)
        rms, K, D, xi = result[:4]
        self.assertIsInstance(xi, float)
        self.assertAlmostEqual(xi, 0.85, places=6)
        # A fixed xi keeps the guess passed in.
        _, _, _, kept, _, _, _ = op.calibrateParacatadioptric(
            clean, trueK, np.zeros(4), 0.85, KNOWN_ASPECT | op.CALIB_USE_INTRINSIC_GUESS)
        self.assertEqual(kept, 0.85)
        # Keywords reach the overload too.
        _, _, _, xi_kw, _, _, _ = op.calibrateParacatadioptric(
            clean, None, D=None, xi=1.0, flags=KNOWN_ASPECT | op.CALIB_ESTIMATE_XI,
            criteria=criteria)
        self.assertAlmostEqual(xi_kw, 0.85, places=6)

    def test_the_ideal_overload_is_unchanged(self):
        lines, _, _, _ = simulate(seed=1)
        rms, K, sd, _, _ = op.calibrateParacatadioptric(lines, None, KNOWN_ASPECT, CRITERIA)
        rms2, K2, D, xi, sd2, _, _ = op.calibrateParacatadioptric(lines, None, None, 1.0,
                                                                  KNOWN_ASPECT, CRITERIA)
        self.assertEqual(rms, rms2)
        np.testing.assert_array_equal(K, K2)
        np.testing.assert_array_equal(sd.ravel(), sd2.ravel()[:5])
        np.testing.assert_array_equal(D, np.zeros((1, 4)))
        self.assertEqual(xi, 1.0)

    def test_cramer_rao_bound_with_distortion(self):
        _, K, _, clean = simulate(seed=5, distortion=self.DISTORTION)
        sd, covariance = op.computeCramerRaoBound(clean, K, np.array(self.DISTORTION), 1.0, 1.0,
                                                  KNOWN_ASPECT | self.FULL)
        self.assertEqual(sd.shape, (10, 1))
        self.assertEqual(covariance.shape, (10, 10))
        self.assertTrue(np.all(sd.ravel()[[0, 1, 2, 6, 7, 8, 9]] > 0))
        self.assertTrue(np.all(sd.ravel()[[3, 4, 5]] == 0))
        np.testing.assert_allclose(np.sqrt(np.diag(covariance)), sd.ravel(), rtol=1e-12)
        # The ideal overload still gives the 5 parameters.
        sd5, cov5 = op.computeCramerRaoBound(clean, K, 1.0, KNOWN_ASPECT)
        self.assertEqual((sd5.shape, cov5.shape), ((5, 1), (5, 5)))

    def test_errors_are_raised_with_their_reason(self):
        lines, K, _, clean = simulate(seed=6, distortion=self.DISTORTION)
        assert_raises_cv(self, "need the overload with the outputs D and xi",
                         op.calibrateParacatadioptric, lines, None,
                         KNOWN_ASPECT | op.CALIB_RADIAL_DISTORTION)
        assert_raises_cv(self, "do not determine xi together with the radial distortion",
                         op.calibrateParacatadioptric, lines, None, None, 1.0,
                         op.CALIB_ESTIMATE_XI | op.CALIB_RADIAL_DISTORTION)
        guess = KNOWN_ASPECT | op.CALIB_USE_INTRINSIC_GUESS
        assert_raises_cv(self, "distortion D must hold 4 values", op.calibrateParacatadioptric,
                         lines, K, np.zeros(3), 1.0, guess)
        assert_raises_cv(self, "xi must be finite and >= 0", op.calibrateParacatadioptric,
                         lines, K, np.zeros(4), float("nan"), guess)
        assert_raises_cv(self, "do not determine the combination of f, xi, k1",
                         op.computeCramerRaoBound, simulate(seed=6)[3], K, None, 1.0, 1.0,
                         KNOWN_ASPECT | op.CALIB_ESTIMATE_XI | op.CALIB_RADIAL_DISTORTION)
        params = op.SimulationParams()
        params.distortion = (-0.4, 0, 0, 0)
        assert_raises_cv(self, "folds the image over", op.simulateLineImages, params)


class PipelineTest(unittest.TestCase):
    """calibrateFromPictures and its params and result (pipeline.hpp) on bundled renders."""

    def test_params_are_read_and_written(self):
        p = op.PictureCalibrationParams()
        self.assertEqual(p.flags, KNOWN_ASPECT)
        self.assertEqual((p.passes, p.progress, p.checkPlausibility), (2, False, True))
        p.flags = KNOWN_ASPECT | op.CALIB_RADIAL_DISTORTION
        # A nested struct comes back as a copy: change it, then assign it.
        detector = p.detector
        detector.maxLineImages = 50
        p.detector = detector
        self.assertEqual(p.detector.maxLineImages, 50)

    def test_params_take_their_fields_by_keyword(self):
        full = op.CALIB_RADIAL_DISTORTION | op.CALIB_TANGENTIAL_DISTORTION
        p = op.PictureCalibrationParams(flags=KNOWN_ASPECT | full, progress=True)
        self.assertEqual(p.flags, KNOWN_ASPECT | full)
        self.assertEqual((p.passes, p.progress, p.checkPlausibility), (2, True, True))
        p = op.PictureCalibrationParams(passes=1, checkPlausibility=False)
        self.assertEqual(p.flags, KNOWN_ASPECT)
        self.assertEqual((p.passes, p.progress, p.checkPlausibility), (1, False, False))
        with self.assertRaises(TypeError):
            op.PictureCalibrationParams(flag=0)

    def test_one_call_from_pictures_to_camera(self):
        images = [read_grey_png(os.path.join(DATA_DIR, "render", "table1",
                                             "grid_clean_%d.png" % i)) for i in range(2)]
        fs = cv.FileStorage(os.path.join(DATA_DIR, "render", "table1", "grid_clean_0.yml.gz"),
                            cv.FILE_STORAGE_READ)
        f = fs.getNode("f").real()
        center = np.array([fs.getNode("cx").real(), fs.getNode("cy").real()])
        c = op.calibrateFromPictures(images)
        K = np.asarray(c.K)
        self.assertEqual(K.shape, (3, 3))
        self.assertLess(np.hypot(*(K[:2, 2] - center)), 0.5)
        self.assertLess(abs(K[1, 1] / 2 - f), 0.005 * f)
        self.assertEqual(np.asarray(c.stdDeviations).size, 10)
        self.assertGreater(c.rayDeviation, 0)
        self.assertEqual(len(c.lineImages), len(c.pictureOf))
        self.assertEqual(len(c.lineImages), len(c.inliers))
        self.assertEqual(sorted(set(np.asarray(c.pictureOf).ravel().tolist())), [0, 1])
        self.assertEqual(len(c.pictureRayDistance), 2)

    def test_the_guess_is_the_start(self):
        # The distorted room with the ideal model and its truth as the guess: the distortion,
        # which the model fixes, is the guess's, and the center is refined from there.
        name = os.path.join(DATA_DIR, "render", "detect_room_distorted")
        K, D, xi, _ = op.readCameraFile(name + ".yml.gz", None, None)
        p = op.PictureCalibrationParams()
        self.assertEqual(p.xi, 1.0)
        p.flags |= op.CALIB_USE_INTRINSIC_GUESS
        p.K, p.D, p.xi = K, D, xi
        c = op.calibrateFromPictures([read_grey_png(name + ".png")], None, p)
        np.testing.assert_array_equal(np.asarray(c.D).ravel(), np.asarray(D).ravel())
        self.assertLess(np.hypot(*(np.asarray(c.K)[:2, 2] - np.asarray(K)[:2, 2])), 0.5)

    def test_refusals_are_raised_with_their_reason(self):
        assert_raises_cv(self, "line images found", op.calibrateFromPictures,
                         [np.full((240, 320), 128, np.uint8)])
        p = op.PictureCalibrationParams()
        p.flags = op.CALIB_ESTIMATE_XI | op.CALIB_RADIAL_DISTORTION
        assert_raises_cv(self, "not both", op.calibrateFromPictures,
                         [np.zeros((64, 64), np.uint8)], None, p)
        p = op.PictureCalibrationParams(flags=KNOWN_ASPECT | op.CALIB_USE_INTRINSIC_GUESS)
        assert_raises_cv(self, "the guess: camera matrix K", op.calibrateFromPictures,
                         [np.zeros((64, 64), np.uint8)], None, p)


class DocstringTest(unittest.TestCase):
    """help(cv2.omnipara.NAME) is enough to call NAME: each argument of every signature the
    bindings give has its @param in the docstring (from the header's Doxygen comment)."""

    def test_every_argument_is_described(self):
        undocumented = []
        callables = [(name, getattr(op, name)) for name in dir(op) if not name.startswith("_")]
        for name, value in list(callables):
            if isinstance(value, type):
                callables += [(name + "." + m, getattr(value, m)) for m in dir(value)
                              if not m.startswith("_")]
        checked = 0
        for name, value in callables:
            if not callable(value) or isinstance(value, type):
                continue
            doc = value.__doc__ or ""
            for line in doc.splitlines():
                # The signature lines, one per overload: NAME(arguments) -> outputs.
                if not line.startswith(name.split(".")[-1] + "(") or "->" not in line:
                    continue
                checked += 1
                arguments = line.split("->")[0].split("(", 1)[1]
                undocumented += ["%s: %s" % (name, a) for a in re.findall(r"\w+", arguments)
                                 if "@param " + a not in doc]
        self.assertGreater(checked, 40)
        self.assertEqual(sorted(set(undocumented)), [])

if __name__ == "__main__":
    unittest.main()
