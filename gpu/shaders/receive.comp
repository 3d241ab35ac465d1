// The receiving pass: one invocation per texel, each the only writer of its element:
// visibility from the item buffer, the form factor (the same kernels and near/far rule as the
// CPU reference), accumulation into the irradiance and unshot textures. No atomics, so
// results are deterministic. Grid points and sensors are not here: the host casts rays for
// them (solver::VirtualShots).
//
// POINT_SHOT is defined for the program a point source shoots with, undefined for patch
// shots: each kind compiles only its own branch (on llvmpipe both sides of every if run,
// masked, so a uniform if would cost the other kind's work on every texel). SHOOTER_IN_FRONT
// makes the patch shot's program for the runs of texels whose regions have the whole shooter
// in front of their plane (no clipping: form_factor_front). GLAZING_SHOT makes the patch
// shot an opening's: its exitance toward each receiver is pi times the luminance `table`
// gives that way (the sky through the glazing, solver/sky.h), not the uniform u_dB.
layout(local_size_x = 64) in;

#ifdef POINT_SHOT
const bool kPoint = true;
#else
const bool kPoint = false;
#endif

layout(std430, binding = 2) writeonly buffer Flux { float flux[]; };
layout(std430, binding = 9) readonly buffer Table { float table[]; };  // nC, nG, C, gamma, cd
#ifdef GIVEN_SHOT
// A given shot (the sun, traced on the host): each texel's irradiance.
layout(std430, binding = 10) readonly buffer GivenTexel { float given_texel[]; };
#endif
layout(binding = 0, rg32f) uniform image2D u_atlas;  // irradiance H, unshot exitance
layout(binding = 2) uniform usampler2D u_item0;
layout(binding = 3) uniform sampler2D u_depth0;
layout(binding = 4) uniform usampler2D u_item1;
layout(binding = 5) uniform sampler2D u_depth1;

uniform uint u_count;
uniform int u_shadows;      // 0: nothing occludes
uniform vec3 u_eye;         // the projection centre
uniform vec3 u_t;
uniform vec3 u_b;
uniform vec3 u_n;           // shooter normal (map 0); map 1 looks along -u_n (points only)
uniform vec3 u_p0;
uniform vec3 u_p1;
uniform vec3 u_p2;
uniform vec3 u_centroid;
uniform float u_area;       // the shooting triangle's own area
uniform float u_dB;         // unshot exitance leaving the shooter
uniform float u_intensity;  // isotropic point source, cd
uniform int u_photometric;  // 1: the point source's intensity comes from `table`
uniform vec3 u_nadir;       // its photometric frame: gamma = 0 along u_nadir, C0, C90
uniform vec3 u_c0;
uniform vec3 u_c90;
uniform float u_scale;      // factor on every candela value
uniform float u_near_factor;
uniform float u_inv_diameter;
uniform int u_res;
uniform uint u_shooter_first;  // the shooter's texels (their unshot is cleared)
uniform uint u_shooter_count;
uniform float u_residual;   // the shooter's unshot exitance after the shot: -overshoot / area
uniform uint u_exchange_row;  // the shooter region's first word in `exchange`
uniform int u_exchange_on;    // 0: the table was not built, every pair is tested

const vec2 kGauss = vec2(0.21132486540518713, 0.78867513459481287);

// Index i of the table interval [x_i, x_(i+1)] holding x, among count increasing values.
uint interval(uint first, uint count, float x) {
    uint lo = 0u, hi = max(count, 2u) - 1u;
    while (hi - lo > 1u) {
        uint mid = lo + (hi - lo) / 2u;
        if (table[first + mid] <= x) lo = mid; else hi = mid;
    }
    return lo;
}

