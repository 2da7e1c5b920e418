#pragma once
// The ROS wrapper around the engine: tool poses in (PoseStamped topics or tf), clouds, display
// surfaces (visualization_msgs/Marker on surface/<material>, built only for subscribers), wrenches,
// bleeding events, status and diagnostics out; services ~reset, ~pause and ~cut (the vessel wall,
// applied before the next step). One class for the node and the nodelet.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <std_msgs/ColorRGBA.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <string>
#include <vector>

#include "mps_sim/Cut.h"
#include "mps_sim/app/session.hpp"
#include "mps_sim/io/particle_surface.hpp"

namespace mps_sim {

class SimNode {
 public:
  // Reads parameters from private_nh and loads the scene; throws std::runtime_error with a
  // one-line message naming the parameter or file when the configuration is unusable.
  SimNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  struct ToolIo {
    ros::Subscriber pose_sub;
    ros::Publisher wrench_pub;
    double last_stamp = -1e300;  // sim time of the newest accepted pose
    bool has_pose = false;
  };
  struct SurfaceIo {
    std::string material;
    mps::Index index = -1;  // into World::materials
    std_msgs::ColorRGBA colour;
    ros::Publisher pub;  // surface/<material>
  };

  void read_parameters();
  void start_session();
  void start_surfaces();
  void on_pose(int tool, const geometry_msgs::PoseStampedConstPtr& msg);
  void accept_pose(int tool, const ros::Time& stamp, const geometry_msgs::Pose& pose);
  void on_step_timer(const ros::WallTimerEvent& event);
  void on_status_timer(const ros::WallTimerEvent& event);
  void poll_tf();
  void advance_lockstep();
  void advance(double target, int max_steps);
  void publish_step_outputs();
  void publish_wrenches();
  void publish_clouds();
  void publish_surfaces();
  void publish_events();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  bool on_reset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool on_pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool on_cut(mps_sim::Cut::Request& req, mps_sim::Cut::Response& res);
  void warn(const std::string& what);
  double sim_time_of(const ros::Time& stamp);

  ros::NodeHandle nh_, pnh_;
  // parameters
  std::string scene_file_, mode_, pose_source_, world_frame_, robot_description_param_;
  std::vector<std::string> overrides_;
  std::vector<std::string> surface_materials_;  // ~surface_materials (empty: the scene's)
  double rate_ = 100.0, cloud_rate_ = 20.0, status_rate_ = 10.0;
  int max_substeps_ = 200;
  double delay_ = 0.1;         // s the realtime simulation runs behind ROS time
  double step_budget_ = 0.05;  // s of wall time one timer tick or pose may spend stepping

  std::unique_ptr<mps::Session> session_;
  std::vector<ToolIo> tools_;
  std::vector<SurfaceIo> surfaces_;
  std::unique_ptr<mps::ParticleSurface> surface_;  // built with the session, used on subscription
  ros::Publisher fluid_cloud_pub_, solid_cloud_pub_, elastic_cloud_pub_, tool_cloud_pub_,
      status_pub_, bleeding_pub_, event_pub_;
  ros::ServiceServer reset_srv_, pause_srv_, cut_srv_;
  // A wall timer: with use_sim_time it keeps stepping while /clock is paused or has stopped (a
  // bag at its end), so a simulation behind ROS time catches up instead of freezing there.
  ros::WallTimer step_timer_;
  ros::WallTimer status_timer_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  diagnostic_updater::Updater diagnostics_;

  // time keeping: sim time = (stamp - origin) in seconds
  bool have_origin_ = false;
  ros::Time origin_;
  bool paused_ = false;
  // statistics for status
  mps::AdvanceResult last_advance_;
  unsigned substeps_since_status_ = 0;
  double sim_time_at_status_ = 0.0;
  ros::WallTime wall_at_status_;
  ros::WallTime last_cloud_;
  double lag_ = 0.0;
  unsigned total_rollbacks_ = 0;
  std::size_t events_published_ = 0;
  std::uint64_t bleeding_sequence_ = 0;
  std::string last_warning_;
};

}  // namespace mps_sim
