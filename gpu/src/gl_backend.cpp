/// The OpenGL 4.5 backend. Per shot: one stereographic projection of the scene from the
/// shooter into an item buffer (region ids + radial depth), one compute pass over texels and
/// one over virtual receivers, a per-patch sum and a one-group reduction; 32 bytes come back.
/// Float on the GPU, every tally summed in double on the host.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "egl_context.h"
#include "exitance/base/check.h"
#include "exitance/gpu/gl_backend.h"
#include "exitance/solver/exchange.h"
#include "exitance/solver/form_factor.h"
#include "exitance/solver/view.h"
#include "exitance_shaders.h"
#include "gl_objects.h"
#include "gl_util.h"
#include "texel_runs.h"

namespace exitance::gpu {
namespace {

using glm::dvec3;
using glm::vec3;

constexpr int kLocalSize = 64;
constexpr std::size_t kRuns = 64;  ///< most runs of texels (one dispatch each) a patch shot makes

/// Dispatches enough 64-wide groups for `count` invocations, in two dimensions (more than
/// 65535 groups in one does nothing on llvmpipe).
void dispatch(std::size_t count) {
    const std::size_t groups = (count + kLocalSize - 1) / kLocalSize;
    if (groups == 0) return;
    const std::size_t gx = std::min<std::size_t>(groups, 65535);
    const std::size_t gy = (groups + gx - 1) / gx;
    glDispatchCompute(static_cast<GLuint>(gx), static_cast<GLuint>(gy), 1);
}

std::string gl_string(GLenum e) {
    const auto* s = reinterpret_cast<const char*>(glGetString(e));
    return s ? s : "";
}

/// An orthonormal frame (t, b, n) around n.
void frame(const vec3& n, vec3& t, vec3& b) {
    const vec3 helper = std::abs(n.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 1, 0);
    t = glm::normalize(glm::cross(helper, n));
    b = glm::cross(n, t);
}

/// One buffer-texture texel each (common.glsl, TABLES): a texel's cell is floor(u, v).
struct GpuTexel {
    float u, v, area;
    std::uint32_t chart_full;  ///< chart, and bit 31 set for a whole cell
};
struct GpuChart {
    float origin[3], radius;
    float du[3];
    std::uint32_t corner;       ///< its atlas corner, x | y << 16
    float dv[3];
    std::uint32_t region_back;  ///< its region, and bit 31 set for a back side
    float normal[3], rho;
};
constexpr std::uint32_t kBit31 = 0x80000000u;  ///< a flag beside a chart or region index (an int >= 0)

/// u as a float whose floor is the cell index i, where u lies in [i, i + 1]: the receiving
/// passes find a texel's cell from its centroid, and a centroid within a rounding of the
/// cell's edge (a sliver clipped by the region) must not round into the next cell.
float in_cell(double u, int i) {
    float f = float(std::clamp(u, double(i), double(i) + 1.0));  // then at most a step or two
    while (std::floor(f) < float(i)) f = std::nextafter(f, INFINITY);
    while (std::floor(f) > float(i)) f = std::nextafter(f, -INFINITY);
    return f;
}
struct GpuResult {
    float max_flux;  ///< signed unshot flux of the patch with the largest magnitude
    std::uint32_t max_index;
    float arrived, absorbed, unshot, unshot_magnitude, pad[2];
};

class GlBackend final : public solver::ShootingBackend {
public:
    explicit GlBackend(const GlOptions& options) : options_(options) { build_programs(); }
    GlBackend(const GlBackend&) = delete;
    GlBackend& operator=(const GlBackend&) = delete;

    [[nodiscard]] std::string name() const override { return "gl"; }
    [[nodiscard]] std::string device() const override { return device_; }

