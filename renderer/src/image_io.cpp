// Every OpenImageIO call of the project: images out and in. Each result is checked, and the
// error names the file and carries OpenImageIO's own message.
#include <algorithm>
#include <cctype>
#include <string>

#include <OpenImageIO/imageio.h>

#include "omnipara/renderer.hpp"

namespace cv {
namespace omnipara {
namespace render {

namespace {

std::string extensionOf(const std::string& path)
{
    const size_t dot = path.find_last_of('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace

void writeImage(const std::string& path, const Mat& image, int bitDepth, int jpegQuality)
{
    if (image.empty() || image.depth() != CV_32F || (image.channels() != 1 && image.channels() != 3))
        CV_Error(Error::StsBadArg, "writeImage: the image must be CV_32FC1 or CV_32FC3");
    const std::string ext = extensionOf(path);
    OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
    if (ext == "png")
    {
        if (bitDepth != 8 && bitDepth != 16)
            CV_Error(Error::StsBadArg, "writeImage: PNG takes a bit depth of 8 or 16");
        type = bitDepth == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
    }
    else if (ext == "jpg" || ext == "jpeg")
    {
        if (bitDepth != 8)
            CV_Error(Error::StsBadArg, "writeImage: JPEG is 8 bit");
        if (jpegQuality < 1 || jpegQuality > 100)
            CV_Error(Error::StsBadArg, "writeImage: the JPEG quality must be in [1, 100]");
    }
    else if (ext == "exr")
        type = OIIO::TypeDesc::FLOAT;
    else
        CV_Error(Error::StsBadArg, "writeImage: " + path + ": the extension must be .png, .jpg, "
                                   ".jpeg or .exr");
    const Mat pixels = image.isContinuous() ? image : image.clone();

    auto out = OIIO::ImageOutput::create(path);  // the writer for the extension
    if (!out)
        CV_Error(Error::StsError, "OpenImageIO cannot write " + path + ": " + OIIO::geterror());
    OIIO::ImageSpec spec(pixels.cols, pixels.rows, pixels.channels(), type);
    if (ext == "jpg" || ext == "jpeg")
        spec.attribute("Compression", "jpeg:" + std::to_string(jpegQuality));
    if (!out->open(path, spec))
        CV_Error(Error::StsError, "OpenImageIO cannot open " + path + ": " + out->geterror());
    // Float pixels are converted (clamped to [0, 1] and rounded) to the file's type.
    if (!out->write_image(OIIO::TypeDesc::FLOAT, pixels.ptr<float>()))
        CV_Error(Error::StsError, "OpenImageIO cannot write the pixels of " + path + ": " +
                                  out->geterror());
    if (!out->close())
        CV_Error(Error::StsError, "OpenImageIO cannot close " + path + ": " + out->geterror());
}

Mat readImage(const std::string& path)
{
    auto in = OIIO::ImageInput::open(path);  // the reader for the file's format
    if (!in)
        CV_Error(Error::StsError, "OpenImageIO cannot open " + path + ": " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.nchannels < 1 || spec.nchannels > 4)
        CV_Error(Error::StsError, "readImage: " + path + " has " + std::to_string(spec.nchannels) +
                                  " channels (1 to 4 are read)");
    Mat image(spec.height, spec.width, CV_32FC(spec.nchannels));
    // Integer formats are scaled to [0, 1].
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.ptr<float>()))
        CV_Error(Error::StsError, "OpenImageIO cannot read the pixels of " + path + ": " +
                                  in->geterror());
    if (!in->close())
        CV_Error(Error::StsError, "OpenImageIO cannot close " + path + ": " + in->geterror());
    return image;
}

}  // namespace render
}  // namespace omnipara
}  // namespace cv
