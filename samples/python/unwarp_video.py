#!/usr/bin/env python3
# This file is part of the omnipara module. It is subject to the license terms in the
# LICENSE file found in the top-level directory of this distribution.
"""The main job in Python: pictures of a paracatadioptric camera -> its camera file -> views of
a video of that camera, one video per view (a perspective and a panorama by default).

    unwarp_video.py --image=PICTURE [--image=...] [--distortion=none|radial|full]
                    [--mask=MASK [--invert-mask]] [--save-camera=camera.yml]
                    --input=VIDEO --output=PATH [--view=SPEC ...]
    unwarp_video.py --camera=camera.yml --input=VIDEO --output=PATH [--view=SPEC ...]

With --image the camera is calibrated from the pictures (cv2.omnipara.calibrateFromPictures,
as omnipara_calibrate --image does); with --camera it is read from a file (omnipara's, or a
cv::omnidir user's). Each view's video is written to PATH's stem + _INDEX_KIND + PATH's
extension, as omnipara_unwarp --output does with several views. A view is
    perspective:yaw=0,pitch=0,roll=0,fov=90,size=640x480
    panorama:elev=-60..20,size=2048x512,yaw=0
in degrees, with the conventions of omnipara_unwarp (the views keep the scene's handedness).
Progress is drawn on stderr when it is a terminal. Any error ends the program with one line on
stderr and exit status 1.
"""
import argparse
import os
import sys

import numpy as np
import cv2 as cv

op = cv.omnipara

DEFAULT_VIEWS = ["perspective:pitch=60,fov=90,size=640x480", "panorama:elev=-60..20,size=1024x256"]
DISTORTION_FLAGS = {
    "none": 0,
    "radial": op.CALIB_RADIAL_DISTORTION,
    "full": op.CALIB_RADIAL_DISTORTION | op.CALIB_TANGENTIAL_DISTORTION,
}


class Failure(Exception):
    """An error to report in one line."""


def parse_size(text):
    try:
        width, height = (int(v) for v in text.split("x"))
    except ValueError:
        raise Failure("size must be WIDTHxHEIGHT, not %r" % text) from None
    if width <= 0 or height <= 0:
        raise Failure("size must be positive, not %r" % text)
    return width, height


def parse_view(spec):
    """(kind, newK, R, size) of a view SPEC, as cv2.omnipara.initUnwarpMaps takes them."""
    kind, _, rest = spec.partition(":")
    values = {"perspective": {"yaw": "0", "pitch": "0", "roll": "0", "fov": "90", "size": "640x480"},
              "panorama": {"elev": "-60..20", "size": "2048x512", "yaw": "0"}}.get(kind)
    if values is None:
        raise Failure("view %r: the kind must be perspective or panorama" % spec)
    for item in filter(None, rest.split(",")):
        key, _, value = item.partition("=")
        if key not in values or not value:
            raise Failure("view %r: %r is not one of %s=VALUE" % (spec, item, "/".join(values)))
        values[key] = value
    try:
        size = parse_size(values["size"])
        yaw = float(values["yaw"])
        if kind == "perspective":
            fov, pitch, roll = (float(values[k]) for k in ("fov", "pitch", "roll"))
            if not 0 < fov < 180:
                raise Failure("view %r: fov must be in (0, 180) degrees" % spec)
            return (op.VIEW_PERSPECTIVE, op.perspectiveViewMatrix(size, fov),
                    op.viewRotation(yaw, pitch, roll), size)
        low, _, high = values["elev"].partition("..")
        low, high = float(low), float(high)
    except ValueError:
        raise Failure("view %r: the angles must be numbers" % spec) from None
    if not -90 <= low < high <= 90:
        raise Failure("view %r: elev must be LOW..HIGH within -90..90 degrees" % spec)
    return (op.VIEW_CYLINDRICAL, op.panoramaViewMatrix(size, low, high),
            op.viewRotation(yaw, 0, 0), size)


def read_picture(path, flags=cv.IMREAD_COLOR):
    picture = cv.imread(path, flags)
    if picture is None:
        raise Failure("cannot read the picture " + path)
    return picture


def calibrate(args):
    """K, D, xi from the pictures, printed and written with --save-camera."""
    pictures = [read_picture(path) for path in args.image]
    mask = None
    if args.mask:
        mask = read_picture(args.mask, cv.IMREAD_GRAYSCALE)
        mask = np.where(mask == 0, 255, 0).astype(np.uint8) if args.invert_mask else mask
    params = op.PictureCalibrationParams(
        flags=op.CALIB_FIX_ASPECT_RATIO | op.CALIB_FIX_SKEW | DISTORTION_FLAGS[args.distortion],
        passes=args.passes, progress=sys.stderr.isatty())
    c = op.calibrateFromPictures(pictures, mask, params)
    f, center, _, _ = op.decomposeCameraMatrix(c.K)
    kept = int(np.count_nonzero(c.inliers))
    print("calibrated from %d picture(s), %d of %d line images kept: f = %.2f, center = (%.2f, %.2f),"
          " rays within %.2f px (one standard deviation)"
          % (len(pictures), kept, len(c.inliers), f, center[0], center[1], c.rayDeviation))
    if args.save_camera:
        op.writeCameraFile(args.save_camera, c.K, c.D, c.xi, c.imageSize, c.rms, c.stdDeviations)
        print("wrote " + args.save_camera)
    return c.K, c.D, c.xi


