// Properties every registered controller must have (run over the registry):
// update allocates nothing, its output is finite, reset restores the initial
// state, and bad configuration is rejected naming the field.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "fitbench/controllers/controller.h"
#include "controller_support.h"

// Counting global allocation functions (this test binary only). GCC flags the
// replaced pair malloc/free as mismatched once inlined into the standard library's
// delete calls; the pair is matched by construction here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) {
  ++g_allocations;
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace fitbench::controllers {
namespace {

std::shared_ptr<const RobotModel> model() { return testing::pandaModel(); }
ControllerInput inputAt(int k) { return testing::variedInput(k); }

// The counter itself must see an allocation, or a zero below proves nothing.
TEST(AllocationCounter, SeesAnAllocation) {
  const long before = g_allocations.load();
  std::vector<double> v(static_cast<std::size_t>(inputAt(1).q_rad(0) * 0 + 16));
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_EQ(v.size(), 16u);
}

class EveryController : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryController, UpdateAllocatesNothingAndIsFinite) {
  auto c = ControllerRegistry::instance().create(GetParam(), {}, model(), 1e-3);
  c->reset(inputAt(0));
  Vector7 tau;
  bool finite = true;
  const long before = g_allocations.load();
  for (int k = 1; k <= 5000; ++k) {
    const ControllerInput in = inputAt(k);
    if (c->update(in, tau) != UpdateStatus::kOk) finite = false;
    finite = finite && tau.allFinite();
  }
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(allocations, 0) << GetParam() << " allocated during update";
  EXPECT_TRUE(finite);
}

// The reference backend is selectable too, so it must be real-time safe as well.
TEST_P(EveryController, UpdateOnTheKdlBackendAllocatesNothing) {
  RobotModelOptions o;
  o.backend = ModelBackend::kKdl;
  static auto kdl = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(testing::pandaUrdf(), o));
  auto c = ControllerRegistry::instance().create(GetParam(), {}, kdl, 1e-3);
  c->reset(inputAt(0));
  Vector7 tau;
  const long before = g_allocations.load();
  for (int k = 1; k <= 1000; ++k) c->update(inputAt(k), tau);
  EXPECT_EQ(g_allocations.load() - before, 0) << GetParam() << " allocated during update (KDL backend)";
}

TEST_P(EveryController, ResetRestoresTheInitialState) {
  auto c = ControllerRegistry::instance().create(GetParam(), {}, model(), 1e-3);
  auto run = [&] {
    c->reset(inputAt(0));
    std::vector<double> out;
    Vector7 tau;
    for (int k = 1; k <= 300; ++k) {
      c->update(inputAt(k), tau);
      out.insert(out.end(), tau.data(), tau.data() + 7);
    }
    return out;
  };
  const auto a = run();
  const auto b = run();
  EXPECT_EQ(a, b);
}

TEST_P(EveryController, UnknownParameterIsRejectedNamingIt) {
  Params p;
  p.set("no_such_gain", 1.0);
  try {
    ControllerRegistry::instance().create(GetParam(), p, model(), 1e-3);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_gain"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryController, ::testing::ValuesIn(ControllerRegistry::instance().names()),
                         [](const auto& info) { return info.param; });

void expectRejected(const std::string& controller, const Params& p, const std::string& field) {
  try {
    ControllerRegistry::instance().create(controller, p, model(), 1e-3);
    ADD_FAILURE() << controller << ": bad " << field << " accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ControllerConfig, BadValuesAreRejectedNamingTheField) {
  for (const char* name : {"pd_l", "pd_h", "cwdob", "dwdob"}) {
    Params p;
    p.set("q_cutoff_hz", -15.0);
    expectRejected(name, p, "q_cutoff_hz");
    p = Params{};
    p.set("kp", {0.1, std::nan(""), 0.5, 0.5});
    expectRejected(name, p, "kp");
    p = Params{};
    p.set("kp", {0.1, 0.1, 0.5});  // neither 6 values nor one per regulated axis (4)
    expectRejected(name, p, "kp");
    p = Params{};
    p.setString("roles", "regulate,regulate,feed,regulate,regulate,comply");
    expectRejected(name, p, "roles");
    p = Params{};
    p.setString("task_frame", "flange");
    expectRejected(name, p, "task_frame");
    p = Params{};
    p.set("wrench_sign", 0.0);
    expectRejected(name, p, "wrench_sign");
    p = Params{};
    p.set("wrench_sign", -1.0);
    p.set("observer_sign", 3.0);
    expectRejected(name, p, "observer_sign");
  }
  Params p;
  p.set("kp", {-1.0});
  expectRejected("joint_pd", p, "kp");
  EXPECT_THROW(ControllerRegistry::instance().create("no_such_controller", {}, model(), 1e-3), ConfigError);
}

TEST(ControllerConfig, PaperGainSetsAreTheDefaults) {
  // Gain set A on (Fx, Fy, Tx, Ty) may be given as four values.
  Params a;
  a.set("kp", {0.1, 0.1, 0.5, 0.5});
  a.set("kd", {0.01, 0.01, 0.06, 0.06});
  auto with_a = ControllerRegistry::instance().create("pd_l", a, model(), 1e-3);
  auto defaults = ControllerRegistry::instance().create("pd_l", {}, model(), 1e-3);
  with_a->reset(inputAt(0));
  defaults->reset(inputAt(0));
  Vector7 t1, t2;
  for (int k = 1; k < 100; ++k) {
    with_a->update(inputAt(k), t1);
    defaults->update(inputAt(k), t2);
  }
  EXPECT_EQ(t1, t2);
  // pd_h differs (gain set B).
  auto h = ControllerRegistry::instance().create("pd_h", {}, model(), 1e-3);
  h->reset(inputAt(0));
  for (int k = 1; k < 100; ++k) h->update(inputAt(k), t2);
  EXPECT_NE(t1, t2);
}

}  // namespace
}  // namespace fitbench::controllers
