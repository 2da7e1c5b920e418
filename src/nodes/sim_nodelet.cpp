// The same wrapper as a nodelet: mps_sim/SimNodelet.
#include <nodelet/nodelet.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "mps_sim/ros/sim_node.hpp"

namespace mps_sim {

class SimNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<SimNode>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL_STREAM("mps_sim: " << e.what());
    }
  }
  std::unique_ptr<SimNode> node_;
};

}  // namespace mps_sim

PLUGINLIB_EXPORT_CLASS(mps_sim::SimNodelet, nodelet::Nodelet)
