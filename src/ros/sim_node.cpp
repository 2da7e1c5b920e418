#include "mps_sim/ros/sim_node.hpp"

#include <geometry_msgs/WrenchStamped.h>
#include <ros/names.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/Marker.h>

#include <cmath>
#include <stdexcept>

#include "mps_sim/BleedingEvent.h"
#include "mps_sim/SimEvent.h"
#include "mps_sim/SimStatus.h"
#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/ros/conversions.hpp"

namespace mps_sim {

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), pnh_(private_nh), diagnostics_(nh, private_nh) {
  read_parameters();
  start_session();
  fluid_cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("clouds/fluid", 1);
  solid_cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("clouds/solid", 1);
  elastic_cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("clouds/elastic", 1);
  tool_cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("clouds/tools", 1);
  status_pub_ = nh_.advertise<mps_sim::SimStatus>("status", 10);
  // Latched with a deep queue: a late subscriber still gets the latest event, none is dropped.
  bleeding_pub_ = nh_.advertise<mps_sim::BleedingEvent>("bleeding", 1000, true);
  event_pub_ = nh_.advertise<mps_sim::SimEvent>("events", 1000, true);
  reset_srv_ = pnh_.advertiseService("reset", &SimNode::on_reset, this);
  pause_srv_ = pnh_.advertiseService("pause", &SimNode::on_pause, this);
  cut_srv_ = pnh_.advertiseService("cut", &SimNode::on_cut, this);
  if (pose_source_ == "tf") {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
  } else {
    tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  }
  diagnostics_.setHardwareID("mps_sim");
  diagnostics_.add("simulation", this, &SimNode::diagnose);
  step_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / rate_), &SimNode::on_step_timer, this);
  status_timer_ =
      nh_.createWallTimer(ros::WallDuration(1.0 / status_rate_), &SimNode::on_status_timer, this);
  wall_at_status_ = ros::WallTime::now();
  ROS_INFO_STREAM("mps_sim: scene " << session_->scene().name << " (" << scene_file_ << "), "
                                    << session_->world().particles.size() << " particles, "
                                    << tools_.size() << " tools, mode " << mode_name_ << ", poses from "
                                    << pose_source_);
}

void SimNode::read_parameters() {
  if (!pnh_.getParam("scene", scene_file_) || scene_file_.empty()) {
    throw std::runtime_error("parameter " + pnh_.resolveName("scene") +
                             " (the scene YAML file) is not set");
  }
  pnh_.param("overrides", overrides_, {});
  if (pnh_.hasParam("surface_materials") &&
      !pnh_.getParam("surface_materials", surface_materials_)) {
    throw std::runtime_error("parameter " + pnh_.resolveName("surface_materials") +
                             " must be a list of material names, e.g. [blood, wall]");
  }
  pnh_.param<std::string>("mode", mode_name_, "realtime");
  pnh_.param<std::string>("pose_source", pose_source_, "topic");
  pnh_.param<std::string>("world_frame", world_frame_, "world");
  pnh_.param("rate", rate_, 100.0);
  pnh_.param("cloud_rate", cloud_rate_, 20.0);
  pnh_.param("status_rate", status_rate_, 10.0);
  pnh_.param("max_substeps", max_substeps_, 200);
  pnh_.param<std::string>("robot_description_param", robot_description_param_, "");
  pnh_.param("delay", delay_, 0.1);
  pnh_.param("step_budget", step_budget_, 0.05);
  if (delay_ < 0.0)
    throw std::runtime_error("parameter " + pnh_.resolveName("delay") + " must be >= 0");
  if (!(step_budget_ > 0.0)) {
    throw std::runtime_error("parameter " + pnh_.resolveName("step_budget") + " must be > 0");
  }
  if (mode_name_ == "realtime") {
    mode_ = TimeMode::Realtime;
  } else if (mode_name_ == "interactive") {
    mode_ = TimeMode::Interactive;
  } else if (mode_name_ == "lockstep") {
    mode_ = TimeMode::Lockstep;
  } else {
    throw std::runtime_error("parameter " + pnh_.resolveName("mode") + ": '" + mode_name_ +
                             "' is not realtime, interactive or lockstep");
  }
  if (pose_source_ != "topic" && pose_source_ != "tf") {
    throw std::runtime_error("parameter " + pnh_.resolveName("pose_source") + ": '" + pose_source_ +
                             "' is not topic or tf");
  }
  for (const auto& [name, value] : {std::pair<const char*, double>{"rate", rate_},
                                    {"cloud_rate", cloud_rate_},
                                    {"status_rate", status_rate_}}) {
    if (!(value > 0.0)) {
      throw std::runtime_error("parameter " + pnh_.resolveName(name) + " must be > 0");
    }
  }
  if (max_substeps_ < 1) {
    throw std::runtime_error("parameter " + pnh_.resolveName("max_substeps") + " must be >= 1");
  }
}

