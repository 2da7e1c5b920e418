#pragma once
// A test-side client of mps_sim_node (rostest): publishes probe poses, collects wrenches, status
// and clouds, and waits (on the wall clock, spinning) for conditions. Single-threaded: every wait
// spins the global callback queue.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "mps_sim/SimStatus.h"

namespace mps_test {

// Stamps of the test trajectories: T0 + t (T0 as in scripts/data/make_trajectory_bags.py).
inline ros::Time stamp_at(double t) {
  return ros::Time(100.0) + ros::Duration(t);
}

// Probe trajectory of the tool_press_2d bags: approach 0.20 -> 0.16 (0-0.3 s), press -> 0.08
// (0.3-0.7 s), hold (0.7-1.0 s), release -> 0.20 (1.0-1.4 s), rest (1.4-1.6 s).
inline double press_y(double t) {
  const double keys[][2] = {{0.0, 0.20}, {0.3, 0.16}, {0.7, 0.08},
                            {1.0, 0.08}, {1.4, 0.20}, {1.6, 0.20}};
  for (int k = 0; k + 1 < 6; ++k) {
    if (t <= keys[k + 1][0] + 1e-12) {
      const double s =
          std::max(0.0, std::min(1.0, (t - keys[k][0]) / (keys[k + 1][0] - keys[k][0])));
      return keys[k][1] + s * (keys[k + 1][1] - keys[k][1]);
    }
  }
  return 0.20;
}

struct Sample {
  double t;                      // sim time of the wrench (stamp - T0)
  geometry_msgs::Wrench wrench;  // on the probe, probe frame
};

class NodeClient {
 public:
  NodeClient()
      : pose_pub_(nh_.advertise<geometry_msgs::PoseStamped>("tools/probe/pose", 1000)),
        wrench_sub_(nh_.subscribe("tools/probe/wrench", 1000, &NodeClient::on_wrench, this)),
        status_sub_(nh_.subscribe("status", 100, &NodeClient::on_status, this)) {}

  // Spins until cond() holds or timeout (wall seconds) passes. Returns cond().
  bool wait_for(const std::function<bool()>& cond, double timeout) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::ok() && !cond() && ros::WallTime::now() < end) {
      ros::spinOnce();
      ros::WallDuration(0.002).sleep();
    }
    ros::spinOnce();
    return cond();
  }

  // Waits until the node subscribes to the poses, publishes wrenches to us and sends status.
  bool connect(double timeout = 60.0) {
    statuses_.clear();
    return wait_for(
        [&] {
          return pose_pub_.getNumSubscribers() > 0 && wrench_sub_.getNumPublishers() > 0 &&
                 !statuses_.empty();
        },
        timeout);
  }

  void publish(double t, double x, double y, const std::string& frame = "world", double qw = 1.0,
               double qz = 0.0) {
    geometry_msgs::PoseStamped m;
    m.header.stamp = stamp_at(t);
    m.header.frame_id = frame;
    m.pose.position.x = x;
    m.pose.position.y = y;
    m.pose.orientation.z = qz;
    m.pose.orientation.w = qw;
    publish(m);
  }
  void publish(const geometry_msgs::PoseStamped& m) {
    mark_ = samples_.size();
    pose_pub_.publish(m);
  }

  // Lock-step: waits until the node has published, since the last publish(), the wrench of sim
  // time t (stamp T0 + t).
  bool wait_for_wrench_at(double t, double timeout = 60.0) {
    return wait_for([&] { return samples_.size() > mark_ && samples_.back().t >= t - 1e-6; },
                    timeout);
  }

  // Waits for a status published after now whose last_warning contains what.
  bool wait_for_warning(const std::string& what, double timeout = 10.0) {
    statuses_.clear();
    return wait_for(
        [&] {
          return !statuses_.empty() &&
                 statuses_.back().last_warning.find(what) != std::string::npos;
        },
        timeout);
  }

  // Waits for n status messages from now.
  bool wait_for_statuses(std::size_t n, double timeout = 10.0) {
    statuses_.clear();
    return wait_for([&] { return statuses_.size() >= n; }, timeout);
  }

  std::vector<Sample>& samples() { return samples_; }
  void clear_samples() {
    samples_.clear();
    mark_ = 0;
  }
  std::vector<mps_sim::SimStatus>& statuses() { return statuses_; }
  ros::NodeHandle& nh() { return nh_; }

 private:
  void on_wrench(const geometry_msgs::WrenchStamped& m) {
    samples_.push_back({(m.header.stamp - stamp_at(0.0)).toSec(), m.wrench});
  }
  void on_status(const mps_sim::SimStatus& s) { statuses_.push_back(s); }

  ros::NodeHandle nh_;
  ros::Publisher pose_pub_;
  ros::Subscriber wrench_sub_, status_sub_;
  std::vector<Sample> samples_;
  std::size_t mark_ = 0;  // samples_.size() at the last publish()
  std::vector<mps_sim::SimStatus> statuses_;
};

inline bool finite(const geometry_msgs::Wrench& w) {
  return std::isfinite(w.force.x) && std::isfinite(w.force.y) && std::isfinite(w.force.z) &&
         std::isfinite(w.torque.x) && std::isfinite(w.torque.y) && std::isfinite(w.torque.z);
}

}  // namespace mps_test
