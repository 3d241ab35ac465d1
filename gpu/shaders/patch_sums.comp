// Per patch, in a fixed order: unshot flux (for shooter selection), and what its texels
// received and absorbed in this shot (for the energy tally). A patch lies in one region, so
// one reflectance.
layout(local_size_x = 64) in;
layout(binding = 10) uniform samplerBuffer u_flux;  // what each texel received in this shot (lm)
layout(std430, binding = 3) readonly buffer Ranges { uvec2 ranges[]; };
layout(std430, binding = 7) writeonly buffer Sums { vec4 sums[]; };
layout(binding = 0, rg32f) uniform readonly image2D u_atlas;  // irradiance, unshot exitance
uniform uint u_patches;

void main() {
    uint p = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 64u + gl_LocalInvocationID.x;
    if (p >= u_patches) return;
    uvec2 r = ranges[p];
    if (r.y == 0u) {  // no texel to name its chart (r.x may be past the table)
        sums[p] = vec4(0.0);
        return;
    }
    Chart ch = load_chart(load_texel(r.x).chart);
    float unshot = 0.0, arrived = 0.0, absorbed = 0.0;
    for (uint k = r.x; k < r.x + r.y; ++k) {
        Texel tx = load_texel(k);
        unshot += imageLoad(u_atlas, atlas_texel(tx, ch)).y * tx.area;
        float f = texelFetch(u_flux, int(k)).x;
        arrived += f;
        absorbed += (1.0 - ch.rho) * f;
    }
    sums[p] = vec4(unshot, arrived, absorbed, 0.0);
}
