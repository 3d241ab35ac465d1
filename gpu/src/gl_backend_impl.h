#pragma once
/// The GL shooting backend's class (private to gpu/): gl_upload.cpp packs the scene into GL
/// tables and the atlas, gl_backend.cpp runs the shots on them. Needs a current context.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "exitance/gpu/gl_backend.h"
#include "exitance/solver/exchange.h"
#include "exitance/solver/virtual_shots.h"
#include "gl_objects.h"
#include "texel_runs.h"

namespace exitance::gpu {

/// One buffer-texture texel each (common.glsl, TABLES): a texel's cell is floor(u, v).
struct GpuTexel {
    float u, v, area;
    std::uint32_t chart_full;  ///< chart, and bit 31 set for a whole cell
};
struct GpuChart {
    float origin[3], radius;
    float du[3];
    std::uint32_t corner;  ///< its atlas corner, x | y << 16
    float dv[3];
    std::uint32_t region_back;  ///< its region, and bit 31 set for a back side
    float normal[3], rho;
};
/// What reduce.comp leaves for the host: 32 bytes per shot.
struct GpuResult {
    float max_flux;  ///< signed unshot flux of the patch with the largest magnitude
    std::uint32_t max_index;
    float arrived, absorbed, unshot, unshot_magnitude, pad[2];
};

/// The shooting backend in the context current on this thread: it must outlive every object
/// here (OwningGlBackend, in gl_backend.cpp, owns both and destroys this first).
class GlBackend final : public solver::ShootingBackend {
public:
    /// Builds the programs; the scene's objects come with upload().
    explicit GlBackend(const GlOptions& options);
    GlBackend(const GlBackend&) = delete;
    GlBackend& operator=(const GlBackend&) = delete;

    [[nodiscard]] std::string name() const override { return "gl"; }
    [[nodiscard]] std::string device() const override { return device_; }
    void upload(const mesh::SceneMesh& m, const mesh::VirtualReceivers& receivers,
                const solver::Band& band, const solver::BackendOptions& options) override;
    void repatch(const mesh::SceneMesh& m, const solver::Band& band,
                 const std::vector<std::int32_t>& old_of) override;
    solver::ShotTally shoot_point(const solver::PointSource& src) override;
    std::pair<PatchId, double> select_shooter() override;
    solver::ShotTally shoot_patch(PatchId patch, double overshoot_lm) override;
    solver::ShotTally shoot_glazing(const mesh::Patch& shooter, const solver::PointSource& through,
                                    double flux_lm) override;
    solver::ShotTally shoot_given(const std::vector<double>& texel_E,
                                  const std::vector<double>& virtual_E, double shot_lm) override;
    [[nodiscard]] double unshot_lm() override { return double(last_.unshot); }
    [[nodiscard]] double unshot_magnitude_lm() override { return double(last_.unshot_magnitude); }
    void read_patch_unshot(std::vector<double>& flux) override;
    void read_irradiance(std::vector<double>& texel_H, std::vector<double>& virtual_H) override;
    [[nodiscard]] solver::StageTimes times() const override { return times_; }

    void set_device(std::string d) { device_ = std::move(d); }

private:
    // gl_upload.cpp: the scene's tables.

    /// What depends on how texels group into patches: the per-texel table (chart, patch,
    /// centroid, area), the patch ranges, the per-patch sums, and per patch the corners of a
    /// parallelogram in its region's plane that holds every texel centroid of the patch (their
    /// extent in chart coordinates): a plane test on the four corners bounds the same test on
    /// each texel (set_receiving_runs).
    void upload_patches(const mesh::SceneMesh& m);
    /// The occluder triangles, non-indexed, with their region id per vertex.
    void upload_occluders(const mesh::SceneMesh& m);
    /// Shelf packing: charts sorted by height, placed left to right in rows of the page
    /// width (at least 2048, or the widest chart). Fills each chart's atlas corner.
    void pack_charts(const mesh::SceneMesh& m, std::vector<GpuChart>& charts);
    /// Where texel t lives in the atlas, as an index into a row-major page.
    [[nodiscard]] std::size_t atlas_index(std::size_t t) const;
    /// Item buffer k: region ids and depth, and the framebuffer that draws into them.
    void make_item_buffer(int k);
    /// The source's candela table as floats: nC, nG, C angles, gamma angles, cd (c-major).
    void upload_table(const solver::PointSource& src);
    /// A buffer of `bytes` (at least 16), filled from `data` where that is not null.
    static GlBuffer buffer(const void* data, std::size_t bytes);
    static void zero_buffer(const GlBuffer& b);