// Intensity (cd) toward the unit world direction: the twin of scene::intensity_cd (type C
// table, bilinear in C and gamma, 0 outside the table's gamma range).
float intensity_toward(vec3 dir) {
    if (u_photometric == 0) return u_intensity;
    float z = dot(dir, u_nadir), x = dot(dir, u_c0), y = dot(dir, u_c90);
    float gamma = degrees(atan(length(vec2(x, y)), z));
    float c = degrees(atan(y, x));
    c = c < 0.0 ? c + 360.0 : c;
    uint nc = uint(table[0]), ng = uint(table[1]);
    uint cs = 2u, gs = 2u + nc, cd = 2u + nc + ng;
    if (!(gamma >= table[gs]) || !(gamma <= table[gs + ng - 1u])) return 0.0;
    uint ic = interval(cs, nc, c), ig = interval(gs, ng, gamma);
    float t = clamp((c - table[cs + ic]) / (table[cs + ic + 1u] - table[cs + ic]), 0.0, 1.0);
    float u = clamp((gamma - table[gs + ig]) / (table[gs + ig + 1u] - table[gs + ig]), 0.0, 1.0);
    uint a = cd + ic * ng + ig, b = cd + (ic + 1u) * ng + ig;
    return u_scale * mix(mix(table[a], table[a + 1u], u), mix(table[b], table[b + 1u], u), t);
}

// 1 when the texel at pos (normal n, in region `region`) sees the eye.
float visibility(vec3 pos, vec3 n, int region, float radius) {
    vec3 d = pos - u_eye;
    float dist = length(d);
    vec3 dn = d / dist;
    bool lower = kPoint && dot(dn, u_n) < 0.0;
    vec3 nn = lower ? -u_n : u_n;
    vec3 bb = lower ? -u_b : u_b;
    vec2 xy = stereographic(dn, u_t, bb, nn);
    ivec2 px = clamp(ivec2((xy * 0.5 + 0.5) * float(u_res)), ivec2(0), ivec2(u_res - 1));
    // lower is a constant false in patch shots: the compiler drops map 1's fetches.
    uint id = lower ? texelFetch(u_item1, px, 0).x : texelFetch(u_item0, px, 0).x;
    float stored = lower ? texelFetch(u_depth1, px, 0).x : texelFetch(u_depth0, px, 0).x;
    // Slope-scaled bias: a pixel subtends 4 / (res (1 + |xy|^2)) rad; at grazing incidence the
    // surface's own depth varies across it by that times dist / cos.
    float pixel = 4.0 / (float(u_res) * (1.0 + dot(xy, xy)));
    float cos_r = abs(dot(dn, n));
    float bias = (2.0 * pixel * dist / max(cos_r, 0.05) + 1e-4) * u_inv_diameter;
    bool own = id == uint(region) + 1u;
    // The depth bias allows for the element's own slope across a pixel, so it also lets
    // through an element a few cm behind another surface (the floor behind a cabinet's side).
    // Such an element is hidden: it lies behind the plane of the surface the pixel shows, seen
    // from the eye, and that surface's point in the pixel lies in front of the element's own
    // plane (so it can stand between them; beside a convex edge it lies behind, and depth
    // decides as before).
    vec4 pl = id != 0u && !own ? texelFetch(u_planes, int(id - 1u)) : vec4(0.0);
    float eye_side = dot(pl.xyz, u_eye) - pl.w, element_side = dot(pl.xyz, pos) - pl.w;
    vec3 shown = u_eye + dn * (stored / u_inv_diameter);
    bool occluded = eye_side * element_side < 0.0 && abs(element_side) * u_inv_diameter > 1e-5 &&
                    dot(shown - pos, n) * u_inv_diameter > 1e-5;
    bool by_depth = !occluded && dist * u_inv_diameter <= stored + bias;
    // A region the projection drew no pixel of is hidden, unless it is too small to be sure of
    // a pixel (under two pixels across from here): then depth alone decides.
    bool tiny = radius < 2.0 * pixel * dist;
    bool marked = tiny || texelFetch(u_seen, region).x != 0u;
    return (u_shadows == 0 || (marked && (own || by_depth))) ? 1.0 : 0.0;
}

