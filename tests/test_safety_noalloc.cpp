// A supervised control cycle (SafetySupervisor::update around Controller::update) makes no heap
// allocation, in every state: normal, stopping, holding, resuming, refused. This executable
// replaces malloc & co. and operator new/delete with counting versions (the same technique as
// test_control_noalloc; disabled under AddressSanitizer, which owns the allocator).
#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include "control_fixtures.hpp"
#include "setik/control/controller.hpp"
#include "setik/control/paper_hierarchies.hpp"
#include "setik/control/safety_supervisor.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define SETIK_NOALLOC_HOOKS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SETIK_NOALLOC_HOOKS 0
#endif
#endif
#ifndef SETIK_NOALLOC_HOOKS
#define SETIK_NOALLOC_HOOKS 1
#endif

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
bool g_abort_on_allocation = false;
inline void count() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (g_abort_on_allocation) std::abort();  // SETIK_NOALLOC_ABORT=1: find it in a debugger
  }
}
}  // namespace

#if SETIK_NOALLOC_HOOKS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  count();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t al, std::size_t n) {
  count();
  return __libc_memalign(al, n);
}
int posix_memalign(void** p, std::size_t al, std::size_t n) {
  count();
  *p = __libc_memalign(al, n);
  return *p ? 0 : 12;
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  count();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  count();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t al) {
  count();
  if (void* p = __libc_memalign(static_cast<std::size_t>(al), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif

using namespace setik;

TEST(NoAllocation, SupervisedCycleInEveryState) {
#if !SETIK_NOALLOC_HOOKS
  GTEST_SKIP() << "allocation hooks disabled under AddressSanitizer";
#endif
  RobotModelPtr model = setik::testing::jaco();
  Controller ctrl(model, paperCaseStudy1(*model));
  SafetySupervisor safety(ctrl);
  ControlInput in = ctrl.makeInput();
  ControlOutput out = ctrl.makeOutput();
  in.goals[static_cast<std::size_t>(ctrl.taskIndex("ee_position"))].desired = Eigen::Vector3d(0.5, 0.4, 0.7);
  Eigen::VectorXd q = setik::testing::jacoHome();
  in.q = q;
  (void)safety.update(ctrl, in, out);  // warm-up (first cycle)
  bool seen[5] = {false, false, false, false, false};
  g_allocations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  g_counting = true;
  for (int k = 1; k < 400; ++k) {
    in.time = k * 0.01;
    const bool fresh = k < 100 || k > 200;     // frames stop between 1 s and 2 s
    for (auto& o : in.obstacles)
      if (fresh) o.stamp = in.time;
    in.obstacles[1].unknown = k > 300 && k < 330;
    in.q = q;
    if (k == 250) in.q[1] += 0.5;              // a jump: refused
    if (k == 260) in.q[2] = std::numeric_limits<double>::quiet_NaN();
    (void)safety.update(ctrl, in, out);
    seen[static_cast<int>(out.safety.state)] = true;
    q.noalias() += out.qdot * 0.01;
  }
  g_counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_allocations.load(), 0);
  for (int s = 0; s < 5; ++s) EXPECT_TRUE(seen[s]) << "state " << s << " not exercised";
}
