/// load_case: the case file (SPEC.md "Case file") from TOML to validated structs.
///
/// Entries are read in file order, so the first error reported is the first in the file.
/// Names that refer to other entries (materials, surfaces, sensors, grids) are resolved after
/// the whole file is read, so an entry may refer to one defined further down.

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include <fmt/format.h>
#include <toml++/toml.h>
#include <glm/geometric.hpp>

#include "exitance/scene/case.h"
#include "suggest.h"
#include "toml_reader.h"

namespace exitance::scene {
namespace {

namespace fs = std::filesystem;
using detail::did_you_mean;
using detail::format_number;
using detail::format_vec3;
using detail::kNonNegative;
using detail::kPositive;
using detail::kReflectance;
using detail::kUnitFraction;
using detail::Range;
using detail::Reader;
using detail::Scope;

constexpr Range kOpenUnit{0.0, 1.0, true, true};       ///< (0, 1): converge
constexpr Range kFieldOfView{0.0, 180.0, true, true};  ///< (0, 180) degrees
constexpr std::int64_t kMaxInt = std::numeric_limits<int>::max();
constexpr std::int64_t kMaxLuminaireCopies = 1'000'000;
constexpr std::int64_t kMaxImageSide = 16384;
/// Polygons must be planar to this fraction of their size (bounding-box diagonal).
constexpr double kPlanarTolerance = 1e-6;

const Scope kRoot{"at top level", "", ""};

/// The top-level keys whose entries are arrays of tables ([[material]] ...).
constexpr std::array<std::string_view, 7> kArraySections = {
    "material", "surface", "luminaire", "grid", "sensor", "view", "expect"};

bool is_array_section(std::string_view key) {
    return std::find(kArraySections.begin(), kArraySections.end(), key) != kArraySections.end();
}

int box_face_index(std::string_view face) {
    for (int i = 0; i < 6; ++i) {
        if (face == kBoxFaces[i]) {
            return i;
        }
    }
    return -1;
}

Scope entity_scope(std::string_view kind, const std::string& name) {
    return Scope{fmt::format("in [[{}]] '{}'", kind, name), "",
                 fmt::format(" of {} '{}'", kind, name)};
}

/// The plane of a polygon: centroid, unit normal (Newell), area and size (bounding-box
/// diagonal), from which planarity and degeneracy are judged relative to the size.
struct PlaneFit {
    glm::dvec3 centroid{0.0};
    glm::dvec3 normal{0.0};
    double area_m2 = 0.0;
    double size_m = 0.0;
};

PlaneFit fit_plane(const std::vector<glm::dvec3>& points) {
    PlaneFit fit;
    glm::dvec3 lo = points.front();
    glm::dvec3 hi = points.front();
    for (const glm::dvec3& p : points) {
        fit.centroid += p;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    fit.centroid /= static_cast<double>(points.size());
    fit.size_m = glm::length(hi - lo);
    glm::dvec3 twice_area{0.0};
    for (std::size_t i = 0; i < points.size(); ++i) {
        const glm::dvec3 a = points[i] - fit.centroid;
        const glm::dvec3 b = points[(i + 1) % points.size()] - fit.centroid;
        twice_area += glm::cross(a, b);
    }
    const double length = glm::length(twice_area);
    fit.area_m2 = 0.5 * length;
    if (length > 0.0) {
        fit.normal = twice_area / length;
    }
    return fit;
}

/// A polygon as read: its points, the nodes they came from (for error locations) and its plane.
struct PolygonInput {
    std::vector<glm::dvec3> points;
    std::vector<const toml::node*> nodes;
    PlaneFit plane;
};

/// A box face's boundary condition as read, before it is merged with the surface's.
struct FaceBc {
    BoundaryCondition bc;
    bool exitance_given = false;
};

/// TOML basic string holding `text` verbatim.
std::string toml_quote(std::string_view text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// ---------------------------------------------------------------------------------------------
// --set KEY=VALUE

const SourceLoc kOverrideLoc{std::string(detail::kOverrideFile), 1, 1};

/// Splits "solver.texel_size_m" into its parts; empty when it is not a dotted path of bare keys.
std::vector<std::string> split_override_key(std::string_view key) {
    std::vector<std::string> parts(1);
    for (const char c : key) {
        if (c == '.') {
            parts.emplace_back();
        } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') {
            parts.back() += c;
        } else {
            return {};
        }
    }
    for (const std::string& part : parts) {
        if (part.empty()) {
            return {};
        }
    }
    return parts;
}

std::optional<toml::table> try_parse(const std::string& text) {
    try {
        return toml::parse(text, detail::kOverrideFile);
    } catch (const toml::parse_error&) {
        return std::nullopt;
    }
}

/// Whether the snippet holds exactly the one dotted key of the override (and nothing that a
/// newline in the value might have smuggled in).
bool is_single_path(const toml::table& t, std::size_t depth) {
    if (t.size() != 1) {
        return false;
    }
    if (depth == 1) {
        return true;
    }
    const toml::table* inner = t.begin()->second.as_table();
    return inner != nullptr && is_single_path(*inner, depth - 1);
}

bool is_array_of_tables(const toml::node& n) {
    const toml::array* a = n.as_array();
    return a != nullptr && !a->empty() &&
           std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_table(); });
}

/// Moves the snippet's single entry into `dst`, descending into tables the file already has.
/// The moved nodes keep their "--set" source, so errors in them point at the override.
void merge_override(toml::table& dst, toml::table& src, const Override& o,
                    const std::vector<std::string>& parts, std::size_t depth) {
    auto entry = src.begin();
    const toml::key& key = entry->first;
    toml::node& value = entry->second;
    std::string here = parts.front();
    for (std::size_t i = 1; i <= depth; ++i) {
        here += "." + parts[i];
    }
    toml::node* existing = dst.get(key.str());
    if (existing != nullptr && is_array_of_tables(*existing)) {
        throw InputError(kOverrideLoc, fmt::format("cannot override '{}': '{}' is an array of "
                                                   "tables, whose entries --set cannot name",
                                                   o.key, here));
    }
    const bool leaf = depth + 1 == parts.size();
    if (!leaf && existing != nullptr) {
        if (toml::table* inner = existing->as_table()) {
            merge_override(*inner, *value.as_table(), o, parts, depth + 1);
            return;
        }
        throw InputError(kOverrideLoc,
                         fmt::format("cannot override '{}': '{}' is not a table", o.key, here));
    }
    value.visit([&](auto&& v) { dst.insert_or_assign(toml::key{key}, std::move(v)); });
}

void apply_override(toml::table& root, const Override& o) {
    const std::vector<std::string> parts = split_override_key(o.key);
    if (parts.empty()) {
        throw InputError(kOverrideLoc,
                         fmt::format("bad override key '{}': give a dotted path of bare keys, "
                                     "e.g. solver.texel_size_m=0.02",
                                     o.key));
    }
    if (is_array_section(parts.front())) {
        throw InputError(kOverrideLoc, fmt::format("cannot override '{}': [[{}]] entries cannot "
                                                   "be set with --set",
                                                   o.key, parts.front()));
    }
    // The value is TOML (0.02, true, "gl", [1, 2, 3]); anything else is taken as a bare string,
    // so that --set solver.backend=cpu works without shell-quoted quotes.
    std::optional<toml::table> snippet = try_parse(o.key + " = " + o.value);
    if (!snippet || !is_single_path(*snippet, parts.size())) {
        snippet = try_parse(o.key + " = " + toml_quote(o.value));
    }
    if (!snippet) {
        // A dotted path of bare keys and a quoted string always parse.
        throw std::logic_error("override snippet does not parse: " + o.key);
    }
    merge_override(root, *snippet, o, parts, 0);
}

// ---------------------------------------------------------------------------------------------
// The case file

std::string read_case_file(const fs::path& path) {
    const SourceLoc at{path.string(), 0, 0};
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        throw InputError(at, "cannot read case file: no such file");
    }
    if (fs::is_directory(path, ec)) {
        throw InputError(at, "cannot read case file: it is a directory");
    }
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in || in.bad()) {
        throw InputError(at, "cannot read case file: permission denied or read error");
    }
    return text.str();
}

