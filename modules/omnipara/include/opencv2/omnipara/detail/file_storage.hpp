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

/** @brief Whether the file at `path` is XML that ends inside a tag (`<?xml a=`), which
cv::FileStorage of OpenCV 4.6 must not be given: its XML parser reads through a null pointer
when an attribute's `=` is followed by nothing but spaces up to the end of the input
(persistence_xml.cpp, parseTag). Readers refuse such a file before they open it.

The file is XML when its first character after spaces is `<`; `<!-- -->` comments and quoted
attribute values are skipped, so a `<` or `>` inside them does not count. Compressed files
(`.gz`) are not looked into and give false. Used by readCameraFile and by the samples'
readers.
*/
CV_EXPORTS bool xmlEndsInsideTag(const std::string& path);

//! @}

}  // namespace detail
}  // namespace omnipara
}  // namespace cv

#endif  // OPENCV_OMNIPARA_DETAIL_FILE_STORAGE_HPP
