// Item-buffer pass, stage 3: the stereographic projection itself. Depth is the radial distance
// over the scene diameter (linear); the back hemisphere is clipped before projecting.
layout(triangles, equal_spacing, ccw) in;
in vec3 c_position[];
flat in uint c_region[];
flat out uint f_region;
out gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[1];
};
uniform vec3 u_eye;
uniform vec3 u_t;
uniform vec3 u_b;
uniform vec3 u_n;
uniform float u_inv_diameter;

void main() {
    vec3 p = gl_TessCoord.x * c_position[0] + gl_TessCoord.y * c_position[1] +
             gl_TessCoord.z * c_position[2];
    vec3 d = p - u_eye;
    float dist = length(d);
    vec3 dn = d / max(dist, 1e-30);
    gl_ClipDistance[0] = dot(dn, u_n);
    gl_Position = vec4(stereographic(dn, u_t, u_b, u_n), dist * u_inv_diameter * 2.0 - 1.0, 1.0);
    f_region = c_region[0];
}