    void upload(const mesh::SceneMesh& m, const mesh::VirtualReceivers& receivers,
                const solver::Band& band, const solver::BackendOptions& options) override {
        m_ = &m;
        opt_ = options;
        texels_ = m.texels.size();
        virtuals_ = receivers.size();
        diameter_ = std::max(1e-9, glm::length(m.bounds_max - m.bounds_min));
        // Where a shooter lies against a receiving plane is decided on the host in double and
        // used by the receiving pass in float: only a margin far beyond float rounding of the
        // scene's coordinates counts (set_receiving_runs).
        const dvec3 far = glm::max(glm::abs(m.bounds_min), glm::abs(m.bounds_max));
        plane_tolerance_ = 1e-5 * (diameter_ + std::max({far.x, far.y, far.z}));

        // Per-chart table: texel positions are origin + u du + v dv, nothing per texel in 3-D.
        std::vector<GpuChart> charts(m.charts.size());
        for (std::size_t c = 0; c < m.charts.size(); ++c) {
            const mesh::Chart& ch = m.charts[c];
            const mesh::Region& r = m.regions[static_cast<std::size_t>(ch.region)];
            GpuChart& g = charts[c];
            for (int k = 0; k < 3; ++k) {
                g.origin[k] = float(ch.origin[k]);
                g.du[k] = float(ch.du[k]);
                g.dv[k] = float(ch.dv[k]);
                g.normal[k] = float(r.normal[k]);
            }
            g.radius = float(region_radius(m, ch.region));
            g.rho = 0.0f;  // set from the band below (interreflection may be off)
            // The id this region's texels find in the item buffer: only one side of a
            // two-sided surface is drawn (mesh/ puts the front right before the back).
            const int drawn = r.back ? ch.region - 1 : ch.region;
            EXITANCE_CHECK(!r.back || m.regions[static_cast<std::size_t>(drawn)].name == r.name,
                           fmt::format("back region {} ('{}') does not follow its front region", ch.region, r.name));
            g.region_back = static_cast<std::uint32_t>(ch.region) | (drawn != ch.region ? kBit31 : 0u);
        }
        pack_charts(m, charts);
        std::vector<float> unshot(std::size_t(atlas_w_) * std::size_t(atlas_h_), 0.0f);
        for (std::size_t t = 0; t < texels_; ++t) {
            const mesh::Region& r = m.regions[static_cast<std::size_t>(m.texels.region[t])];
            charts[static_cast<std::size_t>(r.chart)].rho = float(band.rho[t]);
            unshot[atlas_index(t)] = float(band.emission[t]);
        }
        std::vector<float> virtuals(8 * std::max<std::size_t>(virtuals_, 1), 0.0f);
        for (std::size_t k = 0; k < virtuals_; ++k) {
            for (int q = 0; q < 3; ++q) {
                virtuals[8 * k + q] = float(receivers.position[k][q]);
                virtuals[8 * k + 4 + q] = float(receivers.normal[k][q]);
            }
        }
        // Each assignment frees the previous scene's object.
        charts_buf_ = buffer(charts.data(), charts.size() * sizeof(GpuChart));
        flux_buf_ = buffer(nullptr, std::max<std::size_t>(texels_, 1) * sizeof(float));
        virtual_H_buf_ = buffer(nullptr, std::max<std::size_t>(virtuals_, 1) * sizeof(float));
        zero_buffer(virtual_H_buf_);
        virtuals_buf_ = buffer(virtuals.data(), virtuals.size() * sizeof(float));
        regions_ = m.regions.size();
        seen_buf_ = buffer(nullptr, (regions_ + 1) * sizeof(std::uint32_t));
        exchange_ = solver::ExchangeTable::share(m, opt_.pair_culling, opt_.exchange);
        const std::uint32_t unused = 0u;  // bound but not read when u_exchange_on is 0
        exchange_buf_ = exchange_->bits().empty()
                            ? buffer(&unused, sizeof unused)
                            : buffer(exchange_->bits().data(), exchange_->bits().size() * sizeof(std::uint32_t));
        charts_tbo_ = buffer_texture(charts_buf_, GL_RGBA32UI, 4 * charts.size());
        flux_tbo_ = buffer_texture(flux_buf_, GL_R32F, std::max<std::size_t>(texels_, 1));
        seen_tbo_ = buffer_texture(seen_buf_, GL_R32UI, regions_ + 1);
        exchange_tbo_ = buffer_texture(exchange_buf_, GL_R32UI, std::max<std::size_t>(exchange_->bits().size(), 1));
        result_buf_ = buffer(nullptr, sizeof(GpuResult));
        const float no_table[2] = {0.0f, 0.0f};
        table_buf_ = buffer(no_table, sizeof no_table);

        // The atlas: irradiance and unshot exitance per texel (RG32F, one load and one store
        // per texel and shot), each chart a rectangle of the page.
        std::vector<float> atlas(2 * unshot.size(), 0.0f);
        for (std::size_t k = 0; k < unshot.size(); ++k) atlas[2 * k + 1] = unshot[k];
        atlas_tex_ = rg_float_texture(atlas_w_, atlas_h_, atlas.data());
        upload_patches(m);
        upload_occluders(m);
        for (int k = 0; k < 2; ++k) make_item_buffer(k);
        reduce();
        check_gl("upload");
    }

    /// The atlases hold texels by chart cell and the occluders stay (mesh::repatch keeps
    /// them), so regrouping texels into new patches only replaces the per-texel table and the
    /// patch ranges.
    void repatch(const mesh::SceneMesh& m, const solver::Band& /*band: per chart, unchanged*/,
                 const std::vector<std::int32_t>& /*old_of: the atlases need no permutation*/) override {
        m_ = &m;
        upload_patches(m);
        reduce();
        check_gl("repatch");
    }

    solver::ShotTally shoot_point(const solver::PointSource& src) override {
        const vec3 eye(src.position);
        vec3 t, b;
        const vec3 n(0, 0, 1);
        frame(n, t, b);
        begin_shot();
        if (opt_.shadows) {
            project(0, eye, t, b, n);
            project(1, eye, t, -b, -n);
        }
        mark(1);
        upload_table(src);
        const auto set = [&](GLuint q) {
            set_shooter_uniforms(q, eye, t, b, n, nullptr, 0.0f);
            set_source_uniforms(q, src);
        };
        glUseProgram(receive_point_.get());
        set(receive_point_.get());
        runs_.assign(1, {0, texels_, false, false});
        run_receivers(receive_point_.get(), receive_point_.get(), virtual_point_.get(), set);
        mark(2);
        return finish_shot(src.flux_lm);
    }

    std::pair<int, double> select_shooter() override {
        if (last_.max_index == 0xFFFFFFFFu || last_.max_flux == 0.0f) return {-1, 0.0};
        EXITANCE_CHECK(last_.max_index < patches_,
                       fmt::format("the reduction chose patch {} of {}", last_.max_index, patches_));
        return {static_cast<int>(last_.max_index), double(last_.max_flux)};
    }