void SimNode::start_session() {
  mps::LoadOptions options{overrides_, "", ""};
  if (!robot_description_param_.empty()) {
    const std::string name = nh_.resolveName(robot_description_param_);
    if (!nh_.getParam(robot_description_param_, options.robot_description)) {
      throw std::runtime_error("parameter " + name + " (the tools' URDF) is not set");
    }
    options.robot_description_source = name;
  }
  session_ = std::make_unique<mps::Session>(scene_file_, options);  // SceneError names the file
  const auto& tools = session_->world().tools;
  // The old publishers and subscribers live until the new ones exist (end of this function): the
  // topics stay advertised and subscribed through ~reset, so clients keep their connections and
  // the first poses after a reset are not lost while they reconnect.
  const std::vector<ToolIo> previous = std::move(tools_);
  tools_.clear();
  tools_.resize(tools.size());
  for (std::size_t k = 0; k < tools.size(); ++k) {
    const auto& name = tools.tool(static_cast<int>(k)).name;
    // Poses come from outside: drop the scene's own trajectory (it is for mps_run).
    session_->world().tools.clear_timeline(static_cast<int>(k));
    // One wrench per step, and in lock-step a pose can release many steps at once: a queue of
    // 100 keeps that burst for a subscriber that lags (10 dropped 22 of 3,200 on a loaded machine).
    tools_[k].wrench_pub =
        nh_.advertise<geometry_msgs::WrenchStamped>("tools/" + name + "/wrench", 100);
    if (pose_source_ == "topic") {
      tools_[k].pose_sub = nh_.subscribe<geometry_msgs::PoseStamped>(
          "tools/" + name + "/pose", 100, [this, k](const geometry_msgs::PoseStampedConstPtr& m) {
            on_pose(static_cast<int>(k), m);
          });
    }
  }
  start_surfaces();
  have_origin_ = false;
  events_published_ = 0;
}

void SimNode::start_surfaces() {
  // One Marker topic per material: ~surface_materials, else the scene's output.surface.materials
  // (by default its fluids). Built only while someone subscribes (publish_surfaces).
  const auto& scene = session_->scene();
  const auto& world = session_->world();
  const std::vector<std::string>& names =
      surface_materials_.empty() ? scene.output.surface.materials : surface_materials_;
  const std::string source = surface_materials_.empty()
                                 ? scene_file_ + ": output.surface.materials"
                                 : "parameter " + pnh_.resolveName("surface_materials");
  surface_ = std::make_unique<mps::ParticleSurface>(scene.output.surface, world.spacing);
  const std::vector<SurfaceIo> previous = std::move(surfaces_);  // kept advertised until here
  surfaces_.clear();
  for (const auto& name : names) {
    SurfaceIo io;
    io.material = name;
    io.index = world.material_index(name);
    if (io.index < 0) {
      std::string known;
      for (const auto& m : world.materials) known += (known.empty() ? "" : ", ") + m.name;
      throw std::runtime_error(source + ": unknown material '" + name + "' (materials: " + known +
                               ")");
    }
    std::string why;
    if (!ros::names::validate("surface/" + name, why)) {
      throw std::runtime_error(source + ": material '" + name + "' cannot name a topic surface/" +
                               name + ": " + why);
    }
    io.colour = surface_colour(world.materials[static_cast<std::size_t>(io.index)]);
    io.pub = nh_.advertise<visualization_msgs::Marker>("surface/" + name, 1);
    surfaces_.push_back(std::move(io));
  }
  if (!surfaces_.empty() && world.dimension() == 2) {
    ROS_INFO_STREAM(
        "mps_sim: a 2D scene: its surfaces (surface/...) are its regions extruded "
        "into closed slabs about one spacing ("
        << world.spacing << " m) thick around z = 0");
  }
}

double SimNode::sim_time_of(const ros::Time& stamp) {
  if (!have_origin_) {
    // The first stamp seen is sim time 0 (after a reset: the current sim time).
    origin_ = stamp - ros::Duration(session_->world().time);
    have_origin_ = true;
  }
  return (stamp - origin_).toSec();
}

