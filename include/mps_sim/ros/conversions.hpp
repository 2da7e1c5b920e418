#pragma once
// Conversions between ROS messages and engine types. No roscore needed: unit-tested directly.
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Wrench.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>

#include "mps_sim/sim/pose.hpp"
#include "mps_sim/sim/tool_set.hpp"
#include "mps_sim/sim/world.hpp"

namespace mps_sim {

// Converts a pose message. Returns an empty string on success, else why it was rejected
// (NaN/Inf, zero quaternion). A non-unit quaternion is normalised.
std::string to_pose(const geometry_msgs::Pose& msg, mps::Pose& out);
geometry_msgs::Pose to_msg(const mps::Pose& pose);
geometry_msgs::Wrench to_msg(const mps::Wrench& wrench);

// Which particles a cloud holds: fluid (blood), fixed walls, tools, elastic solids (vessel).
enum class CloudKind { Fluid, Solid, Tools, Elastic };

// Fills a PointCloud2 (x, y, z float32 + per-kind fields, see README) with the particles of kind.
void fill_cloud(const mps::World& world, CloudKind kind, sensor_msgs::PointCloud2& cloud);

}  // namespace mps_sim