    solver::ShotTally shoot_patch(int patch, double overshoot_lm) override {
        const mesh::Patch& s = m_->patches[static_cast<std::size_t>(patch)];
        const double phi = (patch == static_cast<int>(last_.max_index) ? double(last_.max_flux)
                                                                       : patch_flux(patch)) +
                           overshoot_lm;
        const vec3 n(s.normal);
        vec3 t, b;
        frame(n, t, b);
        // The projection centre sits just off the patch so its own plane falls behind it.
        const vec3 eye = vec3(s.centroid) + float(1e-6 * diameter_) * n;
        begin_shot();
        if (opt_.shadows) project(0, eye, t, b, n);  // no occluder: no item buffer
        mark(1);
        const float dB = float(phi / s.shape_area_m2);
        for (const GLuint p : {receive_front_.get(), receive_patch_.get()}) {
            glUseProgram(p);
            set_shooter_uniforms(p, eye, t, b, n, &s, dB);
            glUniform1ui(glGetUniformLocation(p, "u_shooter_first"), static_cast<GLuint>(s.first_texel));
            glUniform1ui(glGetUniformLocation(p, "u_shooter_count"), static_cast<GLuint>(s.texel_count));
            glUniform1f(glGetUniformLocation(p, "u_residual"), float(-overshoot_lm / s.area_m2));
        }
        set_receiving_runs(patch);
        run_receivers(receive_patch_.get(), receive_front_.get(), virtual_patch_.get(),
                      [&](GLuint q) { set_shooter_uniforms(q, eye, t, b, n, &s, dB); });
        mark(2);
        return finish_shot(phi);
    }

    [[nodiscard]] double unshot_lm() override { return double(last_.unshot); }
    [[nodiscard]] double unshot_magnitude_lm() override { return double(last_.unshot_magnitude); }

    void read_patch_unshot(std::vector<double>& flux) override {
        std::vector<float> s(4 * std::max<std::size_t>(patches_, 1));
        glGetNamedBufferSubData(sums_buf_.get(), 0, static_cast<GLsizeiptr>(s.size() * sizeof(float)), s.data());
        flux.resize(patches_);
        for (std::size_t p = 0; p < patches_; ++p) flux[p] = double(s[4 * p]);
        check_gl("read_patch_unshot");
    }

    void read_irradiance(std::vector<double>& texel_H, std::vector<double>& virtual_H) override {
        std::vector<float> h(std::size_t(atlas_w_) * std::size_t(atlas_h_));
        glGetTextureImage(atlas_tex_.get(), 0, GL_RED, GL_FLOAT, static_cast<GLsizei>(h.size() * sizeof(float)),
                          h.data());
        texel_H.resize(texels_);
        for (std::size_t t = 0; t < texels_; ++t) texel_H[t] = double(h[atlas_index(t)]);
        std::vector<float> v(std::max<std::size_t>(virtuals_, 1));
        glGetNamedBufferSubData(virtual_H_buf_.get(), 0, static_cast<GLsizeiptr>(v.size() * sizeof(float)),
                                v.data());
        virtual_H.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(virtuals_));
        check_gl("read_irradiance");
    }

    [[nodiscard]] solver::StageTimes times() const override { return times_; }

    void set_device(std::string d) { device_ = std::move(d); }

private:
    /// What depends on how texels group into patches: the per-texel table (chart, patch,
    /// centroid, area), the patch ranges, the per-patch sums, and per patch the corners of a
    /// parallelogram in its region's plane that holds every texel centroid of the patch (their
    /// extent in chart coordinates): a plane test on the four corners bounds the same test on
    /// each texel (set_receiving_runs).
    void upload_patches(const mesh::SceneMesh& m) {
        patches_ = m.patches.size();
        std::vector<GpuTexel> texels(texels_);
        std::vector<std::uint32_t> ranges(2 * patches_);
        patch_corners_.assign(patches_, {});
        std::size_t next = 0;
        for (std::size_t p = 0; p < patches_; ++p) {
            const mesh::Patch& pa = m.patches[p];
            EXITANCE_CHECK(std::size_t(pa.first_texel) == next,
                           fmt::format("patch {} starts at texel {}, not at {}: patches do not hold "
                                       "consecutive texel ranges",
                                       p, pa.first_texel, next));
            next += std::size_t(pa.texel_count);
            ranges[2 * p] = static_cast<std::uint32_t>(pa.first_texel);
            ranges[2 * p + 1] = static_cast<std::uint32_t>(pa.texel_count);
            const int chart = m.regions[static_cast<std::size_t>(pa.region)].chart;
            double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
            for (std::size_t t = std::size_t(pa.first_texel); t < next; ++t) {
                EXITANCE_CHECK(m.texels.region[t] == pa.region,  // patch_sums.comp takes one region per patch
                               fmt::format("texel {} lies in region {}, outside its patch {}'s region {}", t,
                                           m.texels.region[t], p, pa.region));
                double u = 0.0, v = 0.0;  // the centroid in chart cell units
                solver::chart_coords(m, pa.region, m.texels.position[t], u, v);
                u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
                texels[t] = {in_cell(u, m.texels.i[t]), in_cell(v, m.texels.j[t]), float(m.texels.area_m2[t]),
                             static_cast<std::uint32_t>(chart) | (mesh::whole_cell(m, t) ? kBit31 : 0u)};
            }
            const mesh::Chart& ch = m.charts[static_cast<std::size_t>(chart)];
            if (pa.texel_count > 0) {
                patch_corners_[p] = {ch.origin + u0 * ch.du + v0 * ch.dv, ch.origin + u1 * ch.du + v0 * ch.dv,
                                     ch.origin + u0 * ch.du + v1 * ch.dv, ch.origin + u1 * ch.du + v1 * ch.dv};
            }
        }
        EXITANCE_CHECK(next == texels_, fmt::format("the patches hold {} texels of {}", next, texels_));
        // Each assignment frees the previous patching's object.
        texels_buf_ = buffer(texels.data(), texels.size() * sizeof(GpuTexel));
        texels_tbo_ = buffer_texture(texels_buf_, GL_RGBA32UI, texels.size());
        ranges_buf_ = buffer(ranges.data(), ranges.size() * sizeof(std::uint32_t));
        sums_buf_ = buffer(nullptr, std::max<std::size_t>(patches_, 1) * 4 * sizeof(float));
    }