void SimNode::warn(const std::string& what) {
  last_warning_ = what;
  ROS_WARN_STREAM_THROTTLE(1.0, "mps_sim: " << what);
}

void SimNode::on_pose(int tool, const geometry_msgs::PoseStampedConstPtr& msg) {
  // An empty frame_id says nothing about the frame: refused like a wrong one.
  if (msg->header.frame_id != world_frame_) {
    const std::string frame = msg->header.frame_id.empty()
                                  ? "an empty frame_id"
                                  : "frame '" + msg->header.frame_id + "'";
    warn("pose on " + tools_[tool].pose_sub.getTopic() + " is in " + frame + ", expected '" +
         world_frame_ + "': ignored");
    return;
  }
  accept_pose(tool, msg->header.stamp, msg->pose);
  if (mode_ == TimeMode::Lockstep) advance_lockstep();
}

void SimNode::accept_pose(int tool, const ros::Time& stamp, const geometry_msgs::Pose& msg) {
  auto& tools = session_->world().tools;
  const std::string& name = tools.tool(tool).name;
  mps::Pose pose;
  const std::string bad = to_pose(msg, pose);
  if (!bad.empty()) {
    warn("pose of tool " + name + " rejected: " + bad);
    return;
  }
  double t = sim_time_of(stamp);
  ToolIo& io = tools_[tool];
  if (io.has_pose && t <= io.last_stamp) {
    if (io.last_stamp - t > 1.0) {
      // Time jumped back (a looping bag, a restarted clock): re-anchor so that this stamp is now.
      warn("time jumped back " + std::to_string(io.last_stamp - t) + " s on tool " + name +
           ": re-anchoring stamps at sim time " + std::to_string(session_->world().time));
      have_origin_ = false;
      t = sim_time_of(stamp);
      for (std::size_t k = 0; k < tools_.size(); ++k) {
        tools.clear_timeline(static_cast<int>(k));
        tools_[k].has_pose = false;
      }
    } else {
      warn("pose of tool " + name + " out of order (" + std::to_string(io.last_stamp - t) +
           " s old): ignored");
      return;
    }
  }
  if (mode_ == TimeMode::Interactive) {
    follow_newest(tool, pose);
  } else {
    // A stamp in the past of the simulation is applied now.
    const double when = std::max(t, session_->world().time + 1e-9);
    const std::string why = tools.add_pose(tool, when, pose);
    if (!why.empty()) {
      warn("pose of tool " + name + " rejected: " + why);
      return;
    }
  }
  io.last_stamp = t;
  io.has_pose = true;
}

// Interactive mode: the tool moves from where it is to its newest pose over the simulated time
// the engine covers until the next pose is due (one arrival interval of wall time at the engine's
// present speed), so a steady stream of poses moves it smoothly, and a slow engine sees the tool
// where the user has it now rather than where it was when the simulation fell behind.
void SimNode::follow_newest(int tool, const mps::Pose& pose) {
  ToolIo& io = tools_[tool];
  const ros::WallTime now = ros::WallTime::now();
  if (io.has_pose) {
    const double gap = (now - io.arrived).toSec();
    io.arrival_interval = io.arrival_interval > 0.0 ? 0.8 * io.arrival_interval + 0.2 * gap : gap;
  }
  io.arrived = now;
  const double horizon = std::max(io.arrival_interval * std::min(1.0, engine_speed_), 1e-6);
  auto& world = session_->world();
  const std::string why = world.tools.follow(tool, world.time, world.time + horizon, pose);
  if (!why.empty()) warn("pose of tool " + world.tools.tool(tool).name + " rejected: " + why);
}

void SimNode::poll_tf() {
  auto& tools = session_->world().tools;
  for (std::size_t k = 0; k < tools_.size(); ++k) {
    const std::string& frame = tools.tool(static_cast<int>(k)).frame;
    std::string error;
    // Time(0): the latest transform; never wait (a wait blocks while /clock is paused).
    if (!tf_buffer_->canTransform(world_frame_, frame, ros::Time(0), &error)) {
      warn("no transform " + world_frame_ + " -> " + frame + " (tool keeps its pose): " + error);
      continue;
    }
    const auto tr = tf_buffer_->lookupTransform(world_frame_, frame, ros::Time(0));
    if (tools_[k].has_pose && sim_time_of(tr.header.stamp) == tools_[k].last_stamp) continue;
    geometry_msgs::Pose pose;
    pose.position.x = tr.transform.translation.x;
    pose.position.y = tr.transform.translation.y;
    pose.position.z = tr.transform.translation.z;
    pose.orientation = tr.transform.rotation;
    accept_pose(static_cast<int>(k), tr.header.stamp, pose);
  }
}

