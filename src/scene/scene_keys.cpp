#include "mps_sim/scene/scene_keys.hpp"

namespace mps {

bool is_geometry_shape(ShapeKind kind) {
  return kind == ShapeKind::Image || kind == ShapeKind::Mesh;
}

const KeyTable<SceneKeys>& scene_keys() {
  using S = SceneKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("scene", "The top level of a scene file.");
    k.text("name", &S::name, "the scene's name in outputs").default_is("the file name");
    k.choice("dimension", &S::dimension, {{"2", 2}, {"3", 3}}, "2D or 3D").required();
    k.number("spacing", &S::spacing, "m", Range::positive(), "l0, the initial particle distance")
        .required();
    k.number("duration", &S::duration, "s", Range::positive(), "simulated time of a run");
    k.other("domain", "mapping", "the particles' box, grown", "", "the simulated box (below)");
    k.other("kernel", "mapping", "", "", "radii of influence (below)");
    k.other("time_step", "mapping", "", "", "the time-step rule (below)");
    k.other("pressure", "mapping", "", "", "the pressure equation (below)");
    k.other("collision", "mapping", "", "", "particle collision (below)");
    k.other("shifting", "mapping", "", "", "particle shifting (below)");
    k.other("neighbors", "mapping", "", "", "neighbour lists (below)");
    k.other("stability", "mapping", "", "", "rollback bounds (below)");
    k.other("materials", "mapping of name to material", "required", "", "the materials (below)");
    k.other("bodies", "list of mappings", "required", "", "the bodies (below)");
    k.other("tools", "list of mappings", "none", "", "kinematic tools (below)");
    k.other("effects", "list of mappings", "none", "", "the effects, each by `type` (below)");
    k.other("probes", "list of mappings", "none", "", "probe CSV columns, each by `type` (below)");
    k.other("output", "mapping", "", "", "files of a run (below)");
    k.other("limits", "mapping", "", "", "resource limits (below)");
    return k;
  }();
  return keys;
}

const KeyTable<Material>& material_keys() {
  using S = Material;
  const auto has_mass = [](const S& m) {
    return m.behaviour == Behaviour::Fluid || m.behaviour == Behaviour::ElasticSolid;
  };
  const auto elastic = [](const S& m) { return m.behaviour == Behaviour::ElasticSolid; };
  static const KeyTable<S> keys = [&] {
    KeyTable<S> k("materials.<name>", "A material: what its particles are and how they behave.");
    k.choice("behaviour", &S::behaviour,
             {{"fluid", Behaviour::Fluid},
              {"elastic_solid", Behaviour::ElasticSolid},
              {"fixed_wall", Behaviour::FixedWall},
              {"kinematic_tool", Behaviour::KinematicTool}},
             "fluid (Eq. 15), elastic solid (Eq. 40-41), fixed wall, or a tool's material")
        .required();
    k.number("density", &S::density, "kg/m^3", Range::positive(), "rho0")
        .required_if(has_mass, "behaviour: fluid or elastic_solid");
    k.number("viscosity", &S::viscosity, "m^2/s", Range::at_least(0.0),
             "kinematic viscosity nu (the viscosity effect)");
    k.vector("wall_velocity", &S::wall_velocity, "m/s", "a fixed wall's sliding velocity");
    k.number("youngs_modulus", &S::youngs_modulus, "Pa", Range::positive(), "E")
        .required()
        .when(elastic, "behaviour: elastic_solid");
    k.number("poisson_ratio", &S::poisson_ratio, "",
             Range::open(-1.0, 0.5).because("0.5 is incompressible and has no finite Lame lambda"),
             "Poisson's ratio")
        .required()
        .when(elastic, "behaviour: elastic_solid");
    return k;
  }();
  return keys;
}