uint element_index() {
    return (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 64u + gl_LocalInvocationID.x;
}

#ifdef GLAZING_SHOT
float opening_sum;  // opening_irradiance's running sum
vec3 opening_r;
vec3 opening_n;

// solver::opening_luminance's twin: the luminance triangle (a, b, c) of the opening sends a
// plane's receiver at r (normal n), weighted over it as its points weigh in the form factor.
float opening_luminance(vec3 r, vec3 n, vec3 a, vec3 b, vec3 c) {
    const vec2 kA = vec2(0.445948490915965, 0.223381589678011);
    const vec2 kB = vec2(0.091576213509771, 0.109951743655322);
    vec2 bary[6] = vec2[6](vec2(kA.x, kA.x), vec2(1.0 - 2.0 * kA.x, kA.x), vec2(kA.x, 1.0 - 2.0 * kA.x),
                           vec2(kB.x, kB.x), vec2(1.0 - 2.0 * kB.x, kB.x), vec2(kB.x, 1.0 - 2.0 * kB.x));
    float weighted = 0.0, weight = 0.0;
    for (int q = 0; q < 6; ++q) {
        vec3 e = a + bary[q].x * (b - a) + bary[q].y * (c - a) - r;
        float d2 = dot(e, e);
        vec3 d = e * inversesqrt(d2);
        float k = (q < 3 ? kA.y : kB.y) * max(0.0, dot(n, d)) * max(0.0, -dot(u_n, d)) / d2;
        weighted += k * intensity_toward(-d);
        weight += k;
    }
    return weight > 0.0 ? weighted / weight : intensity_toward(normalize(r - (a + b + c) / 3.0));
}

// One piece of an opening: its exact form factor times its weighted luminance.
void opening_piece(vec3 a, vec3 b, vec3 c) {
    opening_sum += opening_luminance(opening_r, opening_n, a, b, c) *
                   form_factor_exact(opening_r, opening_n, a, b, c);
}

// A sub-triangle split by the receiver's horizontal plane where that crosses it.
void opening_split(vec3 a, vec3 b, vec3 c) {
    vec3 v[3] = vec3[3](a, b, c);
    float s[3] = float[3](a.z - opening_r.z, b.z - opening_r.z, c.z - opening_r.z);
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3, l = (i + 2) % 3;
        if ((s[i] > 0.0 && s[j] < 0.0 && s[l] < 0.0) || (s[i] < 0.0 && s[j] > 0.0 && s[l] > 0.0)) {
            vec3 ij = v[i] + (v[j] - v[i]) * (s[i] / (s[i] - s[j]));
            vec3 li = v[l] + (v[i] - v[l]) * (s[l] / (s[l] - s[i]));
            opening_piece(v[i], ij, li);
            opening_piece(ij, v[j], v[l]);
            opening_piece(ij, v[l], li);
            return;
        }
    }
    opening_piece(a, b, c);
}

// solver::opening_irradiance's twin for a plane's receiver at r (normal n).
float opening_irradiance(vec3 r, vec3 n, float fineness, float most) {
    vec3 e1 = u_p1 - u_p0, e2 = u_p2 - u_p0;
    float edge = sqrt(max(max(dot(e1, e1), dot(e2, e2)), dot(e2 - e1, e2 - e1)));
    float dist = length(u_centroid - r);
    int k = int(clamp(ceil(fineness * edge / max(dist, 1e-6 * edge)), 1.0, most));
    float lo = min(min(u_p0.z, u_p1.z), u_p2.z), hi = max(max(u_p0.z, u_p1.z), u_p2.z);
    if (k == 1 && !(lo < r.z && r.z < hi)) {
        return PI * opening_luminance(r, n, u_p0, u_p1, u_p2) *
               form_factor(r, n, u_p0, u_p1, u_p2, u_centroid, u_n, u_area, u_near_factor);
    }
    opening_sum = 0.0;
    opening_r = r;
    opening_n = n;
    float h = 1.0 / float(k);
    for (int i = 0; i < k; ++i) {
        for (int j = 0; i + j < k; ++j) {
            vec3 a = u_p0 + (float(i) * h) * e1 + (float(j) * h) * e2;
            opening_split(a, a + h * e1, a + h * e2);
            if (i + j < k - 1) {
                vec3 d = u_p0 + (float(i + 1) * h) * e1 + (float(j + 1) * h) * e2;
                opening_split(d, d - h * e1, d - h * e2);
            }
        }
    }
    return PI * opening_sum;
}
#endif

