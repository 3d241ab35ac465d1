// Item-buffer pass, stage 4: the nearest region id (+1; 0 is "nothing") per pixel, and the
// regions seen marked in a bitmask (one pass, where the paper uses an occlusion query each).
layout(early_fragment_tests) in;
flat in uint f_region;
layout(location = 0) out uint o_id;
layout(std430, binding = 5) buffer Seen { uint seen[]; };
void main() {
    o_id = f_region + 1u;
    atomicOr(seen[f_region >> 5u], 1u << (f_region & 31u));
}