const KeyTable<ShapeKeys>& shape_keys() {
  using S = ShapeKeys;
  using K = ShapeKind;
  const auto is = [](std::initializer_list<K> kinds) {
    return [v = std::vector<K>(kinds)](const S& s) {
      return s.shape && std::find(v.begin(), v.end(), *s.shape) != v.end();
    };
  };
  static const KeyTable<S> keys = [&] {
    KeyTable<S> k("shape",
                  "The shape of a body or a tool; only the keys of the chosen shape may be given.");
    k.choice("shape", &S::shape,
             {{"box", K::Box},
              {"disc", K::Disc},
              {"sphere", K::Sphere},
              {"cylinder", K::Cylinder},
              {"tube", K::Tube},
              {"image", K::Image},
              {"mesh", K::Mesh}},
             "box; disc (2D) or sphere; cylinder or tube (3D, a tube is hollow); a segmented "
             "volume (image: NIfTI) or a triangle mesh (STL, OBJ, PLY), 3D")
        .default_is("required (a tool: unless urdf)");
    k.vector("min", &S::min, "m", "lowest corner").required().when(is({K::Box}), "shape: box");
    k.vector("max", &S::max, "m", "highest corner").required().when(is({K::Box}), "shape: box");
    k.vector("center", &S::center, "m", "centre")
        .required()
        .when(is({K::Disc, K::Sphere}), "shape: disc or sphere");
    k.number("radius", &S::radius, "m", Range::positive(), "radius")
        .required()
        .when(is({K::Disc, K::Sphere, K::Cylinder, K::Tube}),
              "shape: disc, sphere, cylinder or tube");
    k.vector("base", &S::base, "m", "centre of the first end")
        .required()
        .when(is({K::Cylinder, K::Tube}), "shape: cylinder or tube");
    k.vector("axis", &S::axis, "", "direction (any length but zero)")
        .required()
        .when(is({K::Cylinder, K::Tube}), "shape: cylinder or tube");
    k.number("length", &S::length, "m", Range::positive(), "along the axis")
        .required()
        .when(is({K::Cylinder, K::Tube}), "shape: cylinder or tube");
    k.flag("open_ends", &S::open_ends, "no end caps")
        .when(is({K::Cylinder, K::Tube}), "shape: cylinder or tube");
    k.text("file", &S::file, "the file, relative to the scene file")
        .required()
        .when(is({K::Image, K::Mesh}), "shape: image or mesh");
    k.integer("label", &S::label, Range::any(), "the segmentation label of the shape")
        .default_is("every non-zero voxel")
        .when(is({K::Image}), "shape: image");
    k.number("scale", &S::scale, "m per file unit", Range::positive(), "the file's unit")
        .default_is("image: the file's units; mesh: 1")
        .when(is({K::Image, K::Mesh}), "shape: image or mesh");
    k.number("voxel_size", &S::voxel_size, "m", Range::positive(), "the voxel edge")
        .default_is("the file's")
        .when(is({K::Image}), "shape: image");
    k.number("offset", &S::offset, "m", Range::any(), "the surface moved outwards by this")
        .when(is({K::Image, K::Mesh}), "shape: image or mesh");
    k.other("clip", "mapping {min, max}", "none", "m", "only the part inside this box (3D)")
        .when(is({K::Image, K::Mesh}), "shape: image or mesh");
    k.vector("position", &S::position, "m", "where the file's origin is placed")
        .when(is({K::Image, K::Mesh}), "shape: image or mesh");
    return k;
  }();
  return keys;
}

const KeyTable<BodyKeys>& body_keys() {
  using S = BodyKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("bodies[]",
                  "A body: a shape filled with particles on the lattice (points at (i + 1/2) l0) "
                  "of a material. A fixed wall lines the outside of its shape with wall and dummy "
                  "layers; points taken by an earlier body are skipped.");
    k.text("name", &S::name, "for the reader");
    k.other("material", "name", "required", "", "its material (not a kinematic_tool)");
    k.nest(&S::shape, shape_keys(), "its shape (Shapes, below)");
    k.other("open", "list of faces such as [+y]", "none", "", "faces a box wall leaves open")
        .when([](const S& s) { return s.shape.shape == ShapeKind::Box; }, "shape: box");
    k.choice("fill", &S::fill,
             {{"filled", Fill::Filled}, {"hollow", Fill::Hollow}, {"block", Fill::Block}},
             "the whole shape, a shell of thickness, or (fixed walls) wall particles filling "
             "the shape")
        .default_is("hollow for a tube, else filled");
    k.number("thickness", &S::thickness, "m", Range::positive(), "of a hollow body's shell")
        .default_is("required with fill: hollow (not walls)");
    k.integer("layers", &S::layers, Range::at_least(1), "wall layers");
    k.integer("dummy_layers", &S::dummy_layers, Range::at_least(0), "dummy layers behind them");
    k.vector("velocity", &S::velocity, "m/s", "initial velocity (walls: wall_velocity)");
    k.flag("active", &S::active, "false leaves the body out (a scene variant)");
    k.number("jitter", &S::jitter, "l0", Range::closed(0.0, 0.25),
             "random displacement of each particle, at most this per axis (fluid, elastic)");
    k.integer("jitter_seed", &S::jitter_seed, Range::at_least(0), "which random displacements")
        .when([](const S& s) { return s.jitter > 0.0; }, "a body with jitter");
    return k;
  }();
  return keys;
}

const KeyTable<ToolKeys>& tool_keys() {
  using S = ToolKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("tools[]",
                  "A kinematic tool: a filled shape in the tool frame (outer layers wall "
                  "particles, the core dummy), moved by its pose, its trajectory or (ROS) tf.");
    k.text("name", &S::name, "the tool's name (probes, ROS)").required();
    k.text("frame", &S::frame, "its tf frame").default_is("the name");
    k.other("material", "name", "required", "", "a kinematic_tool material");
    k.nest(&S::shape, shape_keys(), "its shape (Shapes, below)");
    k.integer("layers", &S::layers, Range::at_least(1), "wall layers (deeper: dummy)");
    k.other("pose", "mapping", "the origin", "", "the pose at t = 0 (below)");
    k.other("trajectory", "list of mappings", "none", "",
            "keyframes {t, position, orientation or angle}, interpolated");
    k.number("max_speed", &S::max_speed, "m/s", Range::positive(),
             "a pose jump faster than this is followed at this speed");
    k.other("urdf", "mapping {file, link}", "none", "", "the shape of a URDF link's collision");
    return k;
  }();
  return keys;
}

