#!/usr/bin/env python3
"""Packs the cv2 extension that python/CMakeLists.txt builds into a wheel.

The wheel holds the one extension module, as Debian's python3-opencv installs it, and needs
at run time the system's OpenCV libraries of the version it was built against (Debian 12:
libopencv*406, which scripts/install_deps.sh installs) and numpy of the C API it was compiled
with. It is made with the standard library alone (a wheel is a zip file, PEP 427), so no build
backend has to be fetched. Prints the wheel's path.

    make_wheel.py EXTENSION OUTPUT_DIR --version=V --opencv-version=V --numpy-version=V
"""

import argparse
import base64
import hashlib
import os
import sys
import sysconfig
import zipfile

NAME = "opencv_omnipara"


def record_line(path, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{path},sha256={digest},{len(data)}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("extension", help="the built cv2.cpython-*.so")
    parser.add_argument("output_dir")
    parser.add_argument("--version", required=True, help="omnipara's version")
    parser.add_argument("--opencv-version", required=True, help="the system OpenCV's version")
    parser.add_argument("--numpy-version", required=True,
                        help="the numpy whose headers the extension was compiled with")
    args = parser.parse_args()

    extension = os.path.basename(args.extension)
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    if not extension.startswith("cv2.") or not extension.endswith(suffix):
        sys.exit(f"make_wheel: {args.extension} is not a cv2 extension for this Python ({suffix})")
    numpy_major = int(args.numpy_version.split(".")[0])

    python_tag = f"cp{sys.version_info.major}{sys.version_info.minor}"
    platform_tag = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    tag = f"{python_tag}-{python_tag}-{platform_tag}"
    dist_info = f"{NAME}-{args.version}.dist-info"
    files = {
        extension: open(args.extension, "rb").read(),
        f"{dist_info}/METADATA": (
            "Metadata-Version: 2.1\n"
            f"Name: {NAME}\n"
            f"Version: {args.version}\n"
            f"Summary: cv2 of OpenCV {args.opencv_version} with every module of the system's "
            "OpenCV and cv2.omnipara (paracatadioptric cameras)\n"
            "License: Apache-2.0\n"
            f"Requires-Python: =={sys.version_info.major}.{sys.version_info.minor}.*\n"
            f"Requires-Dist: numpy>={args.numpy_version},<{numpy_major + 1}\n"
            f"Requires-External: libopencv ({args.opencv_version})\n"
        ).encode(),
        f"{dist_info}/WHEEL": (
            "Wheel-Version: 1.0\n"
            "Generator: omnipara make_wheel.py\n"
            "Root-Is-Purelib: false\n"
            f"Tag: {tag}\n"
        ).encode(),
        f"{dist_info}/top_level.txt": b"cv2\n",
    }
    record = [record_line(path, data) for path, data in files.items()]
    record.append(f"{dist_info}/RECORD,,")

    os.makedirs(args.output_dir, exist_ok=True)
    wheel = os.path.join(args.output_dir, f"{NAME}-{args.version}-{tag}.whl")
    with zipfile.ZipFile(wheel, "w", zipfile.ZIP_DEFLATED) as archive:
        for path, data in files.items():
            info = zipfile.ZipInfo(path, date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = (0o755 if path == extension else 0o644) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, data)
        archive.writestr(f"{dist_info}/RECORD", "\n".join(record) + "\n")
    print(os.path.abspath(wheel))


if __name__ == "__main__":
    main()
