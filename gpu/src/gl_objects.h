#pragma once
/// GL objects that delete themselves (private to gpu/): move-only owners of one GL name each.
/// Destroy them while their context is current, that is before the EglContext that made them.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <utility>

namespace exitance::gpu {

/// Owns the GL name it was given (0 for none) and deletes it with `Delete`.
template <void (*Delete)(GLuint)>
class GlObject {
public:
    GlObject() = default;
    explicit GlObject(GLuint id) : id_(id) {}
    ~GlObject() { reset(); }
    GlObject(const GlObject&) = delete;
    GlObject& operator=(const GlObject&) = delete;
    GlObject(GlObject&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
    GlObject& operator=(GlObject&& other) noexcept {
        if (this != &other) {
            reset();
            id_ = std::exchange(other.id_, 0);
        }
        return *this;
    }

    /// The GL name, 0 when empty; it stays owned here.
    [[nodiscard]] GLuint get() const { return id_; }
    explicit operator bool() const { return id_ != 0; }

    /// Deletes the object now (nothing when empty).
    void reset() {
        if (id_ != 0) Delete(std::exchange(id_, 0));
    }

private:
    GLuint id_ = 0;
};

/// Deletes one name with a glDelete* function of the (count, names) form.
template <void (*DeleteMany)(GLsizei, const GLuint*)>
void delete_one(GLuint id) {
    DeleteMany(1, &id);
}

using GlBuffer = GlObject<delete_one<glDeleteBuffers>>;
using GlTexture = GlObject<delete_one<glDeleteTextures>>;
using GlFramebuffer = GlObject<delete_one<glDeleteFramebuffers>>;
using GlRenderbuffer = GlObject<delete_one<glDeleteRenderbuffers>>;
using GlVertexArray = GlObject<delete_one<glDeleteVertexArrays>>;
using GlQuery = GlObject<delete_one<glDeleteQueries>>;
using GlShader = GlObject<glDeleteShader>;
using GlProgram = GlObject<glDeleteProgram>;

/// A new texture of `target`, no storage yet (glCreateTextures).
inline GlTexture create_texture(GLenum target) {
    GLuint id = 0;
    glCreateTextures(target, 1, &id);
    return GlTexture(id);
}

/// One new name from a glCreate* / glGen* function of the (count, names) form.
template <class Name>
Name create_one(void (*create)(GLsizei, GLuint*)) {
    GLuint id = 0;
    create(1, &id);
    return Name(id);
}

/// A new buffer name with no storage yet (glCreateBuffers).
inline GlBuffer create_buffer() {
    return create_one<GlBuffer>(glCreateBuffers);
}
inline GlFramebuffer create_framebuffer() {
    return create_one<GlFramebuffer>(glCreateFramebuffers);
}
inline GlRenderbuffer create_renderbuffer() {
    return create_one<GlRenderbuffer>(glCreateRenderbuffers);
}
inline GlVertexArray create_vertex_array() {
    return create_one<GlVertexArray>(glCreateVertexArrays);
}
/// A new query name (glGenQueries): its first use, such as glQueryCounter, gives it a target.
inline GlQuery gen_query() {
    return create_one<GlQuery>(glGenQueries);
}

}  // namespace exitance::gpu
