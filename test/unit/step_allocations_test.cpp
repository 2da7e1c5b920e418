// No allocation in the step loop: once a scene has run a few steps (the buffers have
// grown to their working size), a step whose particle set does not change allocates nothing.
//
// The count is of every heap allocation in the process, by any thread and any library: this test
// executable defines malloc, calloc, realloc and the aligned allocators, which the dynamic linker
// binds for the engine, libstdc++ (operator new), Eigen and libgomp alike, and counts the calls
// made while a step runs before passing them to glibc's own (__libc_malloc ...). A step that adds
// or removes particles (an inlet, an outlet, a splash leaving the domain) may allocate: every
// per-particle array changes size then. Those steps are told apart by the particle count and not
// asserted on; each scene must leave enough steps that are. The first steps grow the buffers
// (neighbour lists, the pressure system) to their working size and are not counted either.
//
// The scenes run on 2 OpenMP threads, as on the 2-core machine they ship for: on one thread
// libgomp allocates a team at every parallel region (it caches teams of two or more threads
// only; measured here: about 20 per step, one per region, all inside GOMP_parallel), which is
// the runtime's and not the engine's.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "mps_sim/scene/scene.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* pointer, std::size_t size) {
  count();
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** pointer, std::size_t alignment, std::size_t size) {
  count();
  *pointer = __libc_memalign(alignment, size);
  return *pointer != nullptr || size == 0 ? 0 : ENOMEM;
}
}

namespace mps {
namespace {

struct StepCount {
  int checked = 0;       // steps with an unchanged particle set
  int allocating = 0;    // of those, steps that allocated
  long allocations = 0;  // their allocations
};

StepCount count_allocations(Scene& scene, int warmup, int steps) {
  omp_set_num_threads(2);
  for (int k = 0; k < warmup; ++k) scene.stepper->step();
  StepCount c;
  for (int k = 0; k < steps; ++k) {
    const std::size_t before = scene.world->particles.size();
    allocations = 0;
    counting = true;
    scene.stepper->step();
    counting = false;
    if (scene.world->particles.size() != before) continue;
    ++c.checked;
    c.allocating += allocations > 0;
    c.allocations += allocations;
  }
  return c;
}

Scene load(const std::string& file, const std::vector<std::string>& overrides) {
  return load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/" + file,
                    EffectRegistry::builtin(), overrides);
}

// The counter itself: it must see an allocation made through operator new, or the assertions
// below could not fail.
TEST(AllocationCounter, SeesAnAllocation) {
  allocations = 0;
  counting = true;
  auto* v = new std::vector<double>(1000);
  counting = false;
  EXPECT_GE(allocations.load(), 2);  // the vector object and its storage
  delete v;
}

// Each scene family at its shipped settings (coarser where it is large), 30 steps to grow the
// buffers, then 30 counted:
//  - the 3D dam break: fluid, walls, free surface, Jacobi CG, the neighbour lists rebuilt and the
//    particles reordered within the counted steps;
//  - the vessel (l0 = 1.5 mm): the elastic wall with its sub-steps, blood, the jaw's contact,
//    the inlet and the outlet; and with the implicit wall at 5 ms steps (the jaw pressing in
//    through the counted steps: L-BFGS, CHOLMOD solves, the contact's preconditioner updates).
//    A step whose size left [h0 / 1.5, 1.5 h0] of the factorised one refactorises H0, and
//    cholmod_factorize allocates its own workspace; a step that fails to converge and is rolled
//    back writes its reason. Up to 4 of the 30 counted steps may do either (measured: 4, 25
//    allocations); every L-BFGS iteration's solve allocates nothing (it reallocated CHOLMOD's
//    workspace with three right-hand sides, 30 of 30 steps);
//  - the 2D bubble: two fluids, surface tension and the capillary pressure's second solve;
//  - the spinnability block: the viscoelastic effect (log-conformation, the traction-free
//    surface pressure), surface tension, particle shifting, the wall push-out and two moving
//    grips. The grips part for as long as it runs, so the neighbour grid keeps
//    growing; its cell table grows geometrically (doubling), and one of the counted steps is
//    allowed to grow it (measured: one 520-byte allocation in NeighborSearch::build).
struct SceneCase {
  const char* file;
  std::vector<std::string> overrides;
  int growing_steps;  // counted steps allowed to allocate: a buffer outgrew its largest size
};

class StepAllocations : public ::testing::TestWithParam<SceneCase> {};

TEST_P(StepAllocations, StepsAllocateNothing) {
  Scene scene = load(GetParam().file, GetParam().overrides);
  const StepCount c = count_allocations(scene, 30, 30);
  EXPECT_GE(c.checked, 15);
  EXPECT_LE(c.allocating, GetParam().growing_steps)
      << c.allocations << " allocations in " << c.allocating << " of " << c.checked << " steps";
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, StepAllocations,
                         ::testing::Values(SceneCase{"dam_break_3d.yaml", {"spacing=0.025"}, 0},
                                           SceneCase{"vessel.yaml", {"spacing=0.0015"}, 0},
                                           SceneCase{"vessel.yaml",
                                                     {"spacing=0.0015", "time_step.max_dt=0.005",
                                                      "effects[1].integrator=implicit"},
                                                     4},
                                           SceneCase{"bubble_2d.yaml", {}, 0},
                                           SceneCase{"spinnability.yaml", {"spacing=0.0014"}, 1}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           for (const auto& o : info.param.overrides) {
                             if (o.find("implicit") != std::string::npos) name += "implicit";
                           }
                           name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
                           return name;
                         });

}  // namespace
}  // namespace mps