void SimNode::on_step_timer(const ros::WallTimerEvent&) {
  if (pose_source_ == "tf") poll_tf();
  if (mode_ == TimeMode::Lockstep) {
    advance_lockstep();
    return;
  }
  if (mode_ == TimeMode::Interactive) {
    advance_interactive();
    return;
  }
  const ros::Time now = ros::Time::now();
  if (now.isZero()) return;  // use_sim_time and no /clock yet
  // The simulation runs `delay` behind ROS time, so poses that arrive with a little latency are
  // still ahead of it and are interpolated, not applied late in a jump.
  advance(sim_time_of(now) - delay_, max_substeps_);
}

void SimNode::advance_lockstep() {
  // Advance to the newest stamp every tool with poses has reached.
  double target = 1e300;
  bool any = false;
  for (const auto& io : tools_) {
    if (!io.has_pose) continue;
    target = std::min(target, io.last_stamp);
    any = true;
  }
  if (any) advance(target, 1000000);
}

void SimNode::advance_interactive() {
  // Simulated time may advance by the wall time since the last tick, never more (the engine waits
  // for the wall clock); what the engine cannot do within its budget is dropped, not owed, so it
  // never falls behind: it runs in slow motion instead and says so in status.
  const ros::WallTime now = ros::WallTime::now();
  if (last_tick_.isZero() || paused_) {
    last_tick_ = now;
    return;
  }
  const double wall = std::min((now - last_tick_).toSec(), 1.0);
  last_tick_ = now;
  const double from = session_->world().time;
  const double target = from + wall;
  advance(target, max_substeps_);
  const double covered = session_->world().time - from;
  if (wall > 0.0) engine_speed_ = 0.8 * engine_speed_ + 0.2 * covered / wall;
  slow_motion_ = lag_ > 1e-9;
}

void SimNode::advance(double target, int max_steps) {
  if (paused_ || !session_->failure().empty()) return;
  // Steps one at a time within a wall-clock budget, so that one call never holds the node (its
  // status, services, poses) for long; what is left is done on the next call and shows as lag.
  const ros::WallTime start = ros::WallTime::now();
  mps::AdvanceResult r;
  while (r.steps < max_steps && (ros::WallTime::now() - start).toSec() < step_budget_) {
    const mps::AdvanceResult one = session_->advance_to(target, 1);
    if (one.steps == 0) break;
    r.steps += one.steps;
    r.rollbacks += one.rollbacks;
    r.last = one.last;
    // One wrench per step, so the output does not depend on how steps were batched.
    publish_wrenches();
  }
  r.reached = session_->world().time >= target - 1e-9;
  if (r.steps > 0) last_advance_ = r;  // status shows the last real step
  substeps_since_status_ += r.steps;
  total_rollbacks_ += r.rollbacks;
  lag_ = target - session_->world().time;
  if (!session_->failure().empty()) {
    ROS_ERROR_STREAM("mps_sim: " << session_->failure()
                                 << " — the node stays up; call ~reset to start again");
  }
  if (r.steps > 0) publish_step_outputs();
}

void SimNode::publish_step_outputs() {
  publish_events();
  const ros::WallTime now = ros::WallTime::now();
  if ((now - last_cloud_).toSec() >= 1.0 / cloud_rate_) {
    last_cloud_ = now;
    publish_clouds();
  }
}

void SimNode::publish_wrenches() {
  const auto& world = session_->world();
  const ros::Time stamp = origin_ + ros::Duration(world.time);
  for (std::size_t k = 0; k < tools_.size(); ++k) {
    const auto& tool = world.tools.tool(static_cast<int>(k));
    geometry_msgs::WrenchStamped msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = tool.frame;
    msg.wrench = to_msg(tool.wrench);
    tools_[k].wrench_pub.publish(msg);
  }
  broadcast_tool_frames();
}