def read_camera(path):
    if not os.path.isfile(path):
        raise Failure("cannot read the camera file " + path)
    K, D, xi, _ = op.readCameraFile(path, D=None)
    return K, D, xi


class Progress:
    """A bar on stderr, redrawn in place, when stderr is a terminal."""

    def __init__(self, total):
        self.total = total
        self.shown = sys.stderr.isatty()

    def update(self, done):
        if not self.shown:
            return
        width = 40
        filled = width * done // self.total if self.total > 0 else 0
        sys.stderr.write("\r[%s%s] %d/%s frames" % ("#" * filled, " " * (width - filled), done,
                                                   self.total if self.total > 0 else "?"))
        sys.stderr.flush()

    def close(self):
        if self.shown:
            sys.stderr.write("\n")


FOURCC = {".avi": "MJPG", ".mkv": "MJPG", ".mp4": "mp4v", ".mov": "mp4v"}


def open_writer(path, fps, size):
    fourcc = FOURCC[os.path.splitext(path)[1].lower()]
    writer = cv.VideoWriter(path, cv.VideoWriter_fourcc(*fourcc), fps, size)
    if not writer.isOpened():
        raise Failure("cannot write the video " + path)
    return writer


def unwarp(args, K, D, xi, views):
    capture = cv.VideoCapture(args.input)
    if not capture.isOpened():
        raise Failure("cannot read the video " + args.input)
    ok, frame = capture.read()
    if not ok:
        raise Failure("the video %s has no frame" % args.input)
    fps = capture.get(cv.CAP_PROP_FPS) or 25.0
    total = int(capture.get(cv.CAP_PROP_FRAME_COUNT))
    if frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[2] != 3:
        raise Failure("the video %s does not decode to 8-bit BGR frames" % args.input)
    source_size = (frame.shape[1], frame.shape[0])

    stem, extension = os.path.splitext(args.output)
    outputs = []
    for index, (kind, newK, R, size) in enumerate(views):
        name = "perspective" if kind == op.VIEW_PERSPECTIVE else "panorama"
        map1, map2 = op.initUnwarpMaps(K, D, xi, R, newK, size, cv.CV_16SC2, view=kind)
        unwarper = op.Unwarper_create(map1, map2, source_size, cv.CV_8UC3)
        path = "%s_%d_%s%s" % (stem, index, name, extension)
        outputs.append((unwarper, open_writer(path, fps, size), path))

    progress = Progress(total)
    frames = 0
    while ok:
        for unwarper, writer, _ in outputs:
            writer.write(unwarper.apply(frame))
        frames += 1
        progress.update(frames)
        ok, frame = capture.read()
    progress.close()
    for _, writer, path in outputs:
        writer.release()
        print("wrote %s (%d frames)" % (path, frames))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog=__doc__.split("\n\n", 1)[1])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--image", action="append", help="a picture of the camera, repeatable")
    source.add_argument("--camera", help="camera file to use instead of calibrating")
    parser.add_argument("--distortion", choices=sorted(DISTORTION_FLAGS), default="none",
                        help="with --image: the lens distortion to estimate (a real device needs it)")
    parser.add_argument("--passes", type=int, choices=(1, 2), default=2,
                        help="with --image: 2 detects again with the first estimate")
    parser.add_argument("--mask", help="with --image: mask of the usable pixels (nonzero)")
    parser.add_argument("--invert-mask", action="store_true",
                        help="with --mask: the mask's zero pixels are the usable ones")
    parser.add_argument("--save-camera", help="with --image: camera file to write")
    parser.add_argument("--input", required=True, help="video of the camera")
    parser.add_argument("--output", required=True,
                        help="video path (.avi, .mkv: Motion JPEG; .mp4, .mov: MPEG-4 part 2)")
    parser.add_argument("--view", action="append", help="a view, repeatable (default: %s)"
                        % " and ".join(DEFAULT_VIEWS))
    args = parser.parse_args()
    try:
        if args.camera and (args.save_camera or args.mask or args.distortion != "none"):
            raise Failure("--save-camera, --mask and --distortion go with --image, not --camera")
        views = [parse_view(spec) for spec in args.view or DEFAULT_VIEWS]
        if os.path.splitext(args.output)[1].lower() not in FOURCC:
            raise Failure("--output %s: the extension must be .avi, .mkv, .mp4 or .mov" % args.output)
        for path in (args.image or []) + [args.input] + ([args.mask] if args.mask else []):
            if not os.path.isfile(path):
                raise Failure("cannot read %s: no such file" % path)
        K, D, xi = calibrate(args) if args.image else read_camera(args.camera)
        unwarp(args, K, D, xi, views)
    except (Failure, cv.error) as error:
        message = error.err if isinstance(error, cv.error) else str(error)
        sys.exit("unwarp_video.py: " + message.strip().splitlines()[0])


if __name__ == "__main__":
    main()
