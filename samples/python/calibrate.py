#!/usr/bin/env python3
# This file is part of the omnipara module. It is subject to the license terms in the
# LICENSE file found in the top-level directory of this distribution.
"""Calibrates the bundled simulated scene with cv2.omnipara and prints the estimate beside the
truth, as build/bin/omnipara_calibrate does in C++; then unwarps a frame to a panorama with the
estimate.

    PYTHONPATH=build-python/python /usr/bin/python3 samples/python/calibrate.py \
        [--points data/simulated_lines.yml] [--estimate-aspect] [--output camera.yml] \
        [--panorama panorama.pgm]

The bundled scene has no picture, so the frame is drawn with the true camera: the lines of
azimuth and elevation every 15 degrees, in the window of the image around the mirror. In the
panorama made with the estimated camera they are straight, vertical and horizontal.
"""
import argparse
import os
import sys

import numpy as np
import cv2 as cv


def read_lines(path):
    """The `lines` sequence of N x 2 matrices, and `true_camera_matrix` when the file has it."""
    fs = cv.FileStorage(path, cv.FILE_STORAGE_READ)
    if not fs.isOpened():
        sys.exit("calibrate.py: cannot open " + path)
    node = fs.getNode("lines")
    if node.empty() or not node.isSeq():
        sys.exit("calibrate.py: %s has no sequence `lines`" % path)
    lines = [node.at(i).mat() for i in range(node.size())]
    truth = fs.getNode("true_camera_matrix")
    trueK = None if truth.empty() else truth.mat()
    fs.release()
    return lines, trueK


def grid_frame(K, size):
    """An 8-bit frame of the given size seen by the camera K: bright lines of azimuth and
    elevation every 15 degrees, black beyond the horizon."""
    w, h = size
    u, v = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    rays = cv.omnipara.backprojectPoints(np.stack([u.ravel(), v.ravel()], axis=1), K)
    x, y, z = rays.reshape(h, w, 3).transpose(2, 0, 1)
    azimuth = np.degrees(np.arctan2(y, x))
    elevation = np.degrees(np.arcsin(np.clip(-z, -1, 1)))  # above the horizon z = 0
    near = lambda angle: np.abs((angle + 7.5) % 15 - 7.5) < 0.6
    frame = np.where(near(azimuth) | near(elevation), 255, 70).astype(np.uint8)
    frame[elevation > 0] = 0
    return frame


def write_pgm(path, image):
    with open(path, "wb") as out:
        out.write(b"P5\n%d %d\n255\n" % (image.shape[1], image.shape[0]))
        out.write(np.ascontiguousarray(image).tobytes())


def window(K, f, center, margin=8):
    """The camera matrix in the coordinates of the square window around the image of the
    hemisphere (radius 2f around the mirror center), and the window's size."""
    side = int(np.ceil(4 * f)) + 2 * margin
    shifted = np.array(K, dtype=np.float64)
    shifted[0, 2] -= center[0] - side / 2
    shifted[1, 2] -= center[1] - side / 2
    return shifted, (side, side)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", default=os.path.join(here, "..", "..", "data",
                                                         "simulated_lines.yml"))
    parser.add_argument("--estimate-aspect", action="store_true",
                        help="estimate the aspect ratio too (the skew stays 0)")
    parser.add_argument("--output", help="camera file to write (YAML, JSON or XML)")
    parser.add_argument("--panorama", help="panorama to write (PGM), unwarped from a frame "
                                           "drawn with the true camera")
    args = parser.parse_args()

    lines, trueK = read_lines(args.points)
    flags = cv.omnipara.CALIB_FIX_SKEW
    if not args.estimate_aspect:
        flags |= cv.omnipara.CALIB_FIX_ASPECT_RATIO
    criteria = (cv.TERM_CRITERIA_COUNT + cv.TERM_CRITERIA_EPS, 100, 1e-10)
    rms, K, deviations, _, _ = cv.omnipara.calibrateParacatadioptric(lines, None, flags, criteria)

    f, center, aspect, skew = cv.omnipara.decomposeCameraMatrix(K)
    estimate = [f, center[0], center[1], aspect, skew]
    print("%d line images, RMS distance to the line images %.3f px" % (len(lines), rms))
    print("%-13s %12s %10s %12s" % ("", "estimate", "std dev", "truth"))
    true = None
    if trueK is not None:
        tf, tc, ta, ts = cv.omnipara.decomposeCameraMatrix(trueK)
        true = [tf, tc[0], tc[1], ta, ts]
    for k, name in enumerate(["f", "cx", "cy", "aspect ratio", "skew"]):
        truth = "%12.4f" % true[k] if true is not None else ""
        print("%-13s %12.4f %10.4f %s" % (name, estimate[k], deviations[k, 0], truth))
    if args.output:
        cv.omnipara.writeCameraFile(args.output, K, (0, 0), rms, deviations)
        print("wrote", args.output)

    if args.panorama:
        if trueK is None:
            sys.exit("calibrate.py: --panorama draws its frame with true_camera_matrix, "
                     "which %s does not have" % args.points)
        # The frame: the window around the estimated mirror, as the true camera sees it.
        frameK, frame_size = window(K, f, center)
        trueFrameK = trueK - K + frameK
        frame = grid_frame(trueFrameK, frame_size)
        # A 360-degree panorama from the mirror center's direction (-90) up to the horizon.
        pano_size = (720, 180)
        panoK = cv.omnipara.panoramaViewMatrix(pano_size, -75.0, 0.0)
        map1, map2 = cv.omnipara.initUnwarpMaps(frameK, None, 1.0, None, panoK, pano_size,
                                                cv.CV_16SC2, view=cv.omnipara.VIEW_CYLINDRICAL)
        unwarper = cv.omnipara.Unwarper.create(map1, map2, frame_size, cv.CV_8UC1)
        write_pgm(args.panorama, unwarper.apply(frame))
        print("wrote", args.panorama, "(%dx%d, from a %dx%d frame)" % (pano_size + frame_size))
    return 0


if __name__ == "__main__":
    sys.exit(main())
