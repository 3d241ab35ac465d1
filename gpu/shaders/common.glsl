// Shared GLSL: the twins of solver/include/exitance/solver/form_factor.h (tested against the
// C++ float instantiation in tests/gpu) and the stereographic projection of docs/design.md §4.2.

const float PI = 3.14159265358979;

// Stereographic projection of the unit direction d, in the frame (t, b, n), onto the unit disc:
// the hemisphere d.n >= 0 maps inside it.
vec2 stereographic(vec3 d, vec3 t, vec3 b, vec3 n) {
    return vec2(dot(d, t), dot(d, b)) / max(1.0 + dot(d, n), 1e-6);
}

// One edge's term of Lambert's contour integral: gamma (n . g) with g the unit normal of the
// plane through the receiver and the edge.
float contour_term(vec3 a, vec3 b, vec3 n) {
    vec3 g = cross(a, b);
    float len = length(g);
    return len > 0.0 ? atan(len, dot(a, b)) * dot(n, g) / len : 0.0;
}

// Exact form factor from a differential area at r (unit normal n) to the triangle p0 p1 p2
// (counter-clockwise seen from its front), clipped to the receiver's hemisphere first. Written
// without arrays: each edge keeps its part above the horizon, and the horizon closes the
// polygon from where it leaves to where it comes back (the same edges Sutherland-Hodgman
// gives the C++ twin; dynamic indexing spills to memory on llvmpipe).
float form_factor_exact(vec3 r, vec3 n, vec3 p0, vec3 p1, vec3 p2) {
    vec3 a0 = p0 - r, a1 = p1 - r, a2 = p2 - r;
    float d0 = dot(a0, n), d1 = dot(a1, n), d2 = dot(a2, n);
    float sum = 0.0;
    vec3 leave = vec3(0.0), enter = vec3(0.0);
    bool crossed = false;
    for (int k = 0; k < 3; ++k) {
        vec3 a = k == 0 ? a0 : (k == 1 ? a1 : a2);
        vec3 b = k == 0 ? a1 : (k == 1 ? a2 : a0);
        float da = k == 0 ? d0 : (k == 1 ? d1 : d2);
        float db = k == 0 ? d1 : (k == 1 ? d2 : d0);
        bool ina = da >= 0.0, inb = db >= 0.0;
        vec3 x = a + (b - a) * (da / (ina != inb ? da - db : 1.0));
        sum += (ina || inb) ? contour_term(ina ? a : x, inb ? b : x, n) : 0.0;
        leave = ina && !inb ? x : leave;
        enter = !ina && inb ? x : enter;
        crossed = crossed || (ina != inb);
    }
    sum += crossed ? contour_term(leave, enter, n) : 0.0;
    return max(-sum / (2.0 * PI), 0.0);
}

// form_factor_exact where the whole triangle lies in front of the receiver's plane: nothing to
// clip, the same sum in the same order. The receiving pass takes it for the regions the host
// found so (the receiver's plane is its region's, so one test on the host holds for all its
// texels); on llvmpipe, where both sides of an if run, it saves the clipping and the horizon's
// term at every sample.
float form_factor_exact_front(vec3 r, vec3 n, vec3 p0, vec3 p1, vec3 p2) {
    vec3 a0 = p0 - r, a1 = p1 - r, a2 = p2 - r;
    float sum = contour_term(a0, a1, n) + contour_term(a1, a2, n) + contour_term(a2, a0, n);
    return max(-sum / (2.0 * PI), 0.0);
}

// Disc approximation (Wallace et al. 1989).
float form_factor_disc(vec3 r, vec3 n, vec3 c, vec3 ns, float area) {
    vec3 d = c - r;
    float r2 = dot(d, d);
    float inv = inversesqrt(r2);
    float cos_r = max(0.0, dot(n, d) * inv);
    float cos_s = max(0.0, -dot(ns, d) * inv);
    return area * cos_r * cos_s / (PI * r2 + area);
}

// The near/far rule of every backend: exact within near_factor * sqrt(area) of the centroid.
bool near_shooter(vec3 r, vec3 c, float area, float near_factor) {
    vec3 d = c - r;
    return dot(d, d) < near_factor * near_factor * area;
}

