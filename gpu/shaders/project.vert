// Item-buffer pass, stage 1: world-space vertices pass through to tessellation.
layout(location = 0) in vec3 a_position;
layout(location = 1) in uint a_region;
out vec3 v_position;
flat out uint v_region;
void main() {
    v_position = a_position;
    v_region = a_region;
}
