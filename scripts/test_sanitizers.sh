#!/usr/bin/env bash
# Builds the library, the samples, the tests and the libFuzzer harnesses with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer in build-sanitize/ (one build serves this
# run and scripts/test_fuzz.sh), and runs the C++ suite there, less the tests excluded below
# (too slow under the sanitizers): any sanitizer report fails it. The system's OpenCV, Embree,
# TBB and OpenImageIO are not instrumented: their own errors are not seen, only ours,
# including what we do with their memory.
#
#   bash scripts/test_sanitizers.sh [BUILD_DIR]     (default build-sanitize)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-sanitize}
source scripts/sanitizer_env.sh

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1: a third of -O2's compile time under the sanitizers, and the reports keep their lines.
cmake -S . -B "$build" -G Ninja "${launcher[@]}" \
      -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
      -DOMNIPARA_BUILD_FUZZERS=ON -DOMNIPARA_BUILD_PERF=OFF
nice -n 10 cmake --build "$build" -j2

# LeakSanitizer is off for the suite: the samples' videoio opens the system's USB camera stack
# (libusb_get_device_list, and a plugin unloaded before exit), which leaks at exit and is not
# ours. The fuzzers keep it on, on every entry point they call.
export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"
# Not run here, and why (each still runs in the standard build):
# - RobustCalibration.KeepsEverythingOnCleanData: Huber against squares on one seeded scene
#   within 0.5; clang -O1 lands at 0.521 (gcc -O3 below 0.5): a numeric margin, not a report.
# - Calibration.EscapesAFalseBasinOfTheFirstAspectEstimate: it moves the closed form's second
#   start into a false basin of one seeded scene, which the floating point of gcc -O3 enters
#   (a = 0.044, f = 671) and clang -O1's does not (a = 0.76, f = 146): a property of the
#   rounding, not a report.
# - Nine tests of whole pictures that take 3 to over 20 minutes each under the sanitizers (40 s
#   at most in the standard build) and repeat, on more or larger pictures, the code paths that
#   the lighter picture tests run here (DetectOnRender on the room and the grid, the other
#   Pipeline, OmniparaCalibrateImage, OmniparaRectify and rectification tests): Table 1's six
#   grids, clean and noisy, the real picture under seven detector settings, the CLI on a real
#   picture with its overlay, both real corridor pictures calibrated and rectified, the detector
#   on the 1024 px corridor and ceiling renders, and on the two real pictures under parameter
#   changes. Likewise the two omnipara_calibrate --distortion runs on whole pictures (the
#   distorted room twice, a real picture), whose detection with a distorted camera runs here on
#   the same render (DistortedRender.DetectionWithTheDistortedCameraFollowsItsLineImages).
# - DistortionCalibration.ReachesTheBoundWithFullDistortionAtOnePixelOnDenseLines: 200 scenes
#   of 160 points a line (7 s in the standard build, over 9 minutes here), the code paths of
#   ...ReachesTheBoundWithFullDistortion on 40 points, which runs here.
# - CalibrateFromPictures.TheRealPicturesAgainstTheirChessboard and ...TheDistortedRender-
#   WithItsDistortion: the distorted pipeline on three whole pictures and on the room (25 s and
#   5 s in the standard build), and ...RefusesAFlatPhotograph (a robust calibration of 69 sets
#   of a dense grid, twice: 6 s in the standard build, over 14 minutes here) and
#   ...DeviationsAreTheLinesSpreadNotBelowThePointNoise (two renders, one a 640x480 grid). The
#   refusals of bad input and of a blank picture, and the pipeline on the ceiling render and
#   its mirror image (...ReportsEveryLineImageWithItsPicture), run here. Likewise OmniparaRectify.OnAReal-
#   Picture..., a real picture calibrated and rectified twice: the calibration runs here in the
#   CalibrateFromPictures tests, --sets in OmniparaRectify.FailsWithOneLineOnBadInput. And
#   OmniparaTable1.TheCornerMethodsFindTheCleanSetsCamera, the pipeline three times over two
#   640x480 renders (3 s in the standard build). And ...RefusesNoRealPictureOfTheOtherCamera,
#   the distorted pipeline on two real pictures with two models (11 s in the standard build,
#   13 minutes here): the distorted pipeline with its detection's hold runs here on the small
#   room render (...TheDetectionsHoldWidensTheDeviationsOfADistortedModel). And
#   ...FromItsChessboardCalibrationARealPictureStaysNearIt, the distorted pipeline from a guess
#   on two real pictures, and OmniparaCalibrateImage.GuessIsTheStartAndItsFixedDistortionIsKept,
#   the program on the 1024 px distorted room: the pipeline from a guess runs here on that
#   room in CalibrateFromPictures.StartsFromTheGuessAndKeepsWhatTheFlagsFix.
excluded='^(RobustCalibration\.KeepsEverythingOnCleanData|Calibration\.EscapesAFalseBasinOfTheFirstAspectEstimate|Pipeline\.CalibratesTheSix(Noisy)?GridRendersOfTable1|Pipeline\.CalibratesARealPictureStablyUnderSmallChangesOfTheDetector|OmniparaCalibrateImage\.WritesTheCameraAndOneOverlayAPicture|RectifyRealPictures\..*|Renders/DetectOnRender\.FindsTrueLineImagesThatCalibrate/(corridor|ceiling) .*|Real/DetectOnRealPicture\..*|DistortedRender\.ThePipelineEstimatesTheDistortionWithinItsDeviations|RealPicture\.TheFullDistortionCameraFileIsUsedByOmnidirAsIs|DistortionCalibration\.ReachesTheBoundWithFullDistortionAtOnePixelOnDenseLines|CalibrateFromPictures\.TheRealPicturesAgainstTheirChessboard|CalibrateFromPictures\.TheDistortedRenderWithItsDistortion|OmniparaRectify\.OnARealPictureAsksForThePlanesSetsAndRectifiesTheOnesItSuggests|CalibrateFromPictures\.RefusesAFlatPhotograph|CalibrateFromPictures\.DeviationsAreTheLinesSpreadNotBelowThePointNoise|CalibrateFromPictures\.RefusesNoRealPictureOfTheOtherCamera|OmniparaTable1\.TheCornerMethodsFindTheCleanSetsCamera|CalibrateFromPictures\.FromItsChessboardCalibrationARealPictureStaysNearIt|OmniparaCalibrateImage\.GuessIsTheStartAndItsFixedDistortionIsKept)$'
ctest --test-dir "$build" --output-on-failure -j2 -E "$excluded"
