#pragma once
// Conversions between ROS messages and engine types. No roscore needed: unit-tested directly.
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Wrench.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/ColorRGBA.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/Marker.h>

#include <string>

#include "mps_sim/core/material.hpp"
#include "mps_sim/core/pose.hpp"
#include "mps_sim/core/tool_set.hpp"
#include "mps_sim/core/world.hpp"
#include "mps_sim/io/particle_surface.hpp"

namespace mps_sim {

// Converts a pose message. Returns an empty string on success, else why it was rejected
// (NaN/Inf, zero quaternion). A non-unit quaternion is normalised.
std::string to_pose(const geometry_msgs::Pose& msg, mps::Pose& out);
geometry_msgs::Pose to_msg(const mps::Pose& pose);
geometry_msgs::Wrench to_msg(const mps::Wrench& wrench);

// Which particles a cloud holds: fluid (blood), fixed walls, tools, elastic solids (vessel).
enum class CloudKind { Fluid, Solid, Tools, Elastic };

// Fills a PointCloud2 (x, y, z float32 + per-kind fields, docs/ros.md) with the particles of kind.
void fill_cloud(const mps::World& world, CloudKind kind, sensor_msgs::PointCloud2& cloud);

// A display surface as a TRIANGLE_LIST marker (ns, id 0, ADD) in header's frame: three points per
// triangle, in its (outward, counter-clockwise) order, one colour, identity pose, scale 1. An
// empty mesh gives a DELETE marker, so RViz drops the last surface instead of showing a stale one.
visualization_msgs::Marker to_marker(const mps::SurfaceMesh& mesh, const std_msgs::Header& header,
                                     const std::string& ns, const std_msgs::ColorRGBA& colour);
// The colour a material's surface is shown in: fluids dark red (blood), elastic solids
// translucent pink (the vessel wall, so the blood shows through), walls and tools grey.
std_msgs::ColorRGBA surface_colour(const mps::Material& material);

}  // namespace mps_sim
