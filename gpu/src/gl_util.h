#pragma once
/// Shader building and the GL error check shared by the shooting backend and the view renderer
/// (private to gpu/). Needs a current context; failures throw GlError, a shader's with its log.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <initializer_list>
#include <string>

#include <fmt/format.h>

#include "exitance/gpu/gl_backend.h"
#include "exitance_shaders.h"
#include "gl_objects.h"

namespace exitance::gpu {

inline std::string info_log(GLuint object, bool program) {
    GLint length = 0;
    program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length)
            : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    program ? glGetProgramInfoLog(object, length, nullptr, log.data())
            : glGetShaderInfoLog(object, length, nullptr, log.data());
    return log;
}

inline GlShader compile(GLenum stage, const std::string& name, const std::string& defines,
                        const char* body) {
    const std::string source =
        std::string("#version 450 core\n") + defines + shaders::common_glsl + "\n#line 1\n" + body;
    GlShader s(glCreateShader(stage));
    const char* text = source.c_str();
    glShaderSource(s.get(), 1, &text, nullptr);
    glCompileShader(s.get());
    GLint ok = 0;
    glGetShaderiv(s.get(), GL_COMPILE_STATUS, &ok);
    if (!ok)
        throw GlError(
            fmt::format("shader {} failed to compile:\n{}", name, info_log(s.get(), false)));
    return s;
}

/// Links the stages into a program. The caller's list deletes them after (a linked program no
/// longer needs them).
inline GlProgram link(const std::string& name, std::initializer_list<GlShader> stages) {
    GlProgram p(glCreateProgram());
    for (const GlShader& s : stages) glAttachShader(p.get(), s.get());
    glLinkProgram(p.get());
    GLint ok = 0;
    glGetProgramiv(p.get(), GL_LINK_STATUS, &ok);
    if (!ok)
        throw GlError(fmt::format("program {} failed to link:\n{}", name, info_log(p.get(), true)));
    return p;
}

/// A program of one compute shader.
inline GlProgram compute_program(const std::string& name, const char* body,
                                 const std::string& defines = "") {
    return link(name, {compile(GL_COMPUTE_SHADER, name, defines, body)});
}

/// Throws GlError naming `where` if GL has recorded an error.
inline void check_gl(const char* where) {
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
        throw GlError(fmt::format("OpenGL error 0x{:x} in {}", e, where));
    }
}

}  // namespace exitance::gpu