class CaseParser {
public:
    explicit CaseParser(const fs::path& path) : r_(path.string()) {
        const SourceLoc file_loc{path.string(), 0, 0};
        case_.path = path;
        case_.dir = path.parent_path();
        case_.name = path.stem().string();
        case_.solver = preset(Quality::normal);
        case_.solver.loc = file_loc;
        case_.effects.loc = file_loc;
        case_.environment.loc = file_loc;
    }

    Case parse(const toml::table& root) {
        static const std::initializer_list<std::string_view> kTopKeys = {
            "name",      "solver", "effects", "environment", "material", "surface",
            "luminaire", "grid",   "sensor",  "fit",         "view",     "expect"};
        for (const auto& [key, node, element] : top_level_units(root)) {
            const std::string_view k = key->str();
            if (k == "name") {
                parse_name(*node);
            } else if (k == "solver") {
                parse_solver(*node);
            } else if (k == "effects") {
                parse_effects(*node);
            } else if (k == "environment") {
                parse_environment(*node);
            } else if (k == "fit") {
                parse_fit(*node);
            } else if (is_array_section(k)) {
                parse_entry(k, *node, element);
            } else {
                r_.unknown_key(*key, kRoot, kTopKeys);
            }
        }
        for (const auto& resolve : deferred_) {
            resolve();
        }
        return std::move(case_);
    }

private:
    /// One top-level key, or one entry of an array of tables.
    struct Unit {
        const toml::key* key;
        const toml::node* node;
        bool element;  ///< an entry of an array of tables
    };