float form_factor(vec3 r, vec3 n, vec3 p0, vec3 p1, vec3 p2, vec3 c, vec3 ns, float area,
                  float near_factor) {
    return near_shooter(r, c, area, near_factor) ? form_factor_exact(r, n, p0, p1, p2)
                                                 : form_factor_disc(r, n, c, ns, area);
}

// The same rule for a shooter wholly in front of the receiver's plane.
float form_factor_front(vec3 r, vec3 n, vec3 p0, vec3 p1, vec3 p2, vec3 c, vec3 ns, float area,
                        float near_factor) {
    return near_shooter(r, c, area, near_factor) ? form_factor_exact_front(r, n, p0, p1, p2)
                                                 : form_factor_disc(r, n, c, ns, area);
}

// Solid angle of triangle (a, b, c) seen from o (Van Oosterom & Strackee 1983).
float solid_angle_triangle(vec3 o, vec3 a, vec3 b, vec3 c) {
    vec3 x = a - o, y = b - o, z = c - o;
    float lx = length(x), ly = length(y), lz = length(z);
    float num = abs(dot(x, cross(y, z)));
    float den = lx * ly * lz + dot(x, y) * lz + dot(x, z) * ly + dot(y, z) * lx;
    return 2.0 * atan(num, den);
}

float solid_angle_parallelogram(vec3 o, vec3 corner, vec3 du, vec3 dv) {
    return solid_angle_triangle(o, corner, corner + du, corner + du + dv) +
           solid_angle_triangle(o, corner, corner + du + dv, corner + dv);
}

#ifdef TABLES
// The per-texel and per-chart tables of the receiving passes, read through buffer textures:
// texelFetch gathers a vector of lanes at once, where an SSBO read at a per-lane index is a
// scalar loop on llvmpipe (measured on the office at 1 M texels: docs/PERFORMANCE.md).
// One fetch per texel and four per chart (each fetch is a gather of every lane, so the
// records are packed: gl_backend_impl.h's GpuTexel and GpuChart).
struct Texel {
    vec2 uv;      // centroid in chart cell units; its cell is floor(uv) (the host sees to it)
    float area;
    uint chart;
    bool full;    // a whole cell (integrate with 2 x 2 Gauss), else clipped (centroid)
};
struct Chart {
    vec3 origin;
    float radius;     // of the chart's region: is it big enough to cover an item-buffer pixel
    vec3 du;
    uvec2 corner;     // the chart's atlas corner
    vec3 dv;
    uint region;      // its row and column in the exchange table
    uint drawn;       // the region id drawn in the item buffer (a back side's is its front's)
    vec3 normal;
    float rho;
};
layout(binding = 6) uniform usamplerBuffer u_texels;    // one texel per Texel
layout(binding = 7) uniform usamplerBuffer u_charts;    // four texels per Chart
layout(binding = 8) uniform usamplerBuffer u_seen;      // 1 per region the projection drew
layout(binding = 9) uniform usamplerBuffer u_exchange;  // region-pair bits
layout(binding = 11) uniform samplerBuffer u_planes;    // per region: unit normal, n . origin

Texel load_texel(uint k) {
    uvec4 a = texelFetch(u_texels, int(k));
    return Texel(uintBitsToFloat(a.xy), uintBitsToFloat(a.z), a.w & 0x7FFFFFFFu, (a.w >> 31u) != 0u);
}

Chart load_chart(uint c) {
    uvec4 a = texelFetch(u_charts, int(4u * c)), b = texelFetch(u_charts, int(4u * c + 1u)),
          d = texelFetch(u_charts, int(4u * c + 2u)), e = texelFetch(u_charts, int(4u * c + 3u));
    uint region = d.w & 0x7FFFFFFFu;
    return Chart(uintBitsToFloat(a.xyz), uintBitsToFloat(a.w), uintBitsToFloat(b.xyz),
                 uvec2(b.w & 0xFFFFu, b.w >> 16u), uintBitsToFloat(d.xyz), region, region - (d.w >> 31u),
                 uintBitsToFloat(e.xyz), uintBitsToFloat(e.w));
}

// A texel's atlas texel: its chart's corner plus its cell.
ivec2 atlas_texel(Texel tx, Chart ch) {
    return ivec2(ch.corner) + ivec2(floor(tx.uv));
}

// Bit b of a bit table.
bool table_bit(usamplerBuffer bits, uint b) {
    return ((texelFetch(bits, int(b >> 5u)).x >> (b & 31u)) & 1u) != 0u;
}
#endif
