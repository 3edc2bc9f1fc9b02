#include "game/app/site_assets.h"

#include "game/app/commands.h"

namespace rhp::app {

Expected<SiteModels> load_site_models() {
  auto behavior = behavior::load_behavior_model(asset_dir() + "/behavior/default.json");
  if (!behavior.ok()) return behavior.error();
  return load_site_models(std::make_shared<const behavior::BehaviorModel>(std::move(behavior).value()));
}

Expected<SiteModels> load_site_models(std::shared_ptr<const behavior::BehaviorModel> behavior) {
  SiteModels models;
  models.behavior = std::move(behavior);
  auto motion = motion::load_motion_model(asset_dir() + "/motion/humanoid.json", *models.behavior);
  if (!motion.ok()) return motion.error();
  models.humanoid_motion = std::make_shared<const motion::MotionModel>(std::move(motion).value());
  return models;
}

Expected<game::present::PackLibrary> load_pack_library(const SiteModels& models) {
  return game::present::PackLibrary::load(asset_dir() + "/avatars", models.pack_context());
}

}  // namespace rhp::app