// With poses from topics nothing else publishes the tool frames, in which the wrenches are
// stamped: the node broadcasts them at the simulated pose (with poses from tf they are there).
void SimNode::broadcast_tool_frames() {
  if (!tf_broadcaster_) return;
  const auto& world = session_->world();
  const ros::Time stamp = origin_ + ros::Duration(world.time);
  std::vector<geometry_msgs::TransformStamped> frames(tools_.size());
  for (std::size_t k = 0; k < tools_.size(); ++k) {
    const auto& tool = world.tools.tool(static_cast<int>(k));
    frames[k] = to_transform(tool.pose, world_frame_, tool.frame, stamp);
  }
  tf_broadcaster_->sendTransform(frames);
}

void SimNode::publish_clouds() {
  const auto& world = session_->world();
  const ros::Time stamp = origin_ + ros::Duration(world.time);
  const std::pair<ros::Publisher*, CloudKind> clouds[] = {{&fluid_cloud_pub_, CloudKind::Fluid},
                                                          {&solid_cloud_pub_, CloudKind::Solid},
                                                          {&elastic_cloud_pub_, CloudKind::Elastic},
                                                          {&tool_cloud_pub_, CloudKind::Tools}};
  for (const auto& [pub, kind] : clouds) {
    if (pub->getNumSubscribers() == 0) continue;  // nobody listens: build nothing
    sensor_msgs::PointCloud2 cloud;
    cloud.header.stamp = stamp;
    cloud.header.frame_id = world_frame_;
    fill_cloud(world, kind, cloud);
    pub->publish(cloud);
  }
  publish_surfaces();
}

void SimNode::publish_surfaces() {
  const auto& world = session_->world();
  std_msgs::Header header;
  header.stamp = origin_ + ros::Duration(world.time);
  header.frame_id = world_frame_;
  for (const auto& io : surfaces_) {
    if (io.pub.getNumSubscribers() == 0) continue;  // nobody listens: build nothing
    const mps::SurfaceMesh mesh = surface_->build(world, io.index);
    io.pub.publish(to_marker(mesh, header, io.material, io.colour));
  }
}

namespace {
// Events that report what the scene is about (a cut, a burst, a break); the others (rollbacks,
// particles lost) are warnings.
bool is_news(const std::string& type) {
  for (const char* prefix : {"wall_", "screen_formed", "bubble_", "air_released", "thread_"}) {
    if (type.rfind(prefix, 0) == 0) return true;
  }
  return false;
}
}  // namespace

void SimNode::publish_events() {
  const auto& events = session_->stepper().events().all();
  for (; events_published_ < events.size(); ++events_published_) {
    const auto& e = events[events_published_];
    std_msgs::Header header;
    header.stamp = origin_ + ros::Duration(e.time);
    header.frame_id = world_frame_;
    geometry_msgs::Point where;
    where.x = e.position.x();
    where.y = e.position.y();
    where.z = e.position.z();
    mps_sim::SimEvent any;
    any.header = header;
    any.sequence = e.sequence;
    any.type = e.type;
    any.position = where;
    any.value = e.value;
    any.message = e.message;
    event_pub_.publish(any);
    if (e.type.rfind("bleeding", 0) == 0) {
      mps_sim::BleedingEvent msg;
      msg.header = header;
      msg.sequence = bleeding_sequence_++;
      msg.phase = e.type == "bleeding_start"  ? mps_sim::BleedingEvent::START
                  : e.type == "bleeding_stop" ? mps_sim::BleedingEvent::STOP
                                              : mps_sim::BleedingEvent::ONGOING;
      msg.position = where;
      msg.rate = e.value;
      msg.cumulative_volume = e.total;
      bleeding_pub_.publish(msg);
    } else if (is_news(e.type)) {  // what the scene is about, not trouble
      ROS_INFO_STREAM("mps_sim: " << e.type << ": " << e.message);
    } else {
      warn(e.type + ": " + e.message);
    }
  }
}