    /// The texels a shot from `shooter` can reach, as at most kRuns runs of consecutive texels
    /// in runs_. A patch is reached when it is the shooter (its unshot is cleared), or when
    /// its region can exchange with the shooter's, a texel centroid of it lies in front of the
    /// shooter's plane, and some of the shooter lies in front of its own plane. The receiving
    /// pass would give the others' texels nothing (its own tests, per texel, come to the same);
    /// it skips them, and their flux is cleared here. A run of patches with the whole shooter in
    /// front of their plane is marked to skip clipping. Where the reached patches make more
    /// runs, the narrowest gaps between runs are closed (their texels are tested one by one).
    void set_receiving_runs(int shooter) {
        const mesh::SceneMesh& m = *m_;
        const mesh::Patch& s = m.patches[static_cast<std::size_t>(shooter)];
        runs_.clear();
        bool clipped_gap = false;  // since the last run
        for (std::size_t p = 0; p < patches_; ++p) {
            const mesh::Patch& r = m.patches[p];
            if (r.texel_count == 0) continue;
            bool facing = false;  // some texel of r in front of the shooter's plane
            for (const dvec3& c : patch_corners_[p]) facing = facing || glm::dot(c - s.centroid, s.normal) > 0.0;
            // The shooter's corners against r's plane (its region's), beyond float rounding.
            const dvec3& normal = m.regions[static_cast<std::size_t>(r.region)].normal;
            int above = 0, below = 0;
            for (const dvec3& v : s.p) {
                const double d = glm::dot(v - r.centroid, normal);
                above += d > plane_tolerance_ ? 1 : 0;
                below += d < -plane_tolerance_ ? 1 : 0;
            }
            const bool can = facing && exchange_->can(s.region, r.region);
            if (int(p) != shooter && (!can || below == 3)) {
                // Per texel, those not facing or not paired get nothing whatever the kernel;
                // the others get nothing only from the kernel that clips.
                clipped_gap = clipped_gap || can;
                continue;
            }
            const bool front = int(p) != shooter && above == 3;
            const std::size_t first = std::size_t(r.first_texel), end = first + std::size_t(r.texel_count);
            if (!runs_.empty() && runs_.back().end == first && runs_.back().front == front) {
                runs_.back().end = end;
            } else {
                runs_.push_back({first, end, front, clipped_gap});
                clipped_gap = false;
            }
        }
        close_narrowest_gaps(runs_, kRuns);
        const float zero = 0.0f;
        glClearNamedBufferData(flux_buf_.get(), GL_R32F, GL_RED, GL_FLOAT, &zero);
    }

    /// The occluder triangles, non-indexed, with their region id per vertex.
    void upload_occluders(const mesh::SceneMesh& m) {
        const mesh::Occluders& occ = m.occluders;
        std::vector<float> verts;
        std::vector<std::uint32_t> ids;
        for (std::size_t t = 0; t < occ.region.size(); ++t) {
            for (int q = 0; q < 3; ++q) {
                const glm::vec3& p = occ.vertices[occ.indices[3 * t + q]];
                verts.insert(verts.end(), {p.x, p.y, p.z});
                ids.push_back(static_cast<std::uint32_t>(occ.region[t]));
            }
        }
        occluder_vertices_ = static_cast<GLsizei>(ids.size());
        vao_ = create_vertex_array();
        vbo_ = buffer(verts.data(), verts.size() * sizeof(float));
        ids_vbo_ = buffer(ids.data(), ids.size() * sizeof(std::uint32_t));
        const GLuint vao = vao_.get();
        glVertexArrayVertexBuffer(vao, 0, vbo_.get(), 0, 3 * sizeof(float));
        glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(vao, 0, 0);
        glEnableVertexArrayAttrib(vao, 0);
        glVertexArrayVertexBuffer(vao, 1, ids_vbo_.get(), 0, sizeof(std::uint32_t));
        glVertexArrayAttribIFormat(vao, 1, 1, GL_UNSIGNED_INT, 0);
        glVertexArrayAttribBinding(vao, 1, 1);
        glEnableVertexArrayAttrib(vao, 1);
    }

