// One work group: the patch with the largest unshot flux in magnitude (the thermal band
// shoots signed flux), and the shot's totals. Each thread
// walks a fixed stride, then a tree in shared memory: a fixed order, so the same result on
// every run. Only these few bytes are read back per shot.
layout(local_size_x = 1024) in;
layout(std430, binding = 7) readonly buffer Sums { vec4 sums[]; };
layout(std430, binding = 8) writeonly buffer Result {
    float max_flux;
    uint max_index;
    float arrived;
    float absorbed;
    float unshot;
    float unshot_magnitude;
    float pad0, pad1;
};
uniform uint u_patches;
shared float s_max[1024];
shared uint s_index[1024];
shared vec4 s_sum[1024];

void main() {
    uint t = gl_LocalInvocationID.x;
    float best = -1.0;
    uint index = 0xFFFFFFFFu;
    vec4 total = vec4(0.0);
    for (uint p = t; p < u_patches; p += 1024u) {
        vec4 s = sums[p];
        if (abs(s.x) > best) {
            best = abs(s.x);
            index = p;
        }
        total += vec4(s.y, s.z, s.x, abs(s.x));
    }
    s_max[t] = best;
    s_index[t] = index;
    s_sum[t] = total;
    barrier();
    for (uint half_ = 512u; half_ > 0u; half_ >>= 1u) {
        if (t < half_) {
            uint o = t + half_;
            if (s_max[o] > s_max[t] || (s_max[o] == s_max[t] && s_index[o] < s_index[t])) {
                s_max[t] = s_max[o];
                s_index[t] = s_index[o];
            }
            s_sum[t] += s_sum[o];
        }
        barrier();
    }
    if (t == 0u) {
        max_flux = s_index[0] == 0xFFFFFFFFu ? 0.0 : sums[s_index[0]].x;
        max_index = s_index[0];
        arrived = s_sum[0].x;
        absorbed = s_sum[0].y;
        unshot = s_sum[0].z;
        unshot_magnitude = s_sum[0].w;
    }
}