#ifndef POINT_SHOT
// Mean form factor from the shooter over a texel. Far from the shooter (beyond 8 patch sizes
// plus 8 cell diagonals) F is smooth across a texel and its centre value is within about
// (cell / r)^2 (< 5e-4) of the mean: one sample there. Nearer, 2 x 2 Gauss points. Beside the
// shooter (within its size plus a cell diagonal) F is log-singular along a shared edge: 2 x 2
// Gauss in each of 4 x 4 parts. A clipped cell samples its centroid. Measured on V2
// (rho = 0.8): escaped flux 2.1e-5 of emitted, as with Gauss everywhere; with the far switch
// at 4 it was -2.0e-4. One loop over the samples, so a vector of far texels runs one.
float mean_form_factor(Texel tx, Chart ch, vec3 pos) {
    vec3 rc = pos - u_centroid;
    float r2 = dot(rc, rc);
    float diagonal = length(ch.du + ch.dv);
    float reach = 8.0 * (sqrt(u_area) + diagonal);
    float beside = sqrt(u_area) + diagonal;
    int side = !tx.full || r2 > reach * reach ? 1 : (r2 < beside * beside ? 8 : 2);
    int count = side * side;
    float parts = float(max(side / 2, 1));
    vec2 cell = floor(tx.uv);
    float f = 0.0;
    for (int s = 0; s < count; ++s) {
        int a = s % side, b = s / side;
        vec2 gauss = mix(vec2(kGauss.x), vec2(kGauss.y), vec2(a & 1, b & 1));
        vec2 g = side == 1 ? tx.uv : cell + (vec2(a >> 1, b >> 1) + gauss) / parts;
        vec3 q = ch.origin + g.x * ch.du + g.y * ch.dv;
#ifdef SHOOTER_IN_FRONT
        f += form_factor_front(q, ch.normal, u_p0, u_p1, u_p2, u_centroid, u_n, u_area, u_near_factor);
#else
        f += form_factor(q, ch.normal, u_p0, u_p1, u_p2, u_centroid, u_n, u_area, u_near_factor);
#endif
    }
    return f / float(count);
}
#ifdef GLAZING_SHOT
// CpuBackend::opening_texel's twin: far from the opening patch and not level with it, its
// weighted luminance at the texel times the mean form factor; else
// opening_irradiance averaged over 2 x 2 Gauss points of a whole cell within 8 cell extents
// of the patch, else at pos.
float opening_texel(Texel tx, Chart ch, vec3 pos) {
    vec3 e1 = u_p1 - u_p0, e2 = u_p2 - u_p0;
    float edge = sqrt(max(max(dot(e1, e1), dot(e2, e2)), dot(e2 - e1, e2 - e1)));
    float lo = min(min(u_p0.z, u_p1.z), u_p2.z), hi = max(max(u_p0.z, u_p1.z), u_p2.z);
    float reach = length(ch.du + ch.dv);
    bool level = lo < pos.z + reach && pos.z - reach < hi;
    float dist = length(u_centroid - pos);
    bool far = ceil(edge / max(dist, 1e-6 * edge)) <= 1.0 && !level;  // fineness 1
    if (far) return PI * opening_luminance(pos, ch.normal, u_p0, u_p1, u_p2) * mean_form_factor(tx, ch, pos);
    if (!tx.full || dist - edge > 8.0 * reach) return opening_irradiance(pos, ch.normal, 1.0, 4.0);
    vec2 cell = floor(tx.uv);
    float sum = 0.0;
    for (int s = 0; s < 4; ++s) {
        vec2 g = cell + mix(vec2(kGauss.x), vec2(kGauss.y), vec2(s & 1, s >> 1));
        sum += opening_irradiance(ch.origin + g.x * ch.du + g.y * ch.dv, ch.normal, 1.0, 4.0);
    }
    return 0.25 * sum;
}
#endif
#else
// The source's flux over the cell's exact solid angle (a source 1 mm from a wall must not
// create energy), per unit cell area. A whole cell is split in 2 x 2 parts, each weighted by its
// own exact solid angle (the parts sum to the cell's) and with its own visibility (a texel on a
// shadow edge is lit in part): the midpoint rule for the intensity over a quarter cell. A
// clipped cell samples its centroid.
float point_irradiance(Texel tx, Chart ch, vec3 pos) {
    vec3 du = ch.du, dv = ch.dv;
    vec2 cell = floor(tx.uv);
    vec3 corner = ch.origin + cell.x * du + cell.y * dv;
    float front = dot(u_eye - corner, ch.normal) > 0.0 ? 1.0 : 0.0;
    float flux = 0.0;
    if (tx.full) {
        for (int a = 0; a < 2; ++a) {
            for (int b = 0; b < 2; ++b) {
                vec3 sub = corner + (0.5 * float(a)) * du + (0.5 * float(b)) * dv;
                vec3 mid = sub + 0.25 * (du + dv);
                float v = visibility(mid, ch.normal, int(ch.drawn), ch.radius);
                flux += v * intensity_toward(normalize(mid - u_eye)) *
                        solid_angle_parallelogram(u_eye, sub, 0.5 * du, 0.5 * dv);
            }
        }
    } else {
        flux = visibility(pos, ch.normal, int(ch.drawn), ch.radius) *
               intensity_toward(normalize(pos - u_eye)) * solid_angle_parallelogram(u_eye, corner, du, dv);
    }
    return front * flux / length(cross(du, dv));
}
#endif

