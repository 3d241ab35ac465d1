#pragma once
/// The unit icosphere of 20 * 4^level triangles: an icosahedron whose faces are split in four
/// `level` times, each new vertex pushed onto the sphere; counter-clockwise seen from outside.
/// The finely tessellated object of the curved-group tests and of bench/ (BM_Meshing).

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace exitance::testing {

struct Icosphere {
    std::vector<std::array<double, 3>> vertices;
    std::vector<std::array<int, 3>> faces;
};

inline Icosphere icosphere(int level) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    Icosphere s;
    s.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                  {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    s.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
               {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    const auto unit = [](std::array<double, 3> p) {
        const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        return std::array<double, 3>{p[0] / n, p[1] / n, p[2] / n};
    };
    for (auto& p : s.vertices) p = unit(p);
    auto& v = s.vertices;
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<int, int>, int> mid;
        const auto middle = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            const auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
            v.push_back(unit(
                {(v[ua][0] + v[ub][0]) / 2, (v[ua][1] + v[ub][1]) / 2, (v[ua][2] + v[ub][2]) / 2}));
            return mid[key] = static_cast<int>(v.size()) - 1;
        };
        std::vector<std::array<int, 3>> next;
        for (const auto& [a, b, c] : s.faces) {
            const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
        }
        s.faces.swap(next);
    }
    return s;
}

/// The icosphere as OBJ text.
inline std::string icosphere_obj(int level) {
    const Icosphere sphere = icosphere(level);
    std::string out;
    for (const auto& p : sphere.vertices) out += fmt::format("v {} {} {}\n", p[0], p[1], p[2]);
    for (const auto& f : sphere.faces) {
        out += fmt::format("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    return out;
}

/// The case of the curved-group tests and benchmarks: a 4 x 4 x 3 m room of reflectance 0.5,
/// with the sphere of OBJ file `sphere` (empty: none) scaled to radius 0.5 m at (2, 2, 1),
/// and with a 10 000 lm lamp at (2, 2, 2.8) where `lamp`; `ball_keys` go into the sphere's
/// surface.
inline std::string sphere_room_case(const std::string& sphere, bool lamp,
                                    const std::string& ball_keys = "") {
    std::string s = R"(name = "sphere-room"
[[material]]
name = "m"
reflectance = 0.5
[[surface]]
name = "room"
box = { min = [0, 0, 0], max = [4, 4, 3] }
material = "m"
)";
    if (!sphere.empty()) {
        s += "[[surface]]\nname = \"ball\"\nmesh = \"" + sphere +
             "\"\ntransform = { scale = 0.5, translate = [2, 2, 1] }\nmaterial = \"m\"\n" +
             ball_keys;
    }
    if (lamp) s += "[[luminaire]]\nname = \"lamp\"\nposition = [2, 2, 2.8]\nflux_lm = 10000\n";
    return s;
}

}  // namespace exitance::testing