    /// Shelf packing: charts sorted by height, placed left to right in rows of the page
    /// width (at least 2048, or the widest chart). Fills each chart's atlas corner.
    void pack_charts(const mesh::SceneMesh& m, std::vector<GpuChart>& charts) {
        GLint max_size = 0;
        glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
        max_size = std::min<GLint>(max_size, 1 << 16);  // chart corners are packed in 16 bits each
        int width = 2048;
        for (const mesh::Chart& ch : m.charts) width = std::max(width, ch.nu);
        std::vector<std::size_t> order(m.charts.size());
        for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            return m.charts[a].nv > m.charts[b].nv;
        });
        int x = 0, y = 0, row = 0;
        chart_corner_.assign(m.charts.size(), {0, 0});
        for (std::size_t k : order) {
            const mesh::Chart& ch = m.charts[k];
            if (x + ch.nu > width) {
                x = 0;
                y += row;
                row = 0;
            }
            chart_corner_[k] = {x, y};
            charts[k].corner = static_cast<std::uint32_t>(x) | (static_cast<std::uint32_t>(y) << 16);
            x += ch.nu;
            row = std::max(row, ch.nv);
        }
        atlas_w_ = width;
        atlas_h_ = std::max(1, y + row);
        if (atlas_w_ > max_size || atlas_h_ > max_size) {
            throw GlError(fmt::format("the texel atlas needs {} x {} texels, more than this GL's "
                                      "{} per side; raise texel_size_m or use --backend cpu",
                                      atlas_w_, atlas_h_, max_size));
        }
    }

    /// Where texel t lives in the atlas, as an index into a row-major page.
    [[nodiscard]] std::size_t atlas_index(std::size_t t) const {
        const mesh::SceneMesh& m = *m_;
        const int chart = m.regions[static_cast<std::size_t>(m.texels.region[t])].chart;
        const auto [x, y] = chart_corner_[static_cast<std::size_t>(chart)];
        return std::size_t(y + m.texels.j[t]) * std::size_t(atlas_w_) + std::size_t(x + m.texels.i[t]);
    }

    static GlBuffer buffer(const void* data, std::size_t bytes) {
        GlBuffer b = create_buffer();
        glNamedBufferStorage(b.get(), static_cast<GLsizeiptr>(std::max<std::size_t>(bytes, 16)), nullptr,
                             GL_DYNAMIC_STORAGE_BIT);
        if (data && bytes > 0) glNamedBufferSubData(b.get(), 0, static_cast<GLsizeiptr>(bytes), data);
        return b;
    }

    /// A buffer texture over `b` (its `texels` elements of `format`): the receiving passes read
    /// their tables with texelFetch (common.glsl, TABLES).
    static GlTexture buffer_texture(const GlBuffer& b, GLenum format, std::size_t texels) {
        GLint max_texels = 0;
        glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
        if (texels > static_cast<std::size_t>(max_texels)) {
            throw GlError(fmt::format("a table of {} entries exceeds this GL's buffer-texture limit "
                                      "of {}; raise texel_size_m or use --backend cpu",
                                      texels, max_texels));
        }
        GlTexture t = create_texture(GL_TEXTURE_BUFFER);
        glTextureBuffer(t.get(), format, b.get());
        return t;
    }

    static void zero_buffer(const GlBuffer& b) {
        const std::uint32_t zero = 0;
        glClearNamedBufferData(b.get(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    }

    static GlTexture rg_float_texture(int w, int h, const float* data) {
        GlTexture t = create_texture(GL_TEXTURE_2D);
        glTextureStorage2D(t.get(), 1, GL_RG32F, w, h);
        glTextureSubImage2D(t.get(), 0, 0, 0, w, h, GL_RG, GL_FLOAT, data);
        return t;
    }

    /// Item buffer k: region ids and depth, and the framebuffer that draws into them.
    void make_item_buffer(int k) {
        const int res = options_.item_buffer_size;
        const auto i = static_cast<std::size_t>(k);
        item_[i] = create_texture(GL_TEXTURE_2D);
        glTextureStorage2D(item_[i].get(), 1, GL_R32UI, res, res);
        // An integer texture with the default (linear) filters is incomplete, and the spec
        // has a fetch from it read 0 (llvmpipe reads the texels anyway; a GPU need not).
        glTextureParameteri(item_[i].get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(item_[i].get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        depth_[i] = create_texture(GL_TEXTURE_2D);
        glTextureStorage2D(depth_[i].get(), 1, GL_DEPTH_COMPONENT32F, res, res);
        fbo_[i] = create_framebuffer();
        glNamedFramebufferTexture(fbo_[i].get(), GL_COLOR_ATTACHMENT0, item_[i].get(), 0);
        glNamedFramebufferTexture(fbo_[i].get(), GL_DEPTH_ATTACHMENT, depth_[i].get(), 0);
        if (glCheckNamedFramebufferStatus(fbo_[i].get(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            throw GlError("item-buffer framebuffer is incomplete");
        }
    }

    void build_programs() {
        project_ = link("project", {compile(GL_VERTEX_SHADER, "project.vert", "", shaders::project_vert),
                                    compile(GL_TESS_CONTROL_SHADER, "project.tesc", "", shaders::project_tesc),
                                    compile(GL_TESS_EVALUATION_SHADER, "project.tese", "", shaders::project_tese),
                                    compile(GL_FRAGMENT_SHADER, "project.frag", "", shaders::project_frag)});
        // One program per kind of shooter and of receiver (receive.comp says why).
        const std::string tables = "#define TABLES 1\n",
                          point = "#define POINT_SHOT 1\n",
                          virtuals = "#define VIRTUAL 1\n";
        receive_patch_ = compute_program("receive.comp (patch shot)", shaders::receive_comp, tables);
        receive_front_ = compute_program("receive.comp (patch shot, shooter in front)", shaders::receive_comp,
                                         tables + "#define SHOOTER_IN_FRONT 1\n");
        receive_point_ = compute_program("receive.comp (point shot)", shaders::receive_comp, tables + point);
        virtual_patch_ = compute_program("receive.comp (virtual, patch shot)", shaders::receive_comp,
                                         tables + virtuals);
        virtual_point_ = compute_program("receive.comp (virtual, point shot)", shaders::receive_comp,
                                         tables + virtuals + point);
        patch_sums_ = compute_program("patch_sums.comp", shaders::patch_sums_comp, tables);
        reduce_ = compute_program("reduce.comp", shaders::reduce_comp);
        for (GlQuery& q : queries_) q = gen_query();
    }

    void begin_shot() {
        zero_buffer(seen_buf_);
        mark(0);
    }

    void mark(int k) { glQueryCounter(queries_[static_cast<std::size_t>(k)].get(), GL_TIMESTAMP); }

    /// Renders the scene stereographically from `eye` into item buffer k.
    void project(int k, const vec3& eye, const vec3& t, const vec3& b, const vec3& n) {
        const int res = options_.item_buffer_size;
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_[static_cast<std::size_t>(k)].get());
        glViewport(0, 0, res, res);
        const GLuint zero[4] = {0, 0, 0, 0};
        glClearBufferuiv(GL_COLOR, 0, zero);
        const float one = 1.0f;
        glClearBufferfv(GL_DEPTH, 0, &one);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_CULL_FACE);  // occluders block from both sides
        glEnable(GL_CLIP_DISTANCE0);
        const GLuint p = project_.get();
        glUseProgram(p);
        glUniform3fv(glGetUniformLocation(p, "u_eye"), 1, &eye.x);
        glUniform3fv(glGetUniformLocation(p, "u_t"), 1, &t.x);
        glUniform3fv(glGetUniformLocation(p, "u_b"), 1, &b.x);
        glUniform3fv(glGetUniformLocation(p, "u_n"), 1, &n.x);
        glUniform1f(glGetUniformLocation(p, "u_inv_diameter"), float(1.0 / diameter_));
        glUniform1f(glGetUniformLocation(p, "u_max_angle"), float(std::sqrt(8.0 / res)));
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, seen_buf_.get());
        glBindVertexArray(vao_.get());
        glPatchParameteri(GL_PATCH_VERTICES, 3);
        glDrawArrays(GL_PATCHES, 0, occluder_vertices_);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    }

    /// The radius of the sphere about a region's corner mean that holds its corners: whether
    /// the region is big enough, seen from a shooter, to be sure to cover an item-buffer pixel.
    static double region_radius(const mesh::SceneMesh& m, int region) {
        const std::vector<dvec3> corners = mesh::region_corners(m, region);
        dvec3 c(0.0);
        for (const dvec3& v : corners) c += v;
        c /= double(std::max<std::size_t>(corners.size(), 1));
        double radius = 0.0;
        for (const dvec3& v : corners) radius = std::max(radius, glm::length(v - c));
        return radius;
    }

    /// The source's candela table as floats: nC, nG, C angles, gamma angles, cd (c-major).
    void upload_table(const solver::PointSource& src) {
        std::vector<float> t{0.0f, 0.0f};
        if (src.photometry) {
            const scene::Photometry& ph = *src.photometry;
            t = {float(ph.c_deg.size()), float(ph.gamma_deg.size())};
            for (double c : ph.c_deg) t.push_back(float(c));
            for (double g : ph.gamma_deg) t.push_back(float(g));
            for (double v : ph.cd) t.push_back(float(v));
        }
        table_buf_ = buffer(t.data(), t.size() * sizeof(float));
    }

    void set_source_uniforms(GLuint p, const solver::PointSource& src) {
        glUniform1f(glGetUniformLocation(p, "u_intensity"), float(src.flux_lm / (4.0 * solver::kPi)));
        glUniform1i(glGetUniformLocation(p, "u_photometric"), src.photometry ? 1 : 0);
        const vec3 nadir(src.frame.nadir), c0(src.frame.c0), c90(src.frame.c90);
        glUniform3fv(glGetUniformLocation(p, "u_nadir"), 1, &nadir.x);
        glUniform3fv(glGetUniformLocation(p, "u_c0"), 1, &c0.x);
        glUniform3fv(glGetUniformLocation(p, "u_c90"), 1, &c90.x);
        glUniform1f(glGetUniformLocation(p, "u_scale"), float(src.intensity_scale));
    }

    void set_shooter_uniforms(GLuint p, const vec3& eye, const vec3& t, const vec3& b, const vec3& n,
                              const mesh::Patch* s, float dB) {
        glUniform1i(glGetUniformLocation(p, "u_shadows"), opt_.shadows ? 1 : 0);
        glUniform3fv(glGetUniformLocation(p, "u_eye"), 1, &eye.x);
        glUniform3fv(glGetUniformLocation(p, "u_t"), 1, &t.x);
        glUniform3fv(glGetUniformLocation(p, "u_b"), 1, &b.x);
        glUniform3fv(glGetUniformLocation(p, "u_n"), 1, &n.x);
        glUniform1f(glGetUniformLocation(p, "u_inv_diameter"), float(1.0 / diameter_));
        glUniform1i(glGetUniformLocation(p, "u_res"), options_.item_buffer_size);
        glUniform1f(glGetUniformLocation(p, "u_near_factor"), float(opt_.near_factor));
        if (s) {
            const vec3 p0(s->p[0]), p1(s->p[1]), p2(s->p[2]), c(s->centroid);
            glUniform3fv(glGetUniformLocation(p, "u_p0"), 1, &p0.x);
            glUniform3fv(glGetUniformLocation(p, "u_p1"), 1, &p1.x);
            glUniform3fv(glGetUniformLocation(p, "u_p2"), 1, &p2.x);
            glUniform3fv(glGetUniformLocation(p, "u_centroid"), 1, &c.x);
            glUniform1f(glGetUniformLocation(p, "u_area"), float(s->shape_area_m2));
            glUniform1f(glGetUniformLocation(p, "u_dB"), dB);
            // Pair culling: the shooter's row of the exchange table, where there is one.
            const bool culling = !exchange_->bits().empty();
            glUniform1ui(glGetUniformLocation(p, "u_exchange_row"),
                         culling ? static_cast<GLuint>(std::size_t(s->region) * exchange_->words_per_row())
                                 : 0u);
            glUniform1i(glGetUniformLocation(p, "u_exchange_on"), culling ? 1 : 0);
        }
    }

    /// Runs the texel programs (their uniforms set) over the texels of runs_, one dispatch per
    /// run (`front` for the runs marked so), then the virtual receivers.
    template <class SetVirtual>
    void run_receivers(GLuint clipping, GLuint front, GLuint virtual_program, SetVirtual&& set_virtual) {
        bind_common();
        for (const TexelRun& r : runs_) {
            const GLuint p = r.front ? front : clipping;
            glUseProgram(p);
            glUniform1ui(glGetUniformLocation(p, "u_first"), static_cast<GLuint>(r.first));
            glUniform1ui(glGetUniformLocation(p, "u_count"), static_cast<GLuint>(r.end - r.first));
            dispatch(r.end - r.first);
        }
        if (virtuals_ > 0) {
            glUseProgram(virtual_program);
            set_virtual(virtual_program);
            glUniform1ui(glGetUniformLocation(virtual_program, "u_count"),
                         static_cast<GLuint>(virtuals_));
            dispatch(virtuals_);
        }
        glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT |
                        GL_TEXTURE_FETCH_BARRIER_BIT);  // patch_sums reads the flux as a texture
    }

    /// What the receiving and summing passes read and write (the projection binds its own).
    void bind_common() {
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, flux_buf_.get());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, ranges_buf_.get());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, virtual_H_buf_.get());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 6, virtuals_buf_.get());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 7, sums_buf_.get());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 8, result_buf_.get());
        if (table_buf_) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 9, table_buf_.get());
        glBindImageTexture(0, atlas_tex_.get(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RG32F);
        glBindTextureUnit(2, item_[0].get());
        glBindTextureUnit(3, depth_[0].get());
        glBindTextureUnit(4, item_[1].get());
        glBindTextureUnit(5, depth_[1].get());
        glBindTextureUnit(6, texels_tbo_.get());
        glBindTextureUnit(7, charts_tbo_.get());
        glBindTextureUnit(8, seen_tbo_.get());
        glBindTextureUnit(9, exchange_tbo_.get());
        glBindTextureUnit(10, flux_tbo_.get());
    }

    /// Per-patch sums and the reduction; reads the 32-byte result back.
    void reduce() {
        bind_common();
        glUseProgram(patch_sums_.get());
        glUniform1ui(glGetUniformLocation(patch_sums_.get(), "u_patches"), static_cast<GLuint>(patches_));
        dispatch(patches_);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        glUseProgram(reduce_.get());
        glUniform1ui(glGetUniformLocation(reduce_.get(), "u_patches"), static_cast<GLuint>(patches_));
        glDispatchCompute(1, 1, 1);
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        glGetNamedBufferSubData(result_buf_.get(), 0, sizeof(GpuResult), &last_);
    }

    /// Reduces the shot (every texel's flux was written by the receiving pass) and adds its
    /// stage times.
    solver::ShotTally finish_shot(double shot_lm) {
        reduce();
        GLuint64 t[3] = {0, 0, 0};
        for (std::size_t k = 0; k < 3; ++k) glGetQueryObjectui64v(queries_[k].get(), GL_QUERY_RESULT, &t[k]);
        times_.projection += double(t[1] - t[0]) * 1e-9;
        times_.form_factor += double(t[2] - t[1]) * 1e-9;
        solver::ShotTally tally;
        tally.shot_lm = shot_lm;
        tally.arrived_lm = double(last_.arrived);
        tally.absorbed_lm = double(last_.absorbed);
        tally.reflected_lm = tally.arrived_lm - tally.absorbed_lm;
        return tally;
    }

    /// Unshot flux of one patch, read back (only when the caller shoots a patch other than
    /// the one the last reduction chose).
    double patch_flux(int patch) {
        float s[4];
        glGetNamedBufferSubData(sums_buf_.get(), static_cast<GLintptr>(patch) * 4 * sizeof(float),
                                4 * sizeof(float), s);
        return double(s[0]);
    }

    GlOptions options_;
    std::string device_;
    const mesh::SceneMesh* m_ = nullptr;
    solver::BackendOptions opt_;
    std::size_t texels_ = 0, virtuals_ = 0, patches_ = 0, regions_ = 0;
    double diameter_ = 1.0;
    double plane_tolerance_ = 0.0;  ///< upload()
    int atlas_w_ = 1, atlas_h_ = 1;
    std::vector<std::pair<int, int>> chart_corner_;
    std::shared_ptr<const solver::ExchangeTable> exchange_;
    std::vector<std::array<dvec3, 4>> patch_corners_;          ///< upload_patches()
    std::vector<TexelRun> runs_;                                ///< set_receiving_runs()
    GLsizei occluder_vertices_ = 0;
    GpuResult last_{};
    solver::StageTimes times_;

    // The GL objects, freed with the backend (its owner keeps the context current till then).
    // Built once:
    GlProgram project_, receive_patch_, receive_front_, receive_point_, virtual_patch_, virtual_point_,
        patch_sums_, reduce_;
    std::array<GlQuery, 3> queries_;
    // Per scene (upload()); the buffer textures, views of the buffers, follow them:
    GlBuffer charts_buf_, flux_buf_, virtual_H_buf_, virtuals_buf_, seen_buf_, result_buf_, vbo_, ids_vbo_,
        table_buf_, exchange_buf_;
    GlTexture charts_tbo_, seen_tbo_, exchange_tbo_, flux_tbo_;
    GlTexture atlas_tex_;
    std::array<GlTexture, 2> item_, depth_;
    std::array<GlFramebuffer, 2> fbo_;
    GlVertexArray vao_;
    // Per patching (upload_patches()):
    GlBuffer texels_buf_, ranges_buf_, sums_buf_;
    GlTexture texels_tbo_;
};