const KeyTable<PoseKeys>& pose_keys() {
  using S = PoseKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("tools[].pose, tools[].trajectory[]", "A pose, and a keyframe's time.");
    k.number("t", &S::t, "s", Range::any(), "a keyframe's time (increasing)")
        .default_is("required in a trajectory");
    k.vector("position", &S::position, "m", "the tool frame's origin");
    k.other("orientation", "[x, y, z, w]", "identity", "", "3D: a quaternion (normalised)");
    k.number("angle", &S::angle, "rad", Range::any(), "2D: rotation about z");
    return k;
  }();
  return keys;
}

const KeyTable<UrdfKeys>& urdf_keys() {
  using S = UrdfKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("tools[].urdf", "A tool shape from a URDF link's collision geometry.");
    k.text("file", &S::file, "the URDF, relative to the scene file")
        .default_is("required unless the ROS node gives robot_description");
    k.text("link", &S::link, "the link").required();
    return k;
  }();
  return keys;
}

const KeyTable<BoxKeys>& clip_keys() {
  using S = BoxKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("clip", "A box that an image or mesh shape is cut to.");
    k.vector("min", &S::min, "m", "lowest corner").required();
    k.vector("max", &S::max, "m", "highest corner").required();
    return k;
  }();
  return keys;
}

const KeyTable<BoxKeys>& domain_keys() {
  using S = BoxKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("domain",
                  "The simulated box (needed for periodic axes). Without it: the particles' "
                  "bounding box grown by three times its size, and against gravity by the highest "
                  "jet max_speed allows; a particle beyond it is removed with an event.");
    k.vector("min", &S::min, "m", "lowest corner").required();
    k.vector("max", &S::max, "m", "highest corner").required();
    k.other("periodic", "list of axes such as [x]", "none", "", "axes that wrap around");
    return k;
  }();
  return keys;
}

const KeyTable<LimitsKeys>& limits_keys() {
  using S = LimitsKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("limits", "A scene estimated to need more memory is refused before it is built.");
    k.number("max_memory_gb", &S::max_memory_gb, "GiB", Range::positive(), "the memory allowed")
        .default_is("80 % of the available memory");
    return k;
  }();
  return keys;
}

const KeyTable<OutputSettings>& output_keys() {
  using S = OutputSettings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("output", "What a run writes (mps_run --out).");
    k.number("frame_interval", &S::frame_interval, "s", Range::positive(),
             "simulated time between VTU frames");
    k.flag("vtu", &S::vtu, "write VTU frames");
    k.integer("probe_every", &S::probe_every, Range::at_least(1), "steps between probe rows");
    k.other("surface", "true, false or mapping", "false", "",
            "display surfaces with the frames (below)");
    return k;
  }();
  return keys;
}

const KeyTable<SurfaceSettings>& surface_keys() {
  using S = SurfaceSettings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("output.surface",
                  "Display surfaces (OpenVDB) of materials, one per material and frame; "
                  "`surface: true` is a mapping with every default.");
    k.flag("enabled", &S::enabled, "write them").default_is("true");
    k.other("materials", "list of names", "the fluids, else the elastic solids", "",
            "the materials to mesh");
    k.number("voxel_size", &S::voxel_size, "l0",
             Range::at_least(0.1).because("finer costs memory as 1/size^2"),
             "level-set voxel edge");
    k.number("radius", &S::radius, "l0", Range::positive(),
             "each particle's ball (at least 1.5 voxel sizes)");
    k.integer("smoothing", &S::smoothing, Range::closed(0.0, 20.0), "mean-curvature flow steps");
    k.number("offset", &S::offset, "l0", Range::any(),
             "the surface moved inwards after smoothing (within 1.5 voxel sizes)");
    k.number("adaptivity", &S::adaptivity, "", Range::closed(0.0, 1.0),
             "mesh adaptivity (0: uniform triangles)");
    return k;
  }();
  return keys;
}

const KeyTable<EffectItemKeys>& effect_item_keys() {
  using S = EffectItemKeys;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("effects[]",
                  "Each item names an effect by `type` and gives its keys (below). Only listed "
                  "effects are built; they run in the registry's order, whatever the list's.");
    k.text("type", &S::type, "the effect").required();
    k.flag("active", &S::active, "false leaves the effect out (a scene variant)");
    return k;
  }();
  return keys;
}

}  // namespace mps
