#pragma once
/// The effect planner (DESIGN.md §8): which effects a scene needs, each with a reason.

#include <string>

#include "exitance/mesh/scene_mesh.h"
#include "exitance/scene/case.h"
#include "exitance/solver/enclosure.h"

namespace exitance::solver {

struct EffectDecision {
    bool on = false;
    std::string why;
};

struct EffectPlan {
    EffectDecision direct, shadows, interreflection, thermal;
    /// Probed when the thermal band runs: whether radiation can leave the scene.
    Enclosure enclosure;
};

/// Decides each effect from the scene unless [effects] forces it. Throws scene::InputError
/// where the thermal band would be ill-posed: a closed scene with no fixed temperature.
EffectPlan plan_effects(const scene::Case& c, const mesh::SceneMesh& m);

}  // namespace exitance::solver