    // gl_backend.cpp: the shots.

    void build_programs();
    /// The receiving program of a shot kind used only by some cases (`define`, e.g.
    /// GLAZING_SHOT), built the first time it shoots.
    void build_shot_program(GlProgram& texels, const char* define, const char* what);
    /// The texels a shot from `shooter` can reach, as at most kRuns runs of consecutive texels
    /// in runs_. A patch is reached when it is the shooter (its unshot is cleared), or when
    /// its region can exchange with the shooter's, a texel centroid of it lies in front of the
    /// shooter's plane, and some of the shooter lies in front of its own plane. The receiving
    /// pass would give the others' texels nothing (its own tests, per texel, come to the same);
    /// it skips them, and their flux is cleared here. A run of patches with the whole shooter in
    /// front of their plane is marked to skip clipping. Where the reached patches make more
    /// runs, the narrowest gaps between runs are closed (their texels are tested one by one).
    void set_receiving_runs(const mesh::Patch& s, int shooter);
    void begin_shot();
    void mark(int k);
    /// Renders the scene stereographically from `eye` into item buffer k.
    void project(int k, const glm::vec3& eye, const glm::vec3& t, const glm::vec3& b,
                 const glm::vec3& n);
    void set_source_uniforms(GLuint p, const solver::PointSource& src);
    void set_shooter_uniforms(GLuint p, const glm::vec3& eye, const glm::vec3& t,
                              const glm::vec3& b, const glm::vec3& n, const mesh::Patch* s,
                              float dB);
    /// Runs the texel programs (their uniforms set) over the texels of runs_, one dispatch per
    /// run (`front` for the runs marked so).
    void run_receivers(GLuint clipping, GLuint front);
    /// What the receiving and summing passes read and write (the projection binds its own).
    void bind_common();
    /// Per-patch sums and the reduction; reads the 32-byte result back.
    void reduce();
    /// Reduces the shot (every texel's flux was written by the receiving pass) and adds its
    /// stage times.
    solver::ShotTally finish_shot(double shot_lm);
    /// Unshot flux of one patch, read back (only when the caller shoots a patch other than
    /// the one the last reduction chose).
    double patch_flux(int patch);

    GlOptions options_;
    std::string device_;
    const mesh::SceneMesh* m_ = nullptr;
    solver::BackendOptions opt_;
    std::size_t texels_ = 0, patches_ = 0, regions_ = 0;
    /// The grid points and sensors, on the host: rays see a shadow's edge at a point exactly.
    std::optional<solver::VirtualShots> virtuals_;
    double diameter_ = 1.0;
    double plane_tolerance_ = 0.0;  ///< upload()
    int atlas_w_ = 1, atlas_h_ = 1;
    std::vector<std::pair<int, int>> chart_corner_;
    std::shared_ptr<const solver::ExchangeTable> exchange_;
    std::vector<std::array<glm::dvec3, 4>> patch_corners_;  ///< upload_patches()
    std::vector<TexelRun> runs_;                            ///< set_receiving_runs()
    GLsizei occluder_vertices_ = 0;
    GpuResult last_{};
    solver::StageTimes times_;

    // The GL objects, freed with the backend (its owner keeps the context current till then).
    // Built once:
    GlProgram project_, receive_patch_, receive_front_, receive_point_, patch_sums_, reduce_;
    // Built at the first shot of their kind (openings, given irradiance; daylight only):
    GlProgram receive_glazing_, receive_given_;
    std::array<GlQuery, 3> queries_;
    // Per scene (upload()); the buffer textures, views of the buffers, follow them:
    GlBuffer charts_buf_, flux_buf_, seen_buf_, result_buf_, vbo_, ids_vbo_, table_buf_,
        exchange_buf_;
    GlTexture charts_tbo_, seen_tbo_, exchange_tbo_, flux_tbo_, planes_tbo_;
    GlBuffer planes_buf_;
    GlTexture atlas_tex_;
    std::array<GlTexture, 2> item_, depth_;
    std::array<GlFramebuffer, 2> fbo_;
    GlVertexArray vao_;
    // Per patching (upload_patches()):
    GlBuffer texels_buf_, ranges_buf_, sums_buf_;
    GlTexture texels_tbo_;
};

}  // namespace exitance::gpu
