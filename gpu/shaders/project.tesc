// Item-buffer pass, stage 2: straight edges become circular arcs under stereographic
// projection, so split each edge until it subtends at most u_max_angle from the eye
// (docs/design.md §4.2: about sqrt(8 / resolution) radians keeps wrong-visibility texels rare).
layout(vertices = 3) out;
in vec3 v_position[];
flat in uint v_region[];
out vec3 c_position[];
flat out uint c_region[];
uniform vec3 u_eye;
uniform vec3 u_n;
uniform float u_max_angle;

float level(vec3 a, vec3 b) {
    float c = clamp(dot(normalize(a - u_eye), normalize(b - u_eye)), -1.0, 1.0);
    return clamp(ceil(acos(c) / u_max_angle), 1.0, 64.0);
}

void main() {
    c_position[gl_InvocationID] = v_position[gl_InvocationID];
    c_region[gl_InvocationID] = v_region[gl_InvocationID];
    if (gl_InvocationID == 0) {
        float e0 = level(v_position[1], v_position[2]);
        float e1 = level(v_position[2], v_position[0]);
        float e2 = level(v_position[0], v_position[1]);
        // A triangle wholly behind the eye's plane would be clipped point by point after
        // tessellation (its points are blends of its corners): a level of 0 drops it before.
        bool behind = dot(v_position[0] - u_eye, u_n) < 0.0 && dot(v_position[1] - u_eye, u_n) < 0.0 &&
                      dot(v_position[2] - u_eye, u_n) < 0.0;
        gl_TessLevelOuter[0] = behind ? 0.0 : e0;
        gl_TessLevelOuter[1] = e1;
        gl_TessLevelOuter[2] = e2;
        gl_TessLevelInner[0] = max(e0, max(e1, e2));
    }
}
