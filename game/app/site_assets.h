// game::app — the models every avatar of a site is checked against and the
// site's pack library, loaded from the asset folder (asset_dir()).
#pragma once

#include <memory>
#include <string>

#include "game/present/avatar_pack.h"
#include "rhp/behavior/behavior_model.h"
#include "rhp/core/expected.h"
#include "rhp/motion/motion_model.h"

namespace rhp::app {

struct SiteModels {
  std::shared_ptr<const behavior::BehaviorModel> behavior;
  std::shared_ptr<const motion::MotionModel> humanoid_motion;

  game::present::PackContext pack_context() const { return {behavior.get(), humanoid_motion}; }
};

// assets/behavior/default.json and assets/motion/humanoid.json.
Expected<SiteModels> load_site_models();
// The same with another behavior model (a scenario's choice): the shared
// humanoid motion model is checked against it again.
Expected<SiteModels> load_site_models(std::shared_ptr<const behavior::BehaviorModel> behavior);
// Every pack in assets/avatars/ (bad ones reported in refused()).
Expected<game::present::PackLibrary> load_pack_library(const SiteModels& models);

}  // namespace rhp::app
