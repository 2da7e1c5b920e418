#pragma once
// Tool geometry from a URDF (urdfdom): the collision shapes of one link (box, cylinder, sphere),
// each at its collision origin, as one shape in the link frame. Mesh collisions need the mesh
// loader (a later step) and are refused with a message naming the link.
#include <memory>
#include <string>

#include "mps_sim/scene/shapes.hpp"

namespace mps {

// urdf_xml: the URDF text; source: its file name (or parameter name) for error messages.
// Throws SceneError naming the source and link.
std::unique_ptr<Shape> urdf_link_shape(const std::string& urdf_xml, const std::string& link,
                                       const std::string& source);

}  // namespace mps
