/// grid-<name>.png: a false-colour map of a calculation grid with a lux scale bar, isolux
/// contours and the luminaire positions, drawn in software (a 5 x 7 bitmap font for the labels)
/// and encoded with libpng.

#include "exitance/report/grid_image.h"

#include <fmt/format.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csetjmp>
#include <glm/geometric.hpp>
#include <limits>
#include <stdexcept>

#include "exitance/report/report.h"

#include "canvas.h"

namespace exitance::report {
namespace {

using glm::dvec3;

constexpr int kMapSide = 640;  ///< the map's longer side (px)
constexpr int kMargin = 24;
constexpr int kLabelWidth = 96;
constexpr int kCaption = 40;  ///< the statistics line under the map

constexpr std::uint8_t kGrey[3] = {200, 200, 200};
constexpr std::uint8_t kContour[3] = {30, 30, 30};

/// The grid as a lattice in its plane: sorted distinct coordinates along two axes and the
/// value at each node (NaN where the face has no point).
struct Lattice {
    dvec3 origin{0.0}, e1{1, 0, 0}, e2{0, 1, 0};
    std::vector<double> s, t;
    std::vector<double> value;  ///< value[j * s.size() + i]
};

std::vector<double> distinct(std::vector<double> v, double tol) {
    std::sort(v.begin(), v.end());
    std::vector<double> out;
    for (double x : v) {
        if (out.empty() || x - out.back() > tol) out.push_back(x);
    }
    return out;
}

std::size_t nearest(const std::vector<double>& knots, double x) {
    const auto it = std::lower_bound(knots.begin(), knots.end(), x);
    std::size_t k = static_cast<std::size_t>(it - knots.begin());
    if (k == knots.size()) return k - 1;
    if (k > 0 && x - knots[k - 1] < knots[k] - x) return k - 1;
    return k;
}

bool build_lattice(const solver::GridResult& g, const std::vector<double>& values, const dvec3& e1,
                   const dvec3& e2, Lattice& out) {
    out.origin = g.points.front();
    out.e1 = e1;
    out.e2 = e2;
    std::vector<double> s, t;
    double extent = 0.0;
    for (const dvec3& p : g.points) {
        s.push_back(glm::dot(p - out.origin, e1));
        t.push_back(glm::dot(p - out.origin, e2));
        extent = std::max({extent, std::abs(s.back()), std::abs(t.back())});
    }
    const double tol = 1e-6 * std::max(extent, 1e-9);
    out.s = distinct(s, tol);
    out.t = distinct(t, tol);
    if (out.s.size() * out.t.size() > 4 * g.points.size()) return false;  // not a lattice
    out.value.assign(out.s.size() * out.t.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t k = 0; k < g.points.size(); ++k) {
        out.value[nearest(out.t, t[k]) * out.s.size() + nearest(out.s, s[k])] = values[k];
    }
    return true;
}

/// Points that form no lattice (a grid over faces in several planes, or over faces laid out
/// apart): each in its cell of a raster of the grid's spacing along e1 and e2, the mean where
/// several share a cell, NaN where none does. The raster is coarsened where it would pass
/// kMostCells.
void snapped_lattice(const solver::GridResult& g, const std::vector<double>& values,
                     const dvec3& e1, const dvec3& e2, Lattice& out) {
    constexpr double kMostCells = 4e6;
    out.origin = g.points.front();
    out.e1 = e1;
    out.e2 = e2;
    double s0 = std::numeric_limits<double>::max(), s1 = -s0, t0 = s0, t1 = -s0;
    for (const dvec3& p : g.points) {
        const double s = glm::dot(p - out.origin, e1), t = glm::dot(p - out.origin, e2);
        s0 = std::min(s0, s), s1 = std::max(s1, s), t0 = std::min(t0, t), t1 = std::max(t1, t);
    }
    const double extent = std::max({s1 - s0, t1 - t0, 1e-9});
    double h =
        g.spacing_m > 0.0 ? g.spacing_m : extent / std::sqrt(static_cast<double>(g.points.size()));
    h = std::max(h, extent / std::sqrt(kMostCells));
    const auto cells = [&](double lo, double hi) {
        return static_cast<std::size_t>(std::floor((hi - lo) / h + 0.5)) + 1;
    };
    const std::size_t ns = cells(s0, s1), nt = cells(t0, t1);
    out.s.resize(ns);
    out.t.resize(nt);
    for (std::size_t i = 0; i < ns; ++i) out.s[i] = s0 + double(i) * h;
    for (std::size_t j = 0; j < nt; ++j) out.t[j] = t0 + double(j) * h;
    std::vector<double> sum(ns * nt, 0.0), count(ns * nt, 0.0);
    for (std::size_t k = 0; k < g.points.size(); ++k) {
        const dvec3 d = g.points[k] - out.origin;
        const std::size_t i = nearest(out.s, glm::dot(d, e1)), j = nearest(out.t, glm::dot(d, e2));
        sum[j * ns + i] += values[k];
        count[j * ns + i] += 1.0;
    }
    out.value.assign(ns * nt, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t c = 0; c < sum.size(); ++c) {
        if (count[c] > 0.0) out.value[c] = sum[c] / count[c];
    }
}

/// The plane's display axes: for a horizontal grid world x to the right and y up (a plan);
/// otherwise the lattice directions, with the second as close to world up as may be. Points
/// that form no lattice along either are snapped to a raster (snapped_lattice).
Lattice lattice_of(const solver::GridResult& g, const std::vector<double>& values) {
    const dvec3 o = g.points.front();
    dvec3 a{0.0}, b{0.0};
    for (const dvec3& p : g.points) {
        if (glm::length(p - o) > 1e-9) {
            a = glm::normalize(p - o);
            break;
        }
    }
    if (glm::length(a) == 0.0) a = {1, 0, 0};
    for (const dvec3& p : g.points) {
        const dvec3 d = (p - o) - glm::dot(p - o, a) * a;
        if (glm::length(d) > 1e-9) {
            b = glm::normalize(d);
            break;
        }
    }
    if (glm::length(b) == 0.0) {
        b = glm::length(glm::cross(a, dvec3(0, 0, 1))) > 1e-6
                ? glm::normalize(glm::cross(dvec3(0, 0, 1), a))
                : dvec3(0, 1, 0);
    }
    const dvec3 n = glm::normalize(glm::cross(a, b));
    dvec3 e1 = a, e2 = b;
    if (std::abs(n.z) > 0.7) {
        e1 = glm::normalize(dvec3(1, 0, 0) - n.x * n);
        e2 = glm::cross(n, e1);
        if (e2.y < 0.0) e2 = -e2;
    } else {
        dvec3 up = glm::dvec3(0, 0, 1) - n.z * n;
        e2 = glm::length(up) > 1e-9 ? glm::normalize(up) : b;
        e1 = glm::cross(e2, n);
    }
    Lattice l;
    if (build_lattice(g, values, e1, e2, l) || build_lattice(g, values, a, b, l)) return l;
    snapped_lattice(g, values, e1, e2, l);
    return l;
}

/// Bilinear between the four nodes around (s, t), over those that exist; NaN where none do.
double sample(const Lattice& l, double s, double t) {
    const auto bracket = [](const std::vector<double>& k, double x, std::size_t& i, double& w) {
        if (k.size() == 1 || x <= k.front()) {
            i = 0, w = 0.0;
            return;
        }
        if (x >= k.back()) {
            i = k.size() - 2, w = 1.0;
            return;
        }
        i = static_cast<std::size_t>(std::upper_bound(k.begin(), k.end(), x) - k.begin()) - 1;
        w = (x - k[i]) / (k[i + 1] - k[i]);
    };
    std::size_t i = 0, j = 0;
    double u = 0.0, v = 0.0;
    bracket(l.s, s, i, u);
    bracket(l.t, t, j, v);
    const std::size_t ns = l.s.size();
    double sum = 0.0, weight = 0.0;
    for (int dj = 0; dj < 2; ++dj) {
        for (int di = 0; di < 2; ++di) {
            const std::size_t ii = std::min(i + std::size_t(di), ns - 1);
            const std::size_t jj = std::min(j + std::size_t(dj), l.t.size() - 1);
            const double val = l.value[jj * ns + ii];
            const double w = (di ? u : 1.0 - u) * (dj ? v : 1.0 - v);
            if (std::isnan(val) || w <= 0.0) continue;
            sum += w * val;
            weight += w;
        }
    }
    if (weight <= 0.0) {
        // On a node line with its neighbour missing: the nearest node, if it exists.
        return l.value[nearest(l.t, t) * ns + nearest(l.s, s)];
    }
    return sum / weight;
}

extern "C" void png_append(png_structp png, png_bytep data, png_size_t n) {
    auto* out = static_cast<std::string*>(png_get_io_ptr(png));
    out->append(reinterpret_cast<const char*>(data), n);
}

extern "C" void png_flush_nothing(png_structp) {}

/// libpng reports errors by longjmp: only C objects live in this frame.
bool encode_png_c(int width, int height, png_bytep* rows, std::string* out) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (png == nullptr) return false;
    png_infop info = png_create_info_struct(png);
    if (info == nullptr) {
        png_destroy_write_struct(&png, nullptr);
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_set_write_fn(png, out, png_append, png_flush_nothing);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

std::vector<double> isolux_levels(double lo, double hi, int wanted) {
    std::vector<double> out;
    if (!(hi > lo) || wanted < 1) return out;
    const double raw = (hi - lo) / wanted;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10.0 * mag;
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    }
    for (double v = std::ceil(lo / step) * step; v < hi; v += step) {
        if (v > lo) out.push_back(v);
    }
    return out;
}

void false_colour(double f, std::uint8_t out[3]) {
    // Stops of a blue - cyan - green - yellow - red ramp, even in lightness steps.
    static constexpr double kStops[6][3] = {{0.10, 0.10, 0.45}, {0.10, 0.45, 0.85},
                                            {0.15, 0.75, 0.75}, {0.35, 0.80, 0.30},
                                            {0.95, 0.85, 0.20}, {0.85, 0.15, 0.10}};
    f = std::clamp(std::isnan(f) ? 0.0 : f, 0.0, 1.0) * 5.0;
    const int k = std::min(4, static_cast<int>(f));
    const double w = f - k;
    for (int c = 0; c < 3; ++c) {
        const double v = (1.0 - w) * kStops[k][c] + w * kStops[k + 1][c];
        out[c] = static_cast<std::uint8_t>(std::lround(255.0 * v));
    }
}

namespace {

/// What one map shows: a value per grid point, its contour levels, the scale's unit and the
/// statistics line under it.
struct MapContent {
    const std::vector<double>& values;
    std::vector<double> levels;
    const char* unit;
    std::string caption;
};

Image render_map(const solver::GridResult& g, const MapContent& content,
                 const std::vector<glm::dvec3>& luminaires) {
    if (g.points.empty()) throw std::invalid_argument("render_grid: a grid without points");
    const std::vector<double>& values = content.values;
    const Lattice l = lattice_of(g, values);
    // The map covers the lattice plus half a cell around it (each point is a cell centre).
    const double cs = l.s.size() > 1 ? (l.s.back() - l.s.front()) / double(l.s.size() - 1) : 1.0;
    const double ct = l.t.size() > 1 ? (l.t.back() - l.t.front()) / double(l.t.size() - 1) : cs;
    const double s0 = l.s.front() - 0.5 * cs, s1 = l.s.back() + 0.5 * cs;
    const double t0 = l.t.front() - 0.5 * ct, t1 = l.t.back() + 0.5 * ct;
    const double scale = kMapSide / std::max(s1 - s0, t1 - t0);  // px per metre
    const int mw = std::max(1, static_cast<int>(std::lround((s1 - s0) * scale)));
    const int mh = std::max(1, static_cast<int>(std::lround((t1 - t0) * scale)));
    const int width = kMargin + mw + kMargin + kBarWidth + kLabelWidth;
    const int height = kMargin + 8 * kTextScale + mh + kCaption;
    const int top = kMargin + 8 * kTextScale;  // room for the "lx" over the bar
    Canvas canvas(width, height);

    const double lo = *std::min_element(values.begin(), values.end());
    double hi = *std::max_element(values.begin(), values.end());
    if (!(hi > lo)) hi = lo + std::max(1.0, std::abs(lo) * 0.01);
    const std::vector<double>& levels = content.levels;
    const auto band = [&](double e) {
        return static_cast<int>(std::upper_bound(levels.begin(), levels.end(), e) - levels.begin());
    };

    std::vector<double> field(static_cast<std::size_t>(mw) * static_cast<std::size_t>(mh));
    for (int y = 0; y < mh; ++y) {
        for (int x = 0; x < mw; ++x) {
            const double s = s0 + (x + 0.5) / scale, t = t1 - (y + 0.5) / scale;
            field[static_cast<std::size_t>(y) * mw + x] = sample(l, s, t);
        }
    }
    for (int y = 0; y < mh; ++y) {
        for (int x = 0; x < mw; ++x) {
            const double e = field[static_cast<std::size_t>(y) * mw + x];
            std::uint8_t c[3];
            if (std::isnan(e)) {
                canvas.set(kMargin + x, top + y, kGrey);
                continue;
            }
            false_colour((e - lo) / (hi - lo), c);
            // Isolux lines: where the band changes toward the right or lower neighbour.
            const bool right = x + 1 < mw &&
                               !std::isnan(field[static_cast<std::size_t>(y) * mw + x + 1]) &&
                               band(field[static_cast<std::size_t>(y) * mw + x + 1]) != band(e);
            const bool down = y + 1 < mh &&
                              !std::isnan(field[static_cast<std::size_t>(y + 1) * mw + x]) &&
                              band(field[static_cast<std::size_t>(y + 1) * mw + x]) != band(e);
            canvas.set(kMargin + x, top + y, right || down ? kContour : c);
        }
    }
    // Frame.
    canvas.frame(kMargin, top, kMargin + mw, top + mh);
    // Luminaires: white rings with a black edge where they project inside the map.
    for (const dvec3& p : luminaires) {
        const double s = glm::dot(p - l.origin, l.e1), t = glm::dot(p - l.origin, l.e2);
        if (s < s0 || s > s1 || t < t0 || t > t1) continue;
        const int cx = kMargin + static_cast<int>(std::lround((s - s0) * scale));
        const int cy = top + static_cast<int>(std::lround((t1 - t) * scale));
        for (int dy = -9; dy <= 9; ++dy) {
            for (int dx = -9; dx <= 9; ++dx) {
                const double r = std::hypot(dx, dy);
                if (r <= 8.5 && r > 6.5) canvas.set(cx + dx, cy + dy, kBlack);
                if (r <= 6.5 && r > 3.5) canvas.set(cx + dx, cy + dy, kWhite);
                if (r <= 3.5 && r > 2.0) canvas.set(cx + dx, cy + dy, kBlack);
            }
        }
    }
    // Scale bar: hi at the top, ticks and labels at the isolux levels and the ends.
    ScaleBar bar;
    bar.x = kMargin + mw + kMargin;
    bar.top = top;
    bar.height = mh;
    bar.scale = [lo, hi](double e) { return (e - lo) / (hi - lo); };
    bar.ticks = {hi};
    for (auto it = levels.rbegin(); it != levels.rend(); ++it) {
        if (*it > lo && *it < hi) bar.ticks.push_back(*it);
    }
    bar.ticks.push_back(lo);
    bar.unit = content.unit;
    draw_scale_bar(canvas, bar);
    canvas.text(kMargin, top + mh + 12, content.caption, kBlack);
    return canvas.take();
}

}  // namespace

Image render_grid(const solver::GridResult& g, const std::vector<glm::dvec3>& luminaires) {
    const double lo = *std::min_element(g.lux.begin(), g.lux.end());
    const double hi = *std::max_element(g.lux.begin(), g.lux.end());
    double sum = 0.0;
    for (double e : g.lux) sum += e;
    const double avg = sum / static_cast<double>(g.lux.size());
    const std::string caption = fmt::format("Emin {}  Eavg {}  Emax {} lx  U0 {:.2f}", label(lo),
                                            label(avg), label(hi), avg > 0.0 ? lo / avg : 0.0);
    const double top = hi > lo ? hi : lo + std::max(1.0, std::abs(lo) * 0.01);
    return render_map(g, {g.lux, isolux_levels(lo, top), "lx", caption}, luminaires);
}

Image render_daylight_factor(const solver::GridResult& g) {
    if (g.df_pct.empty()) throw std::invalid_argument("render_daylight_factor: no daylight factor");
    const double hi = *std::max_element(g.df_pct.begin(), g.df_pct.end());
    const std::string caption =
        fmt::format("DF min {}  mean {}  median {}  max {} %", label(g.df_min_pct),
                    label(g.df_avg_pct), label(g.df_median_pct), label(hi));
    return render_map(g, {g.df_pct, {2.0, 5.0}, "%", caption}, {});
}

std::string encode_png(const Image& image) {
    std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
    for (int y = 0; y < image.height; ++y) {
        rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(
            &image.rgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * 3]);
    }
    std::string out;
    if (!encode_png_c(image.width, image.height, rows.data(), &out)) {
        throw std::runtime_error("libpng could not encode the image");
    }
    return out;
}

void write_grid_png(const std::filesystem::path& path, const solver::GridResult& g,
                    const std::vector<glm::dvec3>& luminaires) {
    write_file_atomic(path, encode_png(render_grid(g, luminaires)));
}

}  // namespace exitance::report
