/// Photometry files to one type C intensity table: loading by extension, the symmetry expansion
/// both readers end with, and what the table answers afterwards (intensity, flux, tilt factor,
/// the luminaire's frame). The readers: photometry_ies.cpp (IES LM-63) and
/// photometry_eulumdat.cpp (EULUMDAT). The formats, the symmetry expansion and the
/// interpolation are described in docs/photometry.md.

#include "exitance/scene/photometry.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>
#include <numbers>
#include <sstream>

#include "exitance/scene/compensated_sum.h"
#include "exitance/scene/source_loc.h"
#include "photometry_reader.h"

namespace exitance::scene {
namespace {

namespace fs = std::filesystem;
using detail::GivenPlanes;
using detail::kAngleEps;

constexpr double kDeg = std::numbers::pi / 180.0;

// -- the table shared by both formats --------------------------------------------------------

double fold(PhotometrySymmetry sym, double c) {
    switch (sym) {
        case PhotometrySymmetry::rotational:
            return 0.0;
        case PhotometrySymmetry::quadrant:
            if (c > 180.0) c = 360.0 - c;
            if (c > 90.0) c = 180.0 - c;
            return c;
        case PhotometrySymmetry::bilateral_0_180:
            return c > 180.0 ? 360.0 - c : c;
        case PhotometrySymmetry::bilateral_90_270:
            if (c < 90.0) return 180.0 - c;
            if (c > 270.0) return 540.0 - c;
            return c;
        case PhotometrySymmetry::none:
            return c;
    }
    return c;
}

double wrap360(double c) {
    c = std::fmod(c, 360.0);
    if (c < 0.0) c += 360.0;
    if (c >= 360.0 - kAngleEps) c = 0.0;
    return c;
}

/// Every C plane the symmetry implies, from 0 to 360 inclusive, each with its given plane's row.
void expand(Photometry& p, const GivenPlanes& g) {
    std::vector<double> knots;
    if (p.symmetry == PhotometrySymmetry::rotational) {
        knots = {0.0};
    } else {
        for (double a : g.c_deg) {
            switch (p.symmetry) {
                case PhotometrySymmetry::quadrant:
                    knots.insert(knots.end(), {a, 180.0 - a, 180.0 + a, 360.0 - a});
                    break;
                case PhotometrySymmetry::bilateral_0_180:
                    knots.insert(knots.end(), {a, 360.0 - a});
                    break;
                case PhotometrySymmetry::bilateral_90_270:
                    knots.insert(knots.end(), {a, 180.0 - a});
                    break;
                default:
                    knots.push_back(a);
                    break;
            }
        }
        for (double& k : knots) k = wrap360(k);
        std::sort(knots.begin(), knots.end());
        knots.erase(std::unique(knots.begin(), knots.end(),
                                [](double a, double b) { return std::abs(a - b) < kAngleEps; }),
                    knots.end());
    }
    knots.push_back(360.0);
    const std::size_t ng = p.gamma_deg.size();
    p.c_deg = knots;
    p.cd.assign(knots.size() * ng, 0.0);
    for (std::size_t ic = 0; ic < knots.size(); ++ic) {
        const double c = fold(p.symmetry, wrap360(knots[ic]));
        std::size_t row = g.c_deg.size();
        for (std::size_t k = 0; k < g.c_deg.size(); ++k) {
            if (std::abs(g.c_deg[k] - c) < kAngleEps) row = k;
        }
        if (row == g.c_deg.size()) row = 0;  // rotational: the one plane
        std::copy(g.rows[row].begin(), g.rows[row].end(), p.cd.begin() + long(ic * ng));
    }
}

}  // namespace

namespace detail {

// -- reading, shared by both formats ---------------------------------------------------------

std::string read_text(const fs::path& path, const SourceLoc& at, std::string_view what) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        throw InputError(at, fmt::format("cannot read {} '{}': no such file", what, path.string()));
    }
    if (fs::is_directory(path, ec)) {
        throw InputError(
            at, fmt::format("cannot read {} '{}': it is a directory", what, path.string()));
    }
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in || in.bad()) {
        throw InputError(at, fmt::format("cannot read {} '{}': permission denied or read error",
                                         what, path.string()));
    }
    return text.str();
}

std::vector<std::string_view> split_lines(std::string_view text) {
    std::vector<std::string_view> lines;
    std::size_t start = 0;
    for (std::size_t k = 0; k < text.size(); ++k) {
        if (text[k] == '\n' || text[k] == '\r') {
            lines.push_back(text.substr(start, k - start));
            if (text[k] == '\r' && k + 1 < text.size() && text[k + 1] == '\n') ++k;
            start = k + 1;
        }
    }
    if (start < text.size()) lines.push_back(text.substr(start));
    return lines;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

std::optional<double> parse_double(std::string_view s) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double x = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return x;
}

void finish(Photometry& p, const GivenPlanes& g) {
    expand(p, g);
    p.flux_lm = integrate_flux_lm(p);
}

}  // namespace detail

Photometry load_photometry(const fs::path& path) {
    const SourceLoc at{path.string(), 0, 0};
    std::string ext = path.extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".ies" && ext != ".ldt") {
        throw InputError(at, fmt::format("photometry files must be IES (.ies) or EULUMDAT (.ldt), "
                                         "got '{}'",
                                         ext));
    }
    const std::string text = detail::read_text(path, at, "photometry file");
    return ext == ".ies" ? parse_ies(text, path.string(), path.parent_path())
                         : parse_eulumdat(text, path.string());
}