/// The backend owns its context: made before the GL objects and destroyed after them (backend_
/// goes first, while the context is still current).
class OwningGlBackend final : public solver::ShootingBackend {
public:
    explicit OwningGlBackend(const GlOptions& options)
        : context_(std::make_unique<EglContext>()), backend_(std::make_unique<GlBackend>(options)) {
        backend_->set_device(fmt::format("{} ({}, {})", gl_string(GL_RENDERER), gl_string(GL_VERSION),
                                         context_->platform()));
    }
    ~OwningGlBackend() override { backend_.reset(); }
    OwningGlBackend(const OwningGlBackend&) = delete;
    OwningGlBackend& operator=(const OwningGlBackend&) = delete;

    [[nodiscard]] std::string name() const override { return backend_->name(); }
    [[nodiscard]] std::string device() const override { return backend_->device(); }
    void upload(const mesh::SceneMesh& m, const mesh::VirtualReceivers& r, const solver::Band& b,
                const solver::BackendOptions& o) override {
        backend_->upload(m, r, b, o);
    }
    solver::ShotTally shoot_point(const solver::PointSource& s) override { return backend_->shoot_point(s); }
    std::pair<int, double> select_shooter() override { return backend_->select_shooter(); }
    solver::ShotTally shoot_patch(int p, double overshoot_lm) override {
        return backend_->shoot_patch(p, overshoot_lm);
    }
    [[nodiscard]] double unshot_lm() override { return backend_->unshot_lm(); }
    [[nodiscard]] double unshot_magnitude_lm() override { return backend_->unshot_magnitude_lm(); }
    void repatch(const mesh::SceneMesh& m, const solver::Band& b,
                 const std::vector<std::int32_t>& old_of) override {
        backend_->repatch(m, b, old_of);
    }
    void read_patch_unshot(std::vector<double>& flux) override { backend_->read_patch_unshot(flux); }
    void read_irradiance(std::vector<double>& h, std::vector<double>& v) override {
        backend_->read_irradiance(h, v);
    }
    [[nodiscard]] solver::StageTimes times() const override { return backend_->times(); }

private:
    std::unique_ptr<EglContext> context_;
    std::unique_ptr<GlBackend> backend_;
};

}  // namespace

