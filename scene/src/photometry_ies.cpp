/// IES LM-63 files (ANSI/IES LM-63-1986, -1991, -1995, -2002, -2019, "Standard File Format for
/// the Electronic Transfer of Photometric Data") to a type C table; docs/photometry.md says what
/// is accepted.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "exitance/scene/photometry.h"
#include "exitance/scene/source_loc.h"
#include "photometry_reader.h"
#include "toml_reader.h"

namespace exitance::scene {
namespace {

namespace fs = std::filesystem;
using detail::CheckedReader;
using detail::finish;
using detail::format_number;
using detail::GivenPlanes;
using detail::kAngleEps;
using detail::parse_double;
using detail::read_text;
using detail::split_lines;
using detail::trim;

struct Token {
    std::string_view text;
    int line = 0;
};

/// The numbers after the TILT= line (or of a tilt file), read one at a time with their lines.
class TokenReader : public CheckedReader<TokenReader> {
public:
    static constexpr const char* kCountHint = "do the angle counts match the data?";

    TokenReader(std::string file, const std::vector<std::string_view>& lines, int first_line)
        : file_(std::move(file)) {
        last_line_ = static_cast<int>(lines.size());
        for (std::size_t k = static_cast<std::size_t>(first_line); k < lines.size(); ++k) {
            std::string_view l = lines[k];
            std::size_t at = 0;
            while (at < l.size()) {
                while (at < l.size() &&
                       (std::isspace(static_cast<unsigned char>(l[at])) || l[at] == ',')) {
                    ++at;
                }
                std::size_t end = at;
                while (end < l.size() && !std::isspace(static_cast<unsigned char>(l[end])) &&
                       l[end] != ',') {
                    ++end;
                }
                if (end > at) tokens_.push_back({l.substr(at, end - at), static_cast<int>(k) + 1});
                at = end;
            }
        }
    }

    [[noreturn]] void fail(int line, const std::string& message) const {
        throw InputError(SourceLoc{file_, line, 0}, message);
    }

    double number(const std::string& what) {
        if (next_ >= tokens_.size()) {
            fail(last_line_, fmt::format("the file ends early: expected {}", what));
        }
        const Token& t = tokens_[next_++];
        const std::optional<double> x = parse_double(t.text);
        if (!x) fail(t.line, fmt::format("expected {}, got '{}'", what, printable_token(t.text)));
        if (!std::isfinite(*x)) {
            fail(t.line, fmt::format("{} must be a finite number, got '{}'", what,
                                     printable_token(t.text)));
        }
        line_ = t.line;
        return *x;
    }

