#include "exitance/report/view_files.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include "exitance/report/report.h"

#include "exr_file.h"
#include "text.h"

namespace exitance::report {

double white_point(const solver::ViewImage& v) {
    std::vector<float> lit;
    for (float l : v.luminance) {
        if (l > 0.0f) lit.push_back(l);
    }
    if (lit.empty()) return 0.0;
    const std::size_t k =
        std::min(lit.size() - 1, static_cast<std::size_t>(0.99 * double(lit.size())));
    std::nth_element(lit.begin(), lit.begin() + static_cast<std::ptrdiff_t>(k), lit.end());
    return lit[k];
}

Image tone_map(const solver::ViewImage& v) {
    Image img{v.width, v.height,
              std::vector<std::uint8_t>(std::size_t(v.width) * std::size_t(v.height) * 3)};
    const double white = white_point(v);
    for (std::size_t q = 0; q < v.luminance.size(); ++q) {
        const double x = white > 0.0 ? std::clamp(double(v.luminance[q]) / white, 0.0, 1.0) : 0.0;
        const double srgb = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
        const auto byte = static_cast<std::uint8_t>(std::lround(255.0 * srgb));
        img.rgb[3 * q] = img.rgb[3 * q + 1] = img.rgb[3 * q + 2] = byte;
    }
    return img;
}

namespace {

void write_exr(const std::filesystem::path& path, const solver::ViewImage& v) {
    Imf::Header header(v.width, v.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    header.insert("exitance:units", Imf::StringAttribute("Y: luminance cd/m^2 (diffuse: B / pi)"));
    header.insert("exitance:renderer", Imf::StringAttribute(v.renderer));
    Imf::FrameBuffer fb;
    fb.insert(
        "Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(v.luminance.data())),
                        sizeof(float), sizeof(float) * std::size_t(v.width)));
    write_exr_atomic(path, header, fb, v.height);
}

}  // namespace

void write_views(const std::filesystem::path& dir, const std::vector<solver::ViewImage>& views) {
    if (views.empty()) return;
    std::filesystem::create_directories(dir / "views");
    for (const solver::ViewImage& v : views) {
        const std::string stem = file_stem(v.name);
        write_file_atomic(dir / "views" / (stem + ".png"), encode_png(tone_map(v)));
        write_exr(dir / "views" / (stem + ".exr"), v);
    }
}

}  // namespace exitance::report
