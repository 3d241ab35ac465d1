#pragma once
/// The effect planner (DESIGN.md §8): which effects a scene needs, each with a reason.

#include <string>

#include "exitance/mesh/scene_mesh.h"
#include "exitance/scene/case.h"

namespace exitance::solver {

struct EffectDecision {
    bool on = false;
    std::string why;
};

struct EffectPlan {
    EffectDecision direct, shadows, interreflection, thermal;
};

/// Decides each effect from the scene unless [effects] forces it.
EffectPlan plan_effects(const scene::Case& c, const mesh::SceneMesh& m);

}  // namespace exitance::solver