    [[nodiscard]] int line() const { return line_; }
    [[nodiscard]] bool done() const { return next_ >= tokens_.size(); }
    [[nodiscard]] std::size_t remaining() const { return tokens_.size() - next_; }
    [[nodiscard]] int next_line() const { return done() ? last_line_ : tokens_[next_].line; }

private:
    std::string file_;
    std::vector<Token> tokens_;
    std::size_t next_ = 0;
    int line_ = 0;
    int last_line_ = 0;
};

TiltTable read_tilt(TokenReader& r) {
    TiltTable t;
    t.lamp_geometry = r.integer("the lamp-to-luminaire geometry", 1, 3);
    const int n = r.integer("the number of tilt angles", 1, 100000);
    t.angles_deg = r.angles(n, "tilt angle", 0.0, 180.0);
    for (int k = 0; k < n; ++k) {
        const double f = r.number(fmt::format("tilt factor {} of {}", k + 1, n));
        if (f < 0.0) {
            r.fail(r.line(),
                   fmt::format("tilt factor {} is negative: {}", k + 1, format_number(f)));
        }
        t.factors.push_back(f);
    }
    return t;
}

std::string upper(std::string_view s) {
    std::string out(s);
    for (char& ch : out) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return out;
}

/// The LM-63 edition the format line names; none (LM-63-1986) when there is no format line.
std::string ies_standard(const std::vector<std::string_view>& lines) {
    const std::string first = lines.empty() ? std::string() : upper(trim(lines[0]));
    if (first.rfind("IESNA:LM-63-1995", 0) == 0) {
        return "LM-63-1995";
    }
    if (first.rfind("IESNA:LM-63-2002", 0) == 0) {
        return "LM-63-2002";
    }
    if (first.rfind("IES:LM-63-2019", 0) == 0 || first.rfind("IESNA:LM-63-2019", 0) == 0) {
        return "LM-63-2019";
    }
    if (first.rfind("IESNA91", 0) == 0) {
        return "LM-63-1991";
    }
    return "LM-63-1986";  // no format line: labels run up to TILT=
}

/// The [KEYWORD] lines from line index `k` up to TILT= (a [MORE] line continues the keyword
/// before it); returns the index of the TILT= line.
std::size_t read_keywords(const std::vector<std::string_view>& lines, std::size_t k,
                          const std::string& file, Photometry& p) {
    std::string last_keyword;
    for (; k < lines.size(); ++k) {
        const std::string_view l = trim(lines[k]);
        if (upper(l.substr(0, 4)) == "TILT") break;
        if (!l.empty() && l.front() == '[') {
            const std::size_t close = l.find(']');
            if (close == std::string_view::npos) {
                throw InputError(SourceLoc{file, static_cast<int>(k) + 1, 0},
                                 "keyword line has no closing ']'");
            }
            const std::string key = upper(l.substr(1, close - 1));
            const std::string value(trim(l.substr(close + 1)));
            if (key == "MORE" && !last_keyword.empty()) {
                p.keywords[last_keyword] += "\n" + value;
            } else {
                p.keywords.emplace(key, value);
                last_keyword = key;
            }
        }
    }
    if (k >= lines.size()) {
        throw InputError(
            SourceLoc{file, static_cast<int>(std::max<std::size_t>(lines.size(), 1)), 0},
            "no TILT= line: not an IES LM-63 file");
    }
    return k;
}

/// The TILT= line (1-based `tilt_line`): NONE, INCLUDE (the table follows, read from `r`) or
/// the name of a tilt file, read relative to `dir`.
void read_tilt_line(std::string_view tilt_text, int tilt_line, const std::string& file,
                    const fs::path& dir, TokenReader& r, Photometry& p) {
    const std::size_t eq = tilt_text.find('=');
    if (eq == std::string_view::npos) {
        throw InputError(SourceLoc{file, tilt_line, 0},
                         "expected TILT=NONE, TILT=INCLUDE or "
                         "TILT=<file>");
    }
    const std::string tilt_value(trim(tilt_text.substr(eq + 1)));
    if (upper(tilt_value) == "INCLUDE") {
        p.tilt = read_tilt(r);
    } else if (upper(tilt_value) != "NONE") {
        if (tilt_value.empty()) {
            throw InputError(SourceLoc{file, tilt_line, 0}, "TILT= names no file");
        }
        const fs::path tilt_path =
            fs::path(tilt_value).is_absolute() ? fs::path(tilt_value) : dir / tilt_value;
        const std::string tilt_file_text =
            read_text(tilt_path, SourceLoc{file, tilt_line, 0}, "TILT file");
        TokenReader tr(tilt_path.string(), split_lines(tilt_file_text), 0);
        p.tilt = read_tilt(tr);
        if (!tr.done()) {
            tr.fail(tr.next_line(), fmt::format("{} values after the tilt table: do the counts "
                                                "match the data?",
                                                tr.remaining()));
        }
    }
}

/// The numbers between the tilt data and the angles.
struct IesHeader {
    int lamps = 0;
    double lumens = 0.0;  ///< per lamp; -1 for absolute photometry
    int nv = 0;           ///< vertical angles
    int nh = 0;           ///< horizontal angles
    double factor = 1.0;  ///< on every candela value: multiplier x ballast (x ballast-lamp)
    double to_m = 1.0;    ///< units type 1 (feet) or 2 (metres) to metres
    double width = 0.0, length = 0.0, height = 0.0;  ///< the luminous opening, in the file's units
};

/// The luminous opening of LM-63-2002 (its table of shapes): width across the 90-270 degree
/// axis, length along the 0-180 degree axis, height along the photometric axis; negative values
/// mark round shapes. Boxes, vertical (elliptic) cylinders and spheroids are modelled, and the
/// legacy round opening that writes the diameter as a negative width (or length) beside a 0;
/// the other shapes (horizontal cylinders, vertical discs) and points leave it absent, saying
/// why (docs/photometry.md).
void ies_luminous_area(const IesHeader& h, Photometry& p) {
    const double w = h.width * h.to_m, l = h.length * h.to_m, ht = h.height * h.to_m;
    LuminousArea a;
    a.along_c0_m = std::abs(l);
    a.along_c90_m = std::abs(w);
    a.height_m.fill(std::abs(ht));
    if (w > 0.0 && l > 0.0 && ht >= 0.0) {
        a.shape = LuminousArea::Shape::box;
    } else if (w < 0.0 && l < 0.0 && ht >= 0.0) {
        a.shape = LuminousArea::Shape::cylinder;
    } else if ((w < 0.0 && l == 0.0) || (w == 0.0 && l < 0.0)) {
        // The legacy round opening (ERCO's and BEGA's files): one negative dimension, the
        // diameter, the other 0. A disc, or with a height a vertical cylinder.
        if (ht < 0.0) {
            p.no_luminous_area = fmt::format(
                "its luminous opening (width {}, length {}, height {} m) is not a rectangle, "
                "box, ellipse, vertical cylinder or spheroid, the LM-63 shapes glare models",
                format_number(w), format_number(l), format_number(ht));
            return;
        }
        a.shape = LuminousArea::Shape::cylinder;
        a.along_c0_m = a.along_c90_m = std::abs(w != 0.0 ? w : l);
    } else if (w < 0.0 && l < 0.0 && ht < 0.0) {
        a.shape = LuminousArea::Shape::ellipsoid;
    } else if (w == 0.0 && l == 0.0 && ht == 0.0) {
        p.no_luminous_area = "the file gives no luminous opening (width, length and height 0)";
        return;
    } else {
        p.no_luminous_area = fmt::format(
            "its luminous opening (width {}, length {}, height {} m) is not a rectangle, box, "
            "ellipse, vertical cylinder or spheroid, the LM-63 shapes glare models",
            format_number(w), format_number(l), format_number(ht));
        return;
    }
    p.luminous_area = a;
}

IesHeader read_header(TokenReader& r, const std::string& standard) {
    IesHeader h;
    h.lamps = r.integer("the number of lamps", 1, 1000000);
    h.lumens = r.number("lumens per lamp");
    if (!(h.lumens > 0.0) && h.lumens != -1.0) {
        r.fail(r.line(), fmt::format("lumens per lamp must be > 0, or -1 for absolute "
                                     "photometry, got {}",
                                     format_number(h.lumens)));
    }
    const double multiplier = r.number("the candela multiplier");
    if (!(multiplier > 0.0)) {
        r.fail(r.line(), fmt::format("the candela multiplier must be > 0, got {}",
                                     format_number(multiplier)));
    }
    h.nv = r.integer("the number of vertical angles", 2, 100000);
    h.nh = r.integer("the number of horizontal angles", 1, 100000);
    const int type = r.integer("the photometric type", 1, 3);
    if (type != 1) {
        r.fail(r.line(), fmt::format("photometric type {} (type {}) is not supported: only type C "
                                     "(1), the type of interior and road luminaires",
                                     type, type == 2 ? "B" : "A"));
    }
    h.to_m = r.integer("the units type", 1, 2) == 1 ? 0.3048 : 1.0;
    h.width = r.number("the luminous opening width");
    h.length = r.number("the luminous opening length");
    h.height = r.number("the luminous opening height");
    const double ballast = r.number("the ballast factor");
    if (!(ballast > 0.0)) {
        r.fail(r.line(),
               fmt::format("the ballast factor must be > 0, got {}", format_number(ballast)));
    }
    // LM-63-1986/1991/1995: the ballast-lamp photometric factor; 2002: "future use"; 2019:
    // the file generation type. Only the first is a factor on the candela values.
    const double second = r.number("the ballast-lamp factor (future use, or file generation type)");
    h.factor = multiplier * ballast;
    if (standard == "LM-63-1986" || standard == "LM-63-1991" || standard == "LM-63-1995") {
        if (!(second > 0.0)) {
            r.fail(r.line(), fmt::format("the ballast-lamp photometric factor must be > 0, got {}",
                                         format_number(second)));
        }
        h.factor *= second;
    }
    r.number("the input watts");
    return h;
}

/// The vertical (gamma) angles, and the horizontal (C) angles, whose range gives the symmetry.
void read_angles(TokenReader& r, const IesHeader& h, Photometry& p, GivenPlanes& g) {
    p.gamma_deg = r.angles(h.nv, "vertical angle", 0.0, 180.0);
    const bool gamma_ok = (std::abs(p.gamma_deg.front()) < kAngleEps ||
                           std::abs(p.gamma_deg.front() - 90.0) < kAngleEps) &&
                          (std::abs(p.gamma_deg.back() - 90.0) < kAngleEps ||
                           std::abs(p.gamma_deg.back() - 180.0) < kAngleEps);
    if (!gamma_ok) {
        r.fail(r.line(),
               fmt::format("type C vertical angles must start at 0 or 90 and end at 90 "
                           "or 180 degrees, got {} .. {}",
                           format_number(p.gamma_deg.front()), format_number(p.gamma_deg.back())));
    }
    g.c_deg = r.angles(h.nh, "horizontal angle", 0.0, 360.0);
    const double h0 = g.c_deg.front(), h1 = g.c_deg.back();
    const auto is = [](double a, double b) { return std::abs(a - b) < kAngleEps; };
    if (is(h0, 0.0) && h.nh == 1) {
        p.symmetry = PhotometrySymmetry::rotational;
    } else if (is(h0, 0.0) && is(h1, 90.0)) {
        p.symmetry = PhotometrySymmetry::quadrant;
    } else if (is(h0, 0.0) && is(h1, 180.0)) {
        p.symmetry = PhotometrySymmetry::bilateral_0_180;
    } else if (is(h0, 90.0) && is(h1, 270.0)) {
        p.symmetry = PhotometrySymmetry::bilateral_90_270;
    } else if (is(h0, 0.0) && h1 > 180.0) {
        p.symmetry = PhotometrySymmetry::none;
    } else {
        r.fail(r.line(), fmt::format("horizontal angles {} .. {}: type C needs 0 (one angle), "
                                     "0 .. 90, 0 .. 180, 90 .. 270 or 0 .. 360 degrees",
                                     format_number(h0), format_number(h1)));
    }
}

/// The candela values, one row of nv per horizontal angle, times the header's factor; nothing
/// may follow them.
void read_candela(TokenReader& r, const IesHeader& h, const Photometry& p, GivenPlanes& g) {
    const int nv = h.nv, nh = h.nh;
    for (int hi = 0; hi < nh; ++hi) {
        std::vector<double> row;
        for (int v = 0; v < nv; ++v) {
            const std::string what =
                fmt::format("candela value at C = {}, gamma = {} degrees ({} of {} x {})",
                            format_number(g.c_deg[std::size_t(hi)]),
                            format_number(p.gamma_deg[std::size_t(v)]), hi * nv + v + 1, nh, nv);
            const double cd = r.number(what);
            if (cd < 0.0)
                r.fail(r.line(), fmt::format("{} is negative: {}", what, format_number(cd)));
            row.push_back(cd * h.factor);
        }
        g.rows.push_back(std::move(row));
    }
    if (!r.done()) {
        r.fail(r.next_line(), fmt::format("{} values after the candela table of {} horizontal x {} "
                                          "vertical angles: do the counts match the data?",
                                          r.remaining(), nh, nv));
    }
}

}  // namespace

Photometry parse_ies(std::string_view text, const std::string& file, const fs::path& dir) {
    Photometry p;
    p.file = file;
    p.format = PhotometryFormat::ies;
    const std::vector<std::string_view> lines = split_lines(text);
    p.standard = ies_standard(lines);
    const std::size_t tilt = read_keywords(lines, p.standard != "LM-63-1986" ? 1 : 0, file, p);
    TokenReader r(file, lines, static_cast<int>(tilt) + 1);
    read_tilt_line(trim(lines[tilt]), static_cast<int>(tilt) + 1, file, dir, r, p);
    const IesHeader h = read_header(r, p.standard);
    GivenPlanes g;
    read_angles(r, h, p, g);
    read_candela(r, h, p, g);
    if (h.lumens > 0.0) p.lamp_flux_lm = h.lamps * h.lumens;
    ies_luminous_area(h, p);
    finish(p, g);
    return p;
}

}  // namespace exitance::scene
