#include "mps_sim/scene/urdf_tool.hpp"

#include <urdf_parser/urdf_parser.h>

#include <vector>

#include "mps_sim/scene/scene_error.hpp"

namespace mps {

std::unique_ptr<Shape> urdf_link_shape(const std::string& urdf_xml, const std::string& link_name,
                                       const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw SceneError(source + ": not a valid URDF (urdfdom could not parse it)");
  const urdf::LinkConstSharedPtr link = model->getLink(link_name);
  if (!link)
    throw SceneError(source + ": no link '" + link_name + "' in robot '" + model->getName() + "'");
  std::vector<urdf::CollisionSharedPtr> collisions = link->collision_array;
  if (collisions.empty() && link->collision) collisions.push_back(link->collision);
  if (collisions.empty())
    throw SceneError(source + ": link '" + link_name + "' has no collision shape");
  std::vector<std::unique_ptr<Shape>> parts;
  for (const auto& c : collisions) {
    if (!c->geometry) continue;
    std::unique_ptr<Shape> local;
    switch (c->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        const Vec3 half(b.dim.x / 2, b.dim.y / 2, b.dim.z / 2);
        local = std::make_unique<BoxShape>(-half, half, 3);
        break;
      }
      case urdf::Geometry::CYLINDER: {  // URDF cylinders are centred, along z
        const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
        local = std::make_unique<CylinderShape>(Vec3(0, 0, -cy.length / 2), Vec3::UnitZ(),
                                                cy.radius, cy.length, false);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sp = static_cast<const urdf::Sphere&>(*c->geometry);
        local = std::make_unique<SphereShape>(Vec3::Zero(), sp.radius, 3);
        break;
      }
      default:
        throw SceneError(source + ": link '" + link_name +
                         "': mesh collision shapes are not supported yet (use box, cylinder or "
                         "sphere)");
    }
    const auto& o = c->origin;
    double qx, qy, qz, qw;
    o.rotation.getQuaternion(qx, qy, qz, qw);
    parts.push_back(std::make_unique<PlacedShape>(std::move(local),
                                                  Vec3(o.position.x, o.position.y, o.position.z),
                                                  Eigen::Quaterniond(qw, qx, qy, qz)));
  }
  if (parts.empty())
    throw SceneError(source + ": link '" + link_name + "' has no collision geometry");
  return std::make_unique<UnionShape>(std::move(parts));
}

}  // namespace mps