void SimNode::on_status_timer(const ros::WallTimerEvent&) {
  const auto& world = session_->world();
  const ros::WallTime now = ros::WallTime::now();
  const double wall = (now - wall_at_status_).toSec();
  mps_sim::SimStatus s;
  s.header.stamp = have_origin_ ? origin_ + ros::Duration(world.time) : ros::Time::now();
  s.scene = session_->scene().name;
  s.mode = mode_name_;
  s.slow_motion = mode_ == TimeMode::Interactive && slow_motion_;
  s.paused = paused_;
  s.sim_time = world.time;
  s.real_time_factor = wall > 0.0 ? (world.time - sim_time_at_status_) / wall : 0.0;
  s.lag = lag_;
  s.dt = last_advance_.last.dt;
  s.dt_bound = last_advance_.last.dt_bound;
  s.substeps = substeps_since_status_;
  s.solver_iterations = last_advance_.last.solver_iterations;
  s.solver_residual = last_advance_.last.solver_residual;
  s.max_density_error = last_advance_.last.max_density_error;
  const std::size_t tool_particles = [&] {
    std::size_t n = 0;
    for (std::size_t k = 0; k < world.tools.size(); ++k) n += world.tools.tool(int(k)).particles;
    return n;
  }();
  s.solid_substeps = last_advance_.last.solid_substeps;
  s.fluid_particles = world.count(mps::ParticleKind::Fluid);
  s.elastic_particles = world.count(mps::ParticleKind::Solid);
  s.wall_particles =
      world.count(mps::ParticleKind::Wall) + world.count(mps::ParticleKind::Dummy) - tool_particles;
  s.tool_particles = tool_particles;
  s.rollbacks = total_rollbacks_;
  s.events = session_->stepper().events().all().size();
  const mps::Bleeding* bleeding = mps::Bleeding::of(session_->stepper().pipeline());
  s.leaked_volume = bleeding ? bleeding->leaked_volume() : 0.0;
  s.last_warning = session_->failure().empty() ? last_warning_ : session_->failure();
  status_pub_.publish(s);
  diagnostics_.force_update();
  substeps_since_status_ = 0;
  sim_time_at_status_ = world.time;
  wall_at_status_ = now;
}

void SimNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const auto& world = session_->world();
  if (!session_->failure().empty()) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, session_->failure());
  } else if (paused_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "paused");
  } else if (mode_ == TimeMode::Realtime && lag_ > 0.5) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 "behind real time (use mode interactive for a scene slower than the wall clock)");
  } else if (slow_motion_ && mode_ == TimeMode::Interactive) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "slow motion: the engine is slower than "
                                                        "the wall clock");
  } else if (!last_warning_.empty()) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, last_warning_);
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
  }
  stat.add("scene", session_->scene().name);
  stat.add("sim time (s)", world.time);
  stat.add("lag (s)", lag_);
  stat.add("rollbacks", total_rollbacks_);
  stat.add("particles", world.particles.size());
  // Where the wall time goes: the stepper's phases (since the scene was loaded) and the display
  // surfaces (output, built only for subscribers; not part of a step).
  const mps::PhaseTimes& phase = session_->stepper().total_phase_times();
  stat.add("phase neighbors (s)", phase.neighbors);
  stat.add("phase explicit terms (s)", phase.explicit_terms);
  stat.add("phase solids (s)", phase.solids);
  stat.add("phase ppe assembly (s)", phase.ppe_assembly);
  stat.add("phase ppe solve (s)", phase.ppe_solve);
  stat.add("phase correction (s)", phase.correction);
  const mps::SurfaceStats& surface = surface_->stats();
  stat.add("phase surface (s)", surface.seconds);
  stat.add("surfaces built", surface.builds);
  stat.add("surface last (ms)", 1e3 * surface.last_seconds);
  stat.add("surface last triangles", surface.triangles);
}

bool SimNode::on_reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  try {
    start_session();
    last_warning_.clear();
    total_rollbacks_ = 0;
    sim_time_at_status_ = 0.0;
    substeps_since_status_ = 0;
    res.success = true;
    res.message = "scene " + scene_file_ + " reloaded";
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

bool SimNode::on_pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  paused_ = req.data;
  if (!paused_) have_origin_ = false;  // resume from now, not from where the clock went meanwhile
  res.success = true;
  res.message = paused_ ? "paused" : "running";
  return true;
}

bool SimNode::on_cut(mps_sim::Cut::Request& req, mps_sim::Cut::Response& res) {
  const mps::Vec3 point(req.point.x, req.point.y, req.point.z);
  res.bonds_broken = 0;
  if (!point.allFinite() || !std::isfinite(req.radius) || !(req.radius > 0.0)) {
    res.success = false;
    res.message = "cut: the point must be finite and the radius > 0";
    return true;
  }
  try {
    const int broken = session_->cut(point, req.radius);
    res.success = true;
    res.bonds_broken = static_cast<uint32_t>(broken);
    res.message =
        std::to_string(broken) + " bond(s) broken; the cut takes effect from the next step";
    publish_events();
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string("cut: ") + e.what();
  }
  return true;
}

}  // namespace mps_sim