GlInfo probe_gl() {
    EglContext ctx;
    return {ctx.platform(), gl_string(GL_VENDOR), gl_string(GL_RENDERER), gl_string(GL_VERSION)};
}

std::unique_ptr<solver::ShootingBackend> make_gl_backend(const GlOptions& options) {
    return std::make_unique<OwningGlBackend>(options);
}

std::vector<glm::vec4> evaluate_kernels(const std::vector<KernelProbe>& probes) {
    EglContext ctx;  // declared first: the GL objects below go before it
    const GlProgram program = compute_program("kernel_probe.comp", shaders::kernel_probe_comp);
    std::vector<float> in(20 * std::max<std::size_t>(probes.size(), 1), 0.0f);
    for (std::size_t k = 0; k < probes.size(); ++k) {
        const KernelProbe& p = probes[k];
        const glm::vec3 v[5] = {p.r, p.n, p.p[0], p.p[1], p.p[2]};
        for (int q = 0; q < 5; ++q) std::memcpy(&in[20 * k + 4 * q], &v[q].x, 3 * sizeof(float));
        in[20 * k + 19] = p.near_factor;
    }
    const GlBuffer input = create_buffer(), output = create_buffer();
    glNamedBufferStorage(input.get(), static_cast<GLsizeiptr>(in.size() * sizeof(float)), in.data(), 0);
    std::vector<glm::vec4> out(2 * probes.size());
    glNamedBufferStorage(output.get(), static_cast<GLsizeiptr>(std::max<std::size_t>(out.size(), 1) * 16),
                         nullptr, GL_DYNAMIC_STORAGE_BIT);
    glUseProgram(program.get());
    glUniform1ui(glGetUniformLocation(program.get(), "u_count"), static_cast<GLuint>(probes.size()));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, input.get());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, output.get());
    glDispatchCompute(static_cast<GLuint>((probes.size() + 63) / 64), 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    glGetNamedBufferSubData(output.get(), 0, static_cast<GLsizeiptr>(out.size() * 16), out.data());
    return out;
}

}  // namespace exitance::gpu
