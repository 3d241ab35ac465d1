// Item-buffer pass, stage 4: the nearest region id (+1; 0 is "nothing") per pixel, and the
// regions seen marked (one pass, where the paper uses an occlusion query each). One word per
// region, not a bit: every fragment of a region stores the same 1, so a plain store does
// without atomics (on llvmpipe, 512 px, untessellated: the pass took 3.9 ms, 7.1 with atomicOr).
layout(early_fragment_tests) in;
flat in uint f_region;
layout(location = 0) out uint o_id;
layout(std430, binding = 5) buffer Seen { uint seen[]; };
void main() {
    o_id = f_region + 1u;
    seen[f_region] = 1u;
}