    /// Top-level keys and array-of-table entries in file order ([[material]] entries may
    /// interleave with [[surface]] entries).
    static std::vector<Unit> top_level_units(const toml::table& root) {
        std::vector<Unit> units;
        std::vector<const toml::source_region*> where;
        for (const auto& [key, node] : Reader::in_file_order(root)) {
            const toml::array* entries = node->as_array();
            if (is_array_section(key->str()) && entries != nullptr) {
                for (const toml::node& entry : *entries) {
                    units.push_back({key, &entry, true});
                    where.push_back(&entry.source());
                }
            } else {
                units.push_back({key, node, false});
                where.push_back(&key->source());
            }
        }
        std::vector<std::size_t> order(units.size());
        for (std::size_t i = 0; i < order.size(); ++i) {
            order[i] = i;
        }
        const auto rank = [&](std::size_t i) {
            const toml::source_region& r = *where[i];
            const bool from_file = r.path && *r.path != detail::kOverrideFile;
            return std::tuple{from_file ? 1 : 0, r.begin.line, r.begin.column, i};
        };
        std::sort(order.begin(), order.end(),
                  [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
        std::vector<Unit> sorted;
        for (const std::size_t i : order) {
            sorted.push_back(units[i]);
        }
        return sorted;
    }

    void parse_entry(std::string_view kind, const toml::node& node, bool element) {
        if (!element) {
            r_.fail(node, fmt::format("{} must be an array of tables ([[{}]]), got {}", kind, kind,
                                      detail::type_name(node)));
        }
        const toml::table* t = node.as_table();
        if (t == nullptr) {
            r_.fail(node, fmt::format("each {} entry must be a table, got {}", kind,
                                      detail::type_name(node)));
        }
        if (kind == "material") {
            parse_material(*t);
        } else if (kind == "surface") {
            parse_surface(*t);
        } else if (kind == "luminaire") {
            parse_luminaire(*t);
        } else if (kind == "grid") {
            parse_grid(*t);
        } else if (kind == "sensor") {
            parse_sensor(*t);
        } else if (kind == "view") {
            parse_view(*t);
        } else {
            parse_expect(*t);
        }
    }

    // -- helpers ----------------------------------------------------------------------------

    /// The `name` of an array-of-tables entry: required, non-empty, unique among its kind.
    template <class Entity>
    std::string entity_name(const toml::table& t, std::string_view kind,
                            const std::vector<Entity>& existing) const {
        const toml::node* node = t.get("name");
        if (node == nullptr) {
            r_.fail(t, fmt::format("[[{}]] needs a name", kind));
        }
        const Scope s{fmt::format("in [[{}]]", kind), "", fmt::format(" of [[{}]]", kind)};
        std::string name = r_.name(*node, s, "name");
        for (const Entity& e : existing) {
            if (e.name == name) {
                r_.fail(*node, fmt::format("{} '{}' is defined twice (first at {})", kind, name,
                                           e.loc.str()));
            }
        }
        return name;
    }

    template <class Entity>
    static std::vector<std::string> names_of(const std::vector<Entity>& entities) {
        std::vector<std::string> names;
        for (const Entity& e : entities) {
            names.push_back(e.name);
        }
        return names;
    }

    int resolve_material(const std::string& name, const SourceLoc& at,
                         const std::string& subject) const {
        const int index = case_.find_material(name);
        if (index < 0) {
            r_.fail(at, fmt::format("{} uses unknown material '{}'{}", subject, name,
                                    did_you_mean(name, names_of(case_.materials))));
        }
        return index;
    }

    const Surface* find_surface(std::string_view name) const {
        for (const Surface& s : case_.surfaces) {
            if (s.name == name) {
                return &s;
            }
        }
        return nullptr;
    }

    /// Checks a reference to a surface: "desk", "room/floor" (a box face) or "model/top" (a
    /// mesh group, checked when the mesh is read). `subject` starts the message ("grid 'g' is
    /// over"); `need_planar` refuses a whole box.
    void check_surface_ref(const std::string& ref, const SourceLoc& at, const std::string& subject,
                           bool need_planar) const {
        if (const Surface* s = find_surface(ref)) {
            if (need_planar && s->kind == ShapeKind::box) {
                r_.fail(at, fmt::format("{} box '{}', which is not planar: name one of its faces, "
                                        "e.g. '{}/floor'",
                                        subject, ref, ref));
            }
            return;
        }
        const std::size_t slash = ref.find('/');
        if (slash != std::string::npos) {
            const std::string owner = ref.substr(0, slash);
            if (const Surface* s = find_surface(owner)) {
                if (s->kind == ShapeKind::mesh) {
                    return;
                }
                if (s->kind == ShapeKind::box) {
                    if (box_face_index(ref.substr(slash + 1)) >= 0) {
                        return;
                    }
                    std::vector<std::string> faces;
                    for (const char* face : kBoxFaces) {
                        faces.push_back(owner + "/" + face);
                    }
                    r_.fail(at, fmt::format("{} unknown face '{}'{}", subject, ref,
                                            did_you_mean(ref, faces)));
                }
                r_.fail(at, fmt::format("{} '{}', but surface '{}' has no named parts", subject,
                                        ref, owner));
            }
        }
        std::vector<std::string> candidates;
        for (const Surface& s : case_.surfaces) {
            candidates.push_back(s.name);
            if (s.kind == ShapeKind::box) {
                for (const char* face : kBoxFaces) {
                    candidates.push_back(s.name + "/" + face);
                }
            }
        }
        r_.fail(at, fmt::format("{} unknown surface '{}'{}", subject, ref,
                                did_you_mean(ref, candidates)));
    }

    /// Normalised copy of a direction already checked to be non-zero.
    static glm::dvec3 unit(const glm::dvec3& v) { return v / glm::length(v); }

    // -- top-level tables ---------------------------------------------------------------------

    void parse_name(const toml::node& node) {
        case_.name = r_.name(node, kRoot, "name");
        if (case_.name.find_first_of("/\\") != std::string::npos) {
            r_.fail(node, fmt::format("name must not contain '/' or '\\' (it names the output "
                                      "folder), got \"{}\"",
                                      case_.name));
        }
    }

    void parse_solver(const toml::node& node) {
        const Scope s{"in [solver]", "solver.", ""};
        const toml::table& t = r_.table(node, kRoot, "solver");
        std::string backend = "auto";
        std::optional<Quality> quality;
        std::optional<double> texel_size_m, patch_size_m, converge;
        std::optional<bool> adaptive;
        std::optional<std::int64_t> max_shots;
        std::optional<int> shooter_samples;
        std::optional<double> near_factor, refine_cv, refine_effect;
        std::optional<int> item_buffer_px;
        std::optional<ThermalReference> thermal_reference;
        std::optional<EffectMode> overshoot;
        std::optional<Transport> transport;
        std::optional<double> coarse_spacing_m, fine_share;
        const toml::node* texel_node = nullptr;
        const toml::node* patch_node = nullptr;
        r_.for_each(
            t, s,
            {"backend", "quality", "texel_size_m", "patch_size_m", "adaptive", "converge",
             "max_shots", "shooter_samples", "near_factor", "item_buffer_px", "refine_cv",
             "refine_effect", "thermal_reference", "overshoot", "transport", "coarse_spacing_m", "fine_share"},
            [&](const toml::key& key, const toml::node& v) {
                const std::string_view k = key.str();
                if (k == "backend") {
                    static constexpr const char* kBackends[] = {"auto", "gl", "cpu"};
                    backend = kBackends[r_.choice(v, s, k, {"auto", "gl", "cpu"})];
                } else if (k == "quality") {
                    quality = static_cast<Quality>(r_.choice(v, s, k, {"draft", "normal", "high"}));
                } else if (k == "texel_size_m") {
                    texel_size_m = r_.number(v, s, k, kPositive);
                    texel_node = &v;
                } else if (k == "patch_size_m") {
                    patch_size_m = r_.number(v, s, k, kPositive);
                    patch_node = &v;
                } else if (k == "adaptive") {
                    adaptive = r_.boolean(v, s, k);
                } else if (k == "converge") {
                    converge = r_.number(v, s, k, kOpenUnit);
                } else if (k == "max_shots") {
                    max_shots = r_.integer(v, s, k, 1, std::numeric_limits<std::int64_t>::max());
                } else if (k == "near_factor") {
                    near_factor = r_.number(v, s, k, kPositive);
                } else if (k == "refine_cv") {
                    refine_cv = r_.number(v, s, k, kPositive);
                } else if (k == "refine_effect") {
                    refine_effect = r_.number(v, s, k, kNonNegative);
                } else if (k == "item_buffer_px") {
                    item_buffer_px = static_cast<int>(r_.integer(v, s, k, 16, 8192));
                } else if (k == "overshoot") {
                    overshoot = static_cast<EffectMode>(r_.choice(v, s, k, {"auto", "on", "off"}));
                } else if (k == "transport") {
                    transport = static_cast<Transport>(r_.choice(v, s, k, {"two-level", "texel"}));
                } else if (k == "coarse_spacing_m") {
                    coarse_spacing_m = r_.number(v, s, k, kPositive);
                } else if (k == "fine_share") {
                    fine_share = r_.number(v, s, k, kNonNegative);
                } else if (k == "thermal_reference") {
                    thermal_reference =
                        static_cast<ThermalReference>(r_.choice(v, s, k, {"auto", "environment"}));
                } else {
                    shooter_samples = static_cast<int>(r_.integer(v, s, k, 1, kMaxInt));
                }
            });
        // The preset first, then whatever was given explicitly.
        SolverSettings out = preset(quality.value_or(Quality::normal));
        out.backend = backend;
        out.texel_size_m = texel_size_m.value_or(out.texel_size_m);
        out.patch_size_m = patch_size_m.value_or(out.patch_size_m);
        out.adaptive = adaptive.value_or(out.adaptive);
        out.converge = converge.value_or(out.converge);
        out.max_shots = max_shots.value_or(out.max_shots);
        out.shooter_samples = shooter_samples.value_or(out.shooter_samples);
        out.near_factor = near_factor.value_or(out.near_factor);
        out.item_buffer_px = item_buffer_px.value_or(out.item_buffer_px);
        out.refine_cv = refine_cv.value_or(out.refine_cv);
        out.refine_effect = refine_effect.value_or(out.refine_effect);
        out.thermal_reference = thermal_reference.value_or(out.thermal_reference);
        out.overshoot = overshoot.value_or(out.overshoot);
        out.transport = transport.value_or(out.transport);
        // The coarse lattice follows the patch size unless given (SolverSettings).
        out.coarse_spacing_m = coarse_spacing_m.value_or(0.5 * out.patch_size_m);
        out.fine_share = fine_share.value_or(out.fine_share);
        out.loc = r_.loc(t);
        if (out.texel_size_m > out.patch_size_m) {
            const auto origin = [&](bool given) {
                return given ? std::string{}
                             : fmt::format(", from quality \"{}\"", to_string(out.quality));
            };
            r_.fail(texel_node != nullptr ? *texel_node : *patch_node,
                    fmt::format("solver.texel_size_m ({}{}) must not exceed solver.patch_size_m "
                                "({}{})",
                                format_number(out.texel_size_m), origin(texel_size_m.has_value()),
                                format_number(out.patch_size_m), origin(patch_size_m.has_value())));
        }
        case_.solver = out;
    }

    void parse_effects(const toml::node& node) {
        const Scope s{"in [effects]", "effects.", ""};
        const toml::table& t = r_.table(node, kRoot, "effects");
        Effects& e = case_.effects;
        e.loc = r_.loc(t);
        r_.for_each(t, s, {"direct", "shadows", "interreflection", "thermal", "colour"},
                    [&](const toml::key& key, const toml::node& v) {
                        const std::string_view k = key.str();
                        const auto mode =
                            static_cast<EffectMode>(r_.choice(v, s, k, {"auto", "on", "off"}));
                        if (k == "direct") {
                            e.direct = mode;
                        } else if (k == "shadows") {
                            e.shadows = mode;
                        } else if (k == "interreflection") {
                            e.interreflection = mode;
                        } else if (k == "colour") {
                            e.colour = mode;
                        } else {
                            e.thermal = mode;
                        }
                    });
    }

    void parse_environment(const toml::node& node) {
        const Scope s{"in [environment]", "environment.", ""};
        const toml::table& t = r_.table(node, kRoot, "environment");
        case_.environment.loc = r_.loc(t);
        r_.for_each(t, s, {"temperature_K"}, [&](const toml::key& key, const toml::node& v) {
            case_.environment.temperature_K = r_.number(v, s, key.str(), kNonNegative);
        });
    }

    void parse_fit(const toml::node& node) {
        const Scope s{"in [fit]", "fit.", ""};
        const toml::table& t = r_.table(node, kRoot, "fit");
        Fit fit;
        fit.loc = r_.loc(t);
        bool materials_given = false;
        r_.for_each(
            t, s, {"materials", "bounds", "loss", "loss_scale_lux"},
            [&](const toml::key& key, const toml::node& v) {
                const std::string_view k = key.str();
                if (k == "materials") {
                    materials_given = true;
                    const toml::array& list = r_.array(v, s, k);
                    if (list.empty()) {
                        r_.fail(v, "fit.materials must name at least one material");
                    }
                    for (std::size_t i = 0; i < list.size(); ++i) {
                        const toml::node& entry = *list.get(i);
                        std::string name = r_.name(entry, s, fmt::format("materials[{}]", i));
                        if (std::find(fit.materials.begin(), fit.materials.end(), name) !=
                            fit.materials.end()) {
                            r_.fail(entry, fmt::format("fit.materials lists '{}' twice", name));
                        }
                        deferred_.push_back([this, name, at = r_.loc(entry)] {
                            resolve_material(name, at, "fit.materials");
                        });
                        fit.materials.push_back(std::move(name));
                    }
                } else if (k == "bounds") {
                    const toml::array& b = r_.array(v, s, k);
                    if (b.size() != 2) {
                        r_.fail(v, fmt::format("fit.bounds must be [lo, hi], got {} elements",
                                               b.size()));
                    }
                    fit.bound_lo = r_.number(*b.get(0), s, "bounds[0]");
                    fit.bound_hi = r_.number(*b.get(1), s, "bounds[1]");
                    if (!(0.0 <= fit.bound_lo && fit.bound_lo < fit.bound_hi &&
                          fit.bound_hi < 1.0)) {
                        r_.fail(v, fmt::format("fit.bounds must satisfy 0 <= lo < hi < 1, got "
                                               "[{}, {}]",
                                               format_number(fit.bound_lo),
                                               format_number(fit.bound_hi)));
                    }
                } else if (k == "loss") {
                    static constexpr const char* kLosses[] = {"huber", "squared"};
                    fit.loss = kLosses[r_.choice(v, s, k, {"huber", "squared"})];
                } else {
                    fit.loss_scale_lux = r_.number(v, s, k, kPositive);
                }
            });
        if (!materials_given) {
            r_.fail(t, "[fit] needs materials: the materials whose reflectance is fitted");
        }
        case_.fit = std::move(fit);
    }

    // -- [[material]] -------------------------------------------------------------------------

    void parse_material(const toml::table& t) {
        Material m;
        m.loc = r_.loc(t);
        m.name = entity_name(t, "material", case_.materials);
        const Scope s = entity_scope("material", m.name);
        bool reflectance_given = false;
        r_.for_each(t, s, {"name", "reflectance", "emissivity"},
                    [&](const toml::key& key, const toml::node& v) {
                        const std::string_view k = key.str();
                        if (k == "reflectance") {
                            parse_reflectance(v, s, m);
                            reflectance_given = true;
                        } else if (k == "emissivity") {
                            m.emissivity = r_.number(v, s, k, kUnitFraction);
                            m.emissivity_loc = r_.loc(key);
                        }
                    });
        if (!reflectance_given) {
            r_.fail(t, fmt::format("material '{}' needs a reflectance", m.name));
        }
        case_.materials.push_back(std::move(m));
    }

    void parse_reflectance(const toml::node& v, const Scope& s, Material& m) const {
        if (const toml::array* rgb = v.as_array()) {
            if (rgb->size() != 3) {
                r_.fail(v, fmt::format("{} must be a number or [r, g, b], got {} elements",
                                       s.field("reflectance"), rgb->size()));
            }
            for (int i = 0; i < 3; ++i) {
                m.reflectance_rgb[i] = r_.number(*rgb->get(static_cast<std::size_t>(i)), s,
                                                 fmt::format("reflectance[{}]", i), kReflectance);
            }
            const glm::dvec3& c = m.reflectance_rgb;
            m.reflectance = luminous(c);
            // Typed values: channels count as equal when they agree to decimal rounding.
            const double spread = std::max({c.r, c.g, c.b}) - std::min({c.r, c.g, c.b});
            m.coloured = spread > 1e-12;
            return;
        }
        if (!v.is_number()) {
            r_.fail(v, fmt::format("{} must be a number or [r, g, b], got {}",
                                   s.field("reflectance"), detail::type_name(v)));
        }
        m.reflectance = r_.number(v, s, "reflectance", kReflectance);
        m.reflectance_rgb = glm::dvec3(m.reflectance);
        m.coloured = false;
    }

    // -- [[surface]] --------------------------------------------------------------------------

    void parse_surface(const toml::table& t) {
        Surface sf;
        sf.loc = r_.loc(t);
        sf.bc.loc = sf.loc;
        sf.name = entity_name(t, "surface", case_.surfaces);
        if (sf.name.find('/') != std::string::npos) {
            r_.fail(*t.get("name"), fmt::format("surface name '{}' must not contain '/' (it "
                                                "separates a surface from its parts)",
                                                sf.name));
        }
        const Scope s = entity_scope("surface", sf.name);
        const std::string subject = fmt::format("surface '{}'", sf.name);
        const int index = static_cast<int>(case_.surfaces.size());

        const toml::key* shape_key = nullptr;
        const toml::key* holes_key = nullptr;
        const toml::key* materials_key = nullptr;
        const toml::key* faces_key = nullptr;
        bool material_given = false;
        bool exitance_given = false;
        PolygonInput outline;
        std::vector<PolygonInput> holes;
        std::array<std::optional<FaceBc>, 6> faces;

        r_.for_each(t, s,
                    {"name", "box", "rectangle", "polygon", "mesh", "holes", "material",
                     "materials", "faces", "two_sided", "transform", "temperature_K",
                     "heat_flux_W_m2", "exitance_lm_m2"},
                    [&](const toml::key& key, const toml::node& v) {
                        const std::string_view k = key.str();
                        if (k == "name") {
                            return;  // read by entity_name
                        }
                        if (k == "box" || k == "rectangle" || k == "polygon" || k == "mesh") {
                            if (shape_key != nullptr) {
                                r_.fail(key,
                                        fmt::format("surface '{}' has both {} and {}: give exactly "
                                                    "one of box, rectangle, polygon or mesh",
                                                    sf.name, shape_key->str(), k));
                            }
                            shape_key = &key;
                            sf.shape_loc = r_.loc(key);
                            if (k == "box") {
                                parse_box(v, s, sf);
                            } else if (k == "rectangle") {
                                parse_rectangle(v, s, sf);
                            } else if (k == "polygon") {
                                sf.kind = ShapeKind::polygon;
                                outline = parse_polygon(v, s, "polygon");
                                sf.polygon = outline.points;
                            } else {
                                parse_mesh(v, s, sf);
                            }
                        } else if (k == "holes") {
                            holes_key = &key;
                            const toml::array& list = r_.array(v, s, k);
                            for (std::size_t i = 0; i < list.size(); ++i) {
                                holes.push_back(
                                    parse_polygon(*list.get(i), s, fmt::format("holes[{}]", i)));
                                sf.holes.push_back(holes.back().points);
                            }
                        } else if (k == "material") {
                            material_given = true;
                            std::string name = r_.name(v, s, k);
                            sf.material_loc = r_.loc(v);
                            deferred_.push_back([this, index, name, subject, at = sf.material_loc] {
                                case_.surfaces[static_cast<std::size_t>(index)].material =
                                    resolve_material(name, at, subject);
                            });
                        } else if (k == "materials") {
                            materials_key = &key;
                            parse_face_materials(v, s, sf.name, index);
                        } else if (k == "faces") {
                            faces_key = &key;
                            parse_face_conditions(v, s, sf.name, faces);
                        } else if (k == "two_sided") {
                            sf.two_sided = r_.boolean(v, s, k);
                        } else if (k == "transform") {
                            sf.transform = parse_transform(v, s);
                        } else {
                            parse_condition(key, v, s, subject, sf.bc, exitance_given);
                        }
                    });

        if (shape_key == nullptr) {
            r_.fail(t, fmt::format("surface '{}' has no shape: give one of box, rectangle, polygon "
                                   "or mesh",
                                   sf.name));
        }
        if (holes_key != nullptr && sf.kind != ShapeKind::polygon) {
            r_.fail(*holes_key, fmt::format("holes of surface '{}' need a polygon; this surface "
                                            "is a {}",
                                            sf.name, shape_key->str()));
        }
        if (materials_key != nullptr && sf.kind != ShapeKind::box) {
            r_.fail(*materials_key, fmt::format("materials (per face) of surface '{}' need a box; "
                                                "give material instead",
                                                sf.name));
        }
        if (faces_key != nullptr && sf.kind != ShapeKind::box) {
            r_.fail(*faces_key, fmt::format("faces of surface '{}' need a box; give the boundary "
                                            "conditions on the surface itself",
                                            sf.name));
        }
        for (std::size_t h = 0; h < holes.size(); ++h) {
            check_in_plane(holes[h], outline, s, fmt::format("holes[{}]", h));
        }
        if (!material_given) {
            r_.fail(t, fmt::format("surface '{}' needs a material", sf.name));
        }
        for (std::size_t i = 0; i < faces.size(); ++i) {
            if (faces[i]) {
                sf.face_bc[i] = merge_conditions(sf.bc, *faces[i]);
            }
        }
        case_.surfaces.push_back(std::move(sf));
    }

    void parse_box(const toml::node& v, const Scope& s, Surface& sf) const {
        sf.kind = ShapeKind::box;
        const Scope bs = s.nested("box");
        const toml::table& t = r_.table(v, s, "box");
        std::optional<glm::dvec3> lo, hi;
        r_.for_each(t, bs, {"min", "max"}, [&](const toml::key& key, const toml::node& e) {
            (key.str() == "min" ? lo : hi) = r_.vec3(e, bs, key.str());
        });
        if (!lo || !hi) {
            r_.fail(v, fmt::format("{} needs {}", s.field("box"), lo ? "max" : "min"));
        }
        if (!(lo->x < hi->x && lo->y < hi->y && lo->z < hi->z)) {
            r_.fail(v, fmt::format("{} must have min < max on every axis, got min {} and max {}",
                                   s.field("box"), format_vec3(*lo), format_vec3(*hi)));
        }
        sf.box_min = *lo;
        sf.box_max = *hi;
    }

    void parse_rectangle(const toml::node& v, const Scope& s, Surface& sf) const {
        sf.kind = ShapeKind::rectangle;
        const Scope rs = s.nested("rectangle");
        const toml::table& t = r_.table(v, s, "rectangle");
        std::optional<glm::dvec3> origin, u, w;
        r_.for_each(t, rs, {"origin", "u", "v"}, [&](const toml::key& key, const toml::node& e) {
            const std::string_view k = key.str();
            if (k == "origin") {
                origin = r_.vec3(e, rs, k);
            } else {
                (k == "u" ? u : w) = r_.direction(e, rs, k);
            }
        });
        for (const auto& [value, name] :
             {std::pair{&origin, "origin"}, std::pair{&u, "u"}, std::pair{&w, "v"}}) {
            if (!*value) {
                r_.fail(v, fmt::format("{} needs {}", s.field("rectangle"), name));
            }
        }
        // |u x v| against |u||v| is the sine of the angle between them.
        if (glm::length(glm::cross(*u, *w)) <= 1e-9 * glm::length(*u) * glm::length(*w)) {
            r_.fail(v, fmt::format("{} is degenerate: u and v are parallel", s.field("rectangle")));
        }
        sf.origin = *origin;
        sf.u = *u;
        sf.v = *w;
    }

    void parse_mesh(const toml::node& v, const Scope& s, Surface& sf) const {
        sf.kind = ShapeKind::mesh;
        const std::string file = r_.name(v, s, "mesh");
        const fs::path given(file);
        sf.mesh_path = given.is_absolute() ? given : case_.dir / given;
        std::error_code ec;
        if (!fs::exists(sf.mesh_path, ec)) {
            r_.fail(v, fmt::format("mesh file '{}' of surface '{}' not found (looked for '{}')",
                                   file, sf.name, sf.mesh_path.string()));
        }
        if (!fs::is_regular_file(sf.mesh_path, ec)) {
            r_.fail(v, fmt::format("mesh file '{}' of surface '{}' is not a regular file", file,
                                   sf.name));
        }
        std::string ext = sf.mesh_path.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".stl") {
            r_.fail(v, fmt::format("mesh file '{}' of surface '{}' is not OBJ, PLY, OFF or STL",
                                   file, sf.name));
        }
    }

    /// A planar, non-degenerate polygon of at least 3 points.
    PolygonInput parse_polygon(const toml::node& v, const Scope& s, const std::string& key) const {
        const toml::array& list = r_.array(v, s, key);
        if (list.size() < 3) {
            r_.fail(v,
                    fmt::format("{} needs at least 3 points, got {}", s.field(key), list.size()));
        }
        PolygonInput out;
        for (std::size_t i = 0; i < list.size(); ++i) {
            out.points.push_back(r_.vec3(*list.get(i), s, fmt::format("{}[{}]", key, i)));
            out.nodes.push_back(list.get(i));
        }
        out.plane = fit_plane(out.points);
        if (!(out.plane.area_m2 > 1e-12 * out.plane.size_m * out.plane.size_m)) {
            r_.fail(v, fmt::format("{} is degenerate: its points enclose no area", s.field(key)));
        }
        check_in_plane(out, out, s, key);
        return out;
    }

    /// Every point of `poly` lies in the plane of `reference` (to kPlanarTolerance of its size).
    void check_in_plane(const PolygonInput& poly, const PolygonInput& reference, const Scope& s,
                        const std::string& key) const {
        const PlaneFit& plane = reference.plane;
        const double tolerance_m = kPlanarTolerance * plane.size_m;
        for (std::size_t i = 0; i < poly.points.size(); ++i) {
            const double off_m = std::abs(glm::dot(poly.points[i] - plane.centroid, plane.normal));
            if (off_m > tolerance_m) {
                const std::string what =
                    &poly == &reference ? "is not planar" : "is not in the plane of the polygon";
                r_.fail(*poly.nodes[i],
                        fmt::format("{} {}: point {} is {:.3g} m off it (allowed {:.3g} m)",
                                    s.field(key), what, format_vec3(poly.points[i]), off_m,
                                    tolerance_m));
            }
        }
    }

    Transform parse_transform(const toml::node& v, const Scope& s) const {
        const Scope ts = s.nested("transform");
        const toml::table& t = r_.table(v, s, "transform");
        Transform out;
        r_.for_each(t, ts, {"scale", "rotate_deg", "translate"},
                    [&](const toml::key& key, const toml::node& e) {
                        const std::string_view k = key.str();
                        if (k == "scale") {
                            out.scale = r_.number(e, ts, k, kPositive);
                        } else if (k == "rotate_deg") {
                            out.rotate_deg = r_.vec3(e, ts, k);
                        } else {
                            out.translate = r_.vec3(e, ts, k);
                        }
                    });
        return out;
    }

    /// One boundary-condition key (temperature_K, heat_flux_W_m2, exitance_lm_m2).
    void parse_condition(const toml::key& key, const toml::node& v, const Scope& s,
                         const std::string& subject, BoundaryCondition& bc,
                         bool& exitance_given) const {
        const std::string_view k = key.str();
        if (k == "exitance_lm_m2") {
            bc.exitance_lm_m2 = r_.number(v, s, k, kNonNegative);
            exitance_given = true;
            return;
        }
        const bool temperature = k == "temperature_K";
        if (temperature ? bc.heat_flux_W_m2.has_value() : bc.temperature_K.has_value()) {
            r_.fail(key, fmt::format("{} gives both temperature_K and heat_flux_W_m2: give one",
                                     subject));
        }
        if (temperature) {
            bc.temperature_K = r_.number(v, s, k, kNonNegative);  // 0 K: a black sink, as deep space
        } else {
            bc.heat_flux_W_m2 = r_.number(v, s, k);
        }
        bc.thermal_loc = r_.loc(key);
    }

    void parse_face_materials(const toml::node& v, const Scope& s, const std::string& surface,
                              int index) {
        const Scope ms = s.nested("materials");
        const toml::table& t = r_.table(v, s, "materials");
        r_.for_each(t, ms, {"floor", "ceiling", "x-", "x+", "y-", "y+"},
                    [&](const toml::key& key, const toml::node& e) {
                        const int face = box_face_index(key.str());
                        std::string name = r_.name(e, ms, key.str());
                        const std::string subject = fmt::format("face '{}/{}'", surface, key.str());
                        deferred_.push_back([this, index, face, name, subject, at = r_.loc(e)] {
                            case_.surfaces[static_cast<std::size_t>(index)].face_material[face] =
                                resolve_material(name, at, subject);
                        });
                    });
    }

    void parse_face_conditions(const toml::node& v, const Scope& s, const std::string& surface,
                               std::array<std::optional<FaceBc>, 6>& faces) const {
        const Scope fs_scope = s.nested("faces");
        const toml::table& t = r_.table(v, s, "faces");
        r_.for_each(t, fs_scope, {"floor", "ceiling", "x-", "x+", "y-", "y+"},
                    [&](const toml::key& key, const toml::node& e) {
                        const Scope face_scope = fs_scope.nested(key.str());
                        const std::string subject = fmt::format("face '{}/{}'", surface, key.str());
                        const toml::table& ft = r_.table(e, fs_scope, key.str());
                        FaceBc face;
                        face.bc.loc = r_.loc(ft);
                        r_.for_each(ft, face_scope,
                                    {"temperature_K", "heat_flux_W_m2", "exitance_lm_m2"},
                                    [&](const toml::key& k, const toml::node& value) {
                                        parse_condition(k, value, face_scope, subject, face.bc,
                                                        face.exitance_given);
                                    });
                        faces[static_cast<std::size_t>(box_face_index(key.str()))] = face;
                    });
    }

    /// A face's conditions replace the surface's: a face temperature or flux replaces both of
    /// the surface's thermal conditions, a face exitance its exitance.
    static BoundaryCondition merge_conditions(const BoundaryCondition& surface,
                                              const FaceBc& face) {
        BoundaryCondition out = surface;
        if (face.bc.temperature_K || face.bc.heat_flux_W_m2) {
            out.temperature_K = face.bc.temperature_K;
            out.heat_flux_W_m2 = face.bc.heat_flux_W_m2;
            out.thermal_loc = face.bc.thermal_loc;
        }
        if (face.exitance_given) {
            out.exitance_lm_m2 = face.bc.exitance_lm_m2;
        }
        out.loc = face.bc.loc;
        return out;
    }

    // -- [[luminaire]] ------------------------------------------------------------------------

    void parse_luminaire(const toml::table& t) {
        Luminaire l;
        l.loc = r_.loc(t);
        l.name = entity_name(t, "luminaire", case_.luminaires);
        const Scope s = entity_scope("luminaire", l.name);
        bool position_given = false;
        bool flux_given = false;
        bool photometry_given = false;
        r_.for_each(t, s,
                    {"name", "position", "flux_lm", "photometry", "aim", "rotation_deg",
                     "multiplier", "maintenance_factor", "array"},
                    [&](const toml::key& key, const toml::node& v) {
                        const std::string_view k = key.str();
                        if (k == "name") {
                            return;  // read by entity_name
                        }
                        if (k == "position") {
                            l.position = r_.vec3(v, s, k);
                            position_given = true;
                        } else if (k == "flux_lm") {
                            l.flux_lm = r_.number(v, s, k, kPositive);
                            if (photometry_given) {
                                r_.fail(key, both_message(l.name));
                            }
                            flux_given = true;
                        } else if (k == "photometry") {
                            const fs::path file(r_.name(v, s, k));
                            if (flux_given) {
                                r_.fail(key, both_message(l.name));
                            }
                            l.photometry_path = file.is_absolute() ? file : case_.dir / file;
                            l.photometry = load_photometry_file(l.photometry_path, r_.loc(v));
                            photometry_given = true;
                        } else if (k == "aim") {
                            l.aim = unit(r_.direction(v, s, k));
                        } else if (k == "rotation_deg") {
                            l.rotation_deg = r_.number(v, s, k);
                        } else if (k == "multiplier") {
                            l.multiplier = r_.number(v, s, k, kPositive);
                        } else if (k == "maintenance_factor") {
                            l.maintenance_factor = r_.number(v, s, k, kUnitFraction);
                        } else {
                            l.array = parse_array(v, s);
                        }
                    });
        if (!position_given) {
            r_.fail(t, fmt::format("luminaire '{}' needs a position", l.name));
        }
        if (!flux_given && !photometry_given) {
            r_.fail(t, fmt::format("luminaire '{}' needs flux_lm or photometry", l.name));
        }
        case_.luminaires.push_back(std::move(l));
    }

    static std::string both_message(const std::string& name) {
        return fmt::format("luminaire '{}' gives both flux_lm and photometry: give one (the "
                           "file states the flux)",
                           name);
    }

    /// Reads a photometry file once per case (luminaires may share one), and warns when its
    /// table does not integrate to the flux the file states.
    std::shared_ptr<const Photometry> load_photometry_file(const fs::path& path,
                                                           const SourceLoc& at) {
        const std::string key = path.lexically_normal().string();
        if (const auto it = photometry_cache_.find(key); it != photometry_cache_.end()) {
            return it->second;
        }
        std::error_code ec;
        if (!fs::exists(path, ec)) {
            throw InputError(at, fmt::format("cannot read photometry file '{}': no such file",
                                             path.string()));
        }
        auto p = std::make_shared<const Photometry>(load_photometry(path));
        // The 1 % bar: a table sampled at 5 degrees integrates within 0.1 % of the smooth
        // distribution it was written from, so more means the file contradicts itself.
        constexpr double kFluxTolerance = 0.01;
        if (p->stated_flux_lm) {
            const double rel = std::abs(p->flux_lm - *p->stated_flux_lm) / *p->stated_flux_lm;
            if (rel > kFluxTolerance) {
                case_.warnings.push_back(fmt::format(
                    "{}: the intensity table integrates to {:.1f} lm, but the file states "
                    "{:.1f} lm ({:+.1f} %); the table's flux is used",
                    path.string(), p->flux_lm, *p->stated_flux_lm, 100.0 * (p->flux_lm /
                                                                             *p->stated_flux_lm -
                                                                             1.0)));
            }
        } else if (p->lamp_flux_lm && p->flux_lm > (1.0 + kFluxTolerance) * *p->lamp_flux_lm) {
            // IES states only its lamps' flux: a luminaire cannot emit more than its lamps.
            case_.warnings.push_back(fmt::format(
                "{}: the intensity table integrates to {:.1f} lm, more than the {:.1f} lm of its "
                "lamps (light output ratio {:.1f} %); the table's flux is used",
                path.string(), p->flux_lm, *p->lamp_flux_lm,
                100.0 * p->flux_lm / *p->lamp_flux_lm));
        }
        photometry_cache_.emplace(key, p);
        return p;
    }

    LuminaireArray parse_array(const toml::node& v, const Scope& s) const {
        const Scope as = s.nested("array");
        const toml::table& t = r_.table(v, s, "array");
        LuminaireArray out;
        bool count_given = false;
        r_.for_each(
            t, as, {"count", "step_u", "step_v"}, [&](const toml::key& key, const toml::node& e) {
                const std::string_view k = key.str();
                if (k == "count") {
                    const toml::array& count = r_.array(e, as, k);
                    if (count.size() != 2) {
                        r_.fail(e, fmt::format("{} must be [nu, nv], got {} elements", as.field(k),
                                               count.size()));
                    }
                    out.count_u =
                        static_cast<int>(r_.integer(*count.get(0), as, "count[0]", 1, kMaxInt));
                    out.count_v =
                        static_cast<int>(r_.integer(*count.get(1), as, "count[1]", 1, kMaxInt));
                    const std::int64_t copies =
                        std::int64_t{out.count_u} * std::int64_t{out.count_v};
                    if (copies > kMaxLuminaireCopies) {
                        r_.fail(e, fmt::format("{} makes {} copies; at most {}", as.field(k),
                                               copies, kMaxLuminaireCopies));
                    }
                    count_given = true;
                } else {
                    (k == "step_u" ? out.step_u : out.step_v) = r_.vec3(e, as, k);
                }
            });
        if (!count_given) {
            r_.fail(v, fmt::format("{} needs count", s.field("array")));
        }
        const auto zero = [](const glm::dvec3& d) { return !(glm::dot(d, d) > 0.0); };
        if (out.count_u > 1 && zero(out.step_u)) {
            r_.fail(v, fmt::format("{} must be non-zero when count[0] > 1", as.field("step_u")));
        }
        if (out.count_v > 1 && zero(out.step_v)) {
            r_.fail(v, fmt::format("{} must be non-zero when count[1] > 1", as.field("step_v")));
        }
        return out;
    }

    // -- [[grid]], [[sensor]], [[view]] -------------------------------------------------------

    void parse_grid(const toml::table& t) {
        Grid g;
        g.loc = r_.loc(t);
        g.name = entity_name(t, "grid", case_.grids);
        const Scope s = entity_scope("grid", g.name);
        const toml::node* over_node = nullptr;
        r_.for_each(t, s, {"name", "over", "height_m", "border_m", "spacing_m", "normal"},
                    [&](const toml::key& key, const toml::node& v) {
                        const std::string_view k = key.str();
                        if (k == "over") {
                            g.over = r_.name(v, s, k);
                            over_node = &v;
                        } else if (k == "height_m") {
                            g.height_m = r_.number(v, s, k, kNonNegative);
                        } else if (k == "border_m") {
                            g.border_m = r_.number(v, s, k, kNonNegative);
                        } else if (k == "spacing_m") {
                            g.spacing_m = r_.number(v, s, k, kPositive);
                        } else if (k == "normal") {
                            g.normal = unit(r_.direction(v, s, k));
                        }
                    });
        if (over_node == nullptr) {
            r_.fail(t, fmt::format("grid '{}' needs over: the face it lies on, e.g. "
                                   "'room/floor'",
                                   g.name));
        }
        deferred_.push_back([this, over = g.over, at = r_.loc(*over_node),
                             subject = fmt::format("grid '{}' is over", g.name)] {
            check_surface_ref(over, at, subject, true);
        });
        case_.grids.push_back(std::move(g));
    }

    void parse_sensor(const toml::table& t) {
        Sensor sn;
        sn.loc = r_.loc(t);
        sn.name = entity_name(t, "sensor", case_.sensors);
        const Scope s = entity_scope("sensor", sn.name);
        bool position_given = false;
        r_.for_each(t, s, {"name", "position", "normal", "measured_lux"},
                    [&](const toml::key& key, const toml::node& v) {
                        const std::string_view k = key.str();
                        if (k == "position") {
                            sn.position = r_.vec3(v, s, k);
                            position_given = true;
                        } else if (k == "normal") {
                            sn.normal = unit(r_.direction(v, s, k));
                        } else if (k == "measured_lux") {
                            sn.measured_lux = r_.number(v, s, k, kNonNegative);
                        }
                    });
        if (!position_given) {
            r_.fail(t, fmt::format("sensor '{}' needs a position", sn.name));
        }
        case_.sensors.push_back(std::move(sn));
    }

    void parse_view(const toml::table& t) {
        View view;
        view.loc = r_.loc(t);
        view.name = entity_name(t, "view", case_.views);
        const Scope s = entity_scope("view", view.name);
        const toml::node* eye_node = nullptr;
        const toml::node* target_node = nullptr;
        const toml::node* up_node = nullptr;
        r_.for_each(
            t, s, {"name", "eye", "target", "up", "fov_deg", "size"},
            [&](const toml::key& key, const toml::node& v) {
                const std::string_view k = key.str();
                if (k == "eye") {
                    view.eye = r_.vec3(v, s, k);
                    eye_node = &v;
                } else if (k == "target") {
                    view.target = r_.vec3(v, s, k);
                    target_node = &v;
                } else if (k == "up") {
                    view.up = r_.direction(v, s, k);
                    up_node = &v;
                } else if (k == "fov_deg") {
                    view.fov_deg = r_.number(v, s, k, kFieldOfView);
                } else if (k == "size") {
                    const toml::array& size = r_.array(v, s, k);
                    if (size.size() != 2) {
                        r_.fail(v, fmt::format("{} must be [width, height], got {} elements",
                                               s.field(k), size.size()));
                    }
                    view.width =
                        static_cast<int>(r_.integer(*size.get(0), s, "size[0]", 1, kMaxImageSide));
                    view.height =
                        static_cast<int>(r_.integer(*size.get(1), s, "size[1]", 1, kMaxImageSide));
                }
            });
        if (eye_node == nullptr || target_node == nullptr) {
            r_.fail(t, fmt::format("view '{}' needs {}", view.name,
                                   eye_node == nullptr ? "an eye" : "a target"));
        }
        const glm::dvec3 forward = view.target - view.eye;
        if (!(glm::dot(forward, forward) > 0.0)) {
            r_.fail(*target_node,
                    fmt::format("target of view '{}' must differ from its eye", view.name));
        }
        const double sine = glm::length(glm::cross(forward, view.up)) /
                            (glm::length(forward) * glm::length(view.up));
        if (sine <= 1e-9) {
            r_.fail(up_node != nullptr ? *up_node : static_cast<const toml::node&>(t),
                    fmt::format("up of view '{}' must not be parallel to the view direction",
                                view.name));
        }
        case_.views.push_back(std::move(view));
    }

    // -- [[expect]] ---------------------------------------------------------------------------

    void parse_expect(const toml::table& t) {
        const Scope s{"in [[expect]]", "", " of [[expect]]"};
        Expect e;
        e.loc = r_.loc(t);
        const toml::key* target_key = nullptr;
        const toml::node* target_node = nullptr;
        const toml::key* quantity_key = nullptr;
        r_.for_each(
            t, s,
            {"sensor", "grid", "surface", "energy_balance", "lux", "avg_lux", "min_lux", "max_lux",
             "u0", "net_heat_W", "net_heat_W_m2", "temperature_K", "rel_tol", "abs_tol"},
            [&](const toml::key& key, const toml::node& v) {
                const std::string_view k = key.str();
                if (k == "sensor" || k == "grid" || k == "surface" || k == "energy_balance") {
                    if (target_key != nullptr) {
                        r_.fail(key, fmt::format("[[expect]] has both {} and {}: give exactly "
                                                 "one of sensor, grid, surface or "
                                                 "energy_balance",
                                                 target_key->str(), k));
                    }
                    target_key = &key;
                    target_node = &v;
                    if (k == "energy_balance") {
                        e.target = Expect::Target::energy_balance;
                        if (!r_.boolean(v, s, k)) {
                            r_.fail(v,
                                    "energy_balance = false checks nothing: set it to true "
                                    "or remove the entry");
                        }
                    } else {
                        e.target = k == "sensor" ? Expect::Target::sensor
                                   : k == "grid" ? Expect::Target::grid
                                                 : Expect::Target::surface;
                        e.name = r_.name(v, s, k);
                    }
                } else if (k == "rel_tol") {
                    e.rel_tol = r_.number(v, s, k, kNonNegative);
                } else if (k == "abs_tol") {
                    e.abs_tol = r_.number(v, s, k, kNonNegative);
                } else {
                    if (quantity_key != nullptr) {
                        r_.fail(key, fmt::format("[[expect]] has two quantities, {} and {}: give "
                                                 "one per entry",
                                                 quantity_key->str(), k));
                    }
                    quantity_key = &key;
                    e.quantity = std::string(k);
                    e.value = r_.number(v, s, k);
                }
            });
        if (target_key == nullptr) {
            r_.fail(t, "[[expect]] needs one of sensor, grid, surface or energy_balance");
        }
        if (e.target == Expect::Target::energy_balance) {
            if (quantity_key != nullptr) {
                r_.fail(*quantity_key,
                        "[[expect]] with energy_balance takes no quantity: rel_tol "
                        "is the allowed balance error");
            }
            e.quantity = "balance";
            e.value = 0.0;
            case_.expects.push_back(std::move(e));
            return;
        }
        check_quantity(e, *target_key, quantity_key, t);
        const std::string target(target_key->str());
        deferred_.push_back(
            [this, e, target, at = r_.loc(*target_node)] { resolve_expect_target(e, target, at); });
        case_.expects.push_back(std::move(e));
    }

    void check_quantity(const Expect& e, const toml::key& target_key, const toml::key* quantity_key,
                        const toml::table& t) const {
        std::vector<std::string_view> allowed;
        std::string listed;
        switch (e.target) {
            case Expect::Target::sensor:
                allowed = {"lux"};
                listed = "lux";
                break;
            case Expect::Target::grid:
                allowed = {"avg_lux", "min_lux", "max_lux", "u0"};
                listed = "one of avg_lux, min_lux, max_lux or u0";
                break;
            case Expect::Target::surface:
                allowed = {"net_heat_W", "net_heat_W_m2", "avg_lux", "temperature_K"};
                listed = "one of net_heat_W, net_heat_W_m2, avg_lux or temperature_K";
                break;
            case Expect::Target::energy_balance:
                return;
        }
        const std::string subject = fmt::format("[[expect]] for {} '{}'", target_key.str(), e.name);
        if (quantity_key == nullptr) {
            r_.fail(t, fmt::format("{} needs a quantity: {}", subject, listed));
        }
        if (std::find(allowed.begin(), allowed.end(), quantity_key->str()) == allowed.end()) {
            r_.fail(*quantity_key, fmt::format("{} cannot check {}: give {}", subject,
                                               quantity_key->str(), listed));
        }
    }

    void resolve_expect_target(const Expect& e, const std::string& target,
                               const SourceLoc& at) const {
        const auto check = [&](const std::vector<std::string>& names) {
            if (std::find(names.begin(), names.end(), e.name) == names.end()) {
                r_.fail(at, fmt::format("[[expect]] refers to unknown {} '{}'{}", target, e.name,
                                        did_you_mean(e.name, names)));
            }
        };
        switch (e.target) {
            case Expect::Target::sensor:
                check(names_of(case_.sensors));
                break;
            case Expect::Target::grid:
                check(names_of(case_.grids));
                break;
            case Expect::Target::surface:
                check_surface_ref(e.name, at, "[[expect]] refers to", false);
                break;
            case Expect::Target::energy_balance:
                break;
        }
    }

    Reader r_;
    Case case_;
    std::map<std::string, std::shared_ptr<const Photometry>> photometry_cache_;
    /// Reference checks, run in file order once every entry is known.
    std::vector<std::function<void()>> deferred_;
};

}  // namespace

Case load_case(const std::filesystem::path& path, const std::vector<Override>& overrides) {
    const std::string file = path.string();
    const std::string text = read_case_file(path);
    toml::table root;
    try {
        root = toml::parse(text, std::string_view{file});
    } catch (const toml::parse_error& e) {
        throw InputError(SourceLoc{file, static_cast<int>(e.source().begin.line),
                                   static_cast<int>(e.source().begin.column)},
                         std::string(e.description()));
    }
    for (const Override& o : overrides) {
        apply_override(root, o);
    }
    return CaseParser(path).parse(root);
}

}  // namespace exitance::scene
