// Evaluates the GLSL kernels on given inputs so tests can compare them with their C++ twin.
layout(local_size_x = 64) in;
struct Probe {
    vec4 r;   // xyz receiver
    vec4 n;   // xyz receiver normal
    vec4 p0;
    vec4 p1;
    vec4 p2;  // w: near factor
};
layout(std430, binding = 0) readonly buffer Probes { Probe probes[]; };
layout(std430, binding = 1) writeonly buffer Out { vec4 results[]; };
uniform uint u_count;
void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= u_count) return;
    Probe p = probes[k];
    vec3 c = (p.p0.xyz + p.p1.xyz + p.p2.xyz) / 3.0;
    vec3 e = cross(p.p1.xyz - p.p0.xyz, p.p2.xyz - p.p0.xyz);
    float area = 0.5 * length(e);
    vec3 ns = normalize(e);
    results[2u * k] = vec4(form_factor_exact(p.r.xyz, p.n.xyz, p.p0.xyz, p.p1.xyz, p.p2.xyz),
                      form_factor_disc(p.r.xyz, p.n.xyz, c, ns, area),
                      form_factor(p.r.xyz, p.n.xyz, p.p0.xyz, p.p1.xyz, p.p2.xyz, c, ns, area, p.p2.w),
                      solid_angle_triangle(p.r.xyz, p.p0.xyz, p.p1.xyz, p.p2.xyz));
    results[2u * k + 1u] = vec4(form_factor_exact_front(p.r.xyz, p.n.xyz, p.p0.xyz, p.p1.xyz, p.p2.xyz),
                                form_factor_front(p.r.xyz, p.n.xyz, p.p0.xyz, p.p1.xyz, p.p2.xyz, c, ns,
                                                  area, p.p2.w),
                                0.0, 0.0);
}
