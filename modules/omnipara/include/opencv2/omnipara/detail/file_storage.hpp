// This file is part of the omnipara module. It is subject to the license terms in the
// LICENSE file found in the top-level directory of this distribution.
#ifndef OPENCV_OMNIPARA_DETAIL_FILE_STORAGE_HPP
#define OPENCV_OMNIPARA_DETAIL_FILE_STORAGE_HPP

#include <string>

#include <opencv2/core/cvdef.h>

namespace cv {
namespace omnipara {
namespace detail {

//! @addtogroup omnipara
//! @{

/** @brief Why cv::FileStorage of OpenCV 4.6 must not be given the file at `path`, or an empty
string when nothing is known against it. Its parsers read through a null pointer on:
- a NUL byte in a text file ("the file holds a NUL byte"): the parsers take it for the end of
  the line and lose their place (XML: `<?xml version=` followed by NULs);
- XML that ends inside a tag ("the XML ends inside a tag"), where an attribute's `=` is
  followed by nothing but spaces up to the end of the input (`<?xml a=`; persistence_xml.cpp,
  parseTag). The file is XML when its first character after spaces is `<`; `<!-- -->` comments
  and quoted attribute values are skipped, so a `<` or `>` inside them does not count.

Compressed files (`.gz`, which cv::FileStorage inflates) are not looked into. readCameraFile
and the samples' readers refuse a file with a reason before they open it.
*/
CV_EXPORTS std::string fileStorageHazard(const std::string& path);

//! @}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_DETAIL_FILE_STORAGE_HPP