// Texel k receives the shot.
void receive(uint k) {
    Texel tx = load_texel(k);
    Chart ch = load_chart(tx.chart);
    vec3 pos = ch.origin + tx.uv.x * ch.du + tx.uv.y * ch.dv;
#if defined(GIVEN_SHOT)
    float dH = given_texel[k];
    bool shooter = false;
#elif !defined(POINT_SHOT)
    // Culling first: texels of regions that cannot exchange with the shooter's (pair
    // culling), behind the shooter's plane, in regions the projection never drew, or hidden
    // in the item buffer skip the form factor altogether.
    bool paired = u_exchange_on == 0 || table_bit(u_exchange, 32u * u_exchange_row + ch.region);
    bool behind = !paired || dot(pos - u_centroid, u_n) <= 0.0;
    float vis = behind ? 0.0 : visibility(pos, ch.normal, int(ch.drawn), ch.radius);
#ifdef GLAZING_SHOT
    float dH = vis == 0.0 ? 0.0 : opening_texel(tx, ch, pos);
#else
    float dH = vis == 0.0 ? 0.0 : u_dB * mean_form_factor(tx, ch, pos);
#endif
    bool shooter = k - u_shooter_first < u_shooter_count;
#else
    float dH = point_irradiance(tx, ch, pos);
    bool shooter = false;
#endif
    ivec2 at = atlas_texel(tx, ch);
    vec2 hu = imageLoad(u_atlas, at).xy;
    float unshot = shooter ? u_residual : hu.y;
    imageStore(u_atlas, at, vec4(hu.x + dH, unshot + ch.rho * dH, 0.0, 0.0));
    flux[k] = dH * tx.area;
}

// One dispatch per run of consecutive texels, invocation g receiving texel u_first + g. A
// point shot is one run of every texel; a patch shot reaches only the texels of patches the
// host found could receive it (gl_backend.cpp, set_receiving_runs): the texels outside its
// runs receive nothing, and their flux was cleared.
uniform uint u_first;

void main() {
    uint g = element_index();
    if (g < u_count) receive(u_first + g);
}
