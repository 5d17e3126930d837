#include "aspace/monitor/ModelView.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "aspace/analysis/BodyModel.h"
#include "aspace/analysis/OnlineModel.h"

namespace aspace::monitor {

using nlohmann::json;

namespace {
double rounded(double x) { return std::round(x * 1000.0) / 1000.0; }

json firstCoordinates(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json out = json::array();
  for (int k = 0; k < std::min<int>(3, static_cast<int>(v.size())); ++k) out.push_back(rounded(v[k]));
  return out;
}
}  // namespace

std::string ModelView::json(const analysis::ActionModel& model, const std::string& file, int manifold_points) {
  nlohmann::json keyframes = nlohmann::json::array();
  for (std::size_t k = 0; k < model.keyFrames.size(); ++k) {
    const auto& kf = model.keyFrames[k];
    keyframes.push_back({{"index", k}, {"phase", rounded(kf.p)}, {"percent", rounded(kf.gaitCyclePercent)},
                         {"coords", firstCoordinates(kf.coords)}});
  }
  nlohmann::json manifold = nlohmann::json::array();
  const auto rows = static_cast<int>(model.meanManifold.rows());
  const int step = std::max(1, rows / std::max(1, manifold_points));
  for (int i = 0; i < rows; i += step) manifold.push_back(firstCoordinates(model.meanManifold.row(i).transpose()));
  nlohmann::json limbs = nlohmann::json::array();
  for (int limb : analysis::BodyModel::limbsOf(analysis::postureVariantOf(model.variant)))
    limbs.push_back(std::string(analysis::BodyModel::limbs()[static_cast<std::size_t>(limb)].name));
  return nlohmann::json{{"loaded", true},         {"file", file},           {"variant", model.variant},
                        {"m", model.m},           {"keyframes", keyframes}, {"manifold", manifold},
                        {"limbs", limbs},         {"strides", model.stridesUsed}}
      .dump();
}

std::string ModelView::none() { return R"({"loaded":false})"; }

std::string ModelView::body() {
  nlohmann::json joints = nlohmann::json::array(), bones = nlohmann::json::array();
  for (int j = 0; j < analysis::kJointCount; ++j) joints.push_back(std::string(analysis::jointName(j)));
  for (const auto& limb : analysis::BodyModel::limbs()) bones.push_back({analysis::index(limb.from), analysis::index(limb.to)});
  return nlohmann::json{{"joints", joints}, {"bones", bones}}.dump();
}

}  // namespace aspace::monitor