// -- intensity --------------------------------------------------------------------------------

double intensity_cd(const Photometry& p, double c_deg, double gamma_deg) {
    const std::vector<double>& gs = p.gamma_deg;
    if (!(gamma_deg >= gs.front()) || !(gamma_deg <= gs.back())) return 0.0;
    double c = std::fmod(c_deg, 360.0);
    if (c < 0.0) c += 360.0;
    const std::vector<double>& cs = p.c_deg;
    const std::size_t ic = std::min<std::size_t>(
        cs.size() - 2,
        static_cast<std::size_t>(std::upper_bound(cs.begin(), cs.end(), c) - cs.begin()) - 1);
    const std::size_t ig = std::min<std::size_t>(
        gs.size() - 2,
        static_cast<std::size_t>(std::upper_bound(gs.begin(), gs.end(), gamma_deg) - gs.begin()) -
            1);
    const double t = (c - cs[ic]) / (cs[ic + 1] - cs[ic]);
    const double u = (gamma_deg - gs[ig]) / (gs[ig + 1] - gs[ig]);
    const std::size_t ng = gs.size();
    const double* a = &p.cd[ic * ng + ig];
    const double* b = &p.cd[(ic + 1) * ng + ig];
    return (1.0 - t) * ((1.0 - u) * a[0] + u * a[1]) + t * ((1.0 - u) * b[0] + u * b[1]);
}

double integrate_flux_lm(const Photometry& p) {
    // Over a cell [C0, C1] x [g0, g1] the bilinear interpolant integrates against sin(gamma)
    // exactly: the C weights are dC/2 each, the gamma weights
    //   w0 = cos g0 - (sin g1 - sin g0)/dg,   w1 = (sin g1 - sin g0)/dg - cos g1.
    const std::size_t ng = p.gamma_deg.size();
    CompensatedSum sum;
    for (std::size_t ig = 0; ig + 1 < ng; ++ig) {
        const double g0 = p.gamma_deg[ig] * kDeg, g1 = p.gamma_deg[ig + 1] * kDeg;
        const double dg = g1 - g0;
        const double ds = 2.0 * std::cos(0.5 * (g0 + g1)) * std::sin(0.5 * dg);  // sin g1 - sin g0
        const double w0 = std::cos(g0) - ds / dg;
        const double w1 = ds / dg - std::cos(g1);
        for (std::size_t ic = 0; ic + 1 < p.c_deg.size(); ++ic) {
            const double dc = (p.c_deg[ic + 1] - p.c_deg[ic]) * kDeg;
            const double lo = p.cd[ic * ng + ig] + p.cd[(ic + 1) * ng + ig];
            const double hi = p.cd[ic * ng + ig + 1] + p.cd[(ic + 1) * ng + ig + 1];
            sum.add(0.5 * dc * (lo * w0 + hi * w1));
        }
    }
    return sum.value();
}

double tilt_factor(const Photometry& p, double tilt_deg) {
    if (!p.tilt) return 1.0;
    const std::vector<double>& a = p.tilt->angles_deg;
    const std::vector<double>& f = p.tilt->factors;
    if (tilt_deg <= a.front()) return f.front();
    if (tilt_deg >= a.back()) return f.back();
    const std::size_t k =
        static_cast<std::size_t>(std::upper_bound(a.begin(), a.end(), tilt_deg) - a.begin()) - 1;
    const double t = (tilt_deg - a[k]) / (a[k + 1] - a[k]);
    return (1.0 - t) * f[k] + t * f[k + 1];
}

LuminaireFrame luminaire_frame(const glm::dvec3& aim, double rotation_deg) {
    const glm::dvec3 down(0.0, 0.0, -1.0);
    const glm::dvec3 a = glm::normalize(aim);
    LuminaireFrame f;
    f.nadir = a;
    const glm::dvec3 k = glm::cross(down, a);
    const double s = glm::length(k), c = glm::dot(down, a);
    if (s < 1e-12) {
        if (c > 0.0) {
            f.c0 = {1.0, 0.0, 0.0};
            f.c90 = {0.0, 1.0, 0.0};
        } else {
            f.c0 = {1.0, 0.0, 0.0};  // a half turn about x
            f.c90 = {0.0, -1.0, 0.0};
        }
    } else {
        const glm::dvec3 axis = k / s;
        const auto rotate = [&](const glm::dvec3& v) {
            return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0 - c);
        };
        f.c0 = rotate({1.0, 0.0, 0.0});
        f.c90 = rotate({0.0, 1.0, 0.0});
    }
    const double r = rotation_deg * kDeg;
    const glm::dvec3 c0 = f.c0 * std::cos(r) + f.c90 * std::sin(r);
    const glm::dvec3 c90 = -f.c0 * std::sin(r) + f.c90 * std::cos(r);
    f.c0 = c0;
    f.c90 = c90;
    return f;
}

double intensity_cd(const Photometry& p, const LuminaireFrame& frame,
                    const glm::dvec3& world_direction) {
    const double z = glm::dot(world_direction, frame.nadir);
    const double x = glm::dot(world_direction, frame.c0);
    const double y = glm::dot(world_direction, frame.c90);
    const double gamma = std::atan2(std::hypot(x, y), z) / kDeg;
    const double c = std::atan2(y, x) / kDeg;
    return intensity_cd(p, c, gamma);
}

}  // namespace exitance::scene
