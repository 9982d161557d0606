// SPDX-License-Identifier: Apache-2.0
// The query path reuses its scratch: a global operator new that counts allocations shows that
// the smoother allocates only the poses it returns once a thread has warmed up, and that the
// planner's scratch stays the same size over 1000 queries.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "agronav/planning/clearance.hpp"
#include "agronav/planning/smoothing.hpp"
#include "planner_scenes.hpp"

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

// Not inlined: gcc 12 inlines one of the pair but not the other at -O1 or -O3 (with or without
// ASan), then warns that memory from malloc or operator new goes to the other
// (-Wmismatched-new-delete), not seeing that both are these replacements.
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace agronav {
namespace {

using test::BlockScene;

/// Random serpentines over 1–3 corridors of the block, with jittered via points and ends.
std::vector<test::Route> random_routes(const BlockScene& b, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> count(1, 3);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<test::Route> routes;
  for (int i = 0; i < n; ++i) {
    const int k = count(rng);
    std::uniform_int_distribution<int> first(0, b.rows - 1 - k);
    test::Route r = test::serpentine(b, 0, first(rng), k);
    for (auto& v : r.via) v += Eigen::Vector2d(jitter(rng), jitter(rng));
    r.start.x += jitter(rng);
    r.goal.y += jitter(rng);
    routes.push_back(r);
  }
  return routes;
}

TEST(QueryAllocations, SmootherAllocatesOnlyItsResultAfterWarmUp) {
  BlockScene b;
  b.rows = 6;
  b.trees = 20;
  b.density = 0.9;
  b.noise = 0.05;
  const auto scene = test::make_scene({b});
  const Planner planner(scene.map);
  const ClearanceField field(scene.map->cost, ObstacleModel{});
  const auto routes = random_routes(b, 1000, 3);
  std::vector<Polyline2D> joined;
  for (const auto& r : routes) {
    const PlanResult res = planner.plan(r.start, r.goal, r.via);
    ASSERT_TRUE(res.ok()) << res.message;
    joined.push_back(res.route);
  }
  for (const auto& route : joined) smooth_path(route, scene.map->cost, {}, {}, nullptr, &field);
  const std::size_t scratch = smoothing_scratch_bytes();
  ASSERT_GT(scratch, 0u);
  for (const auto& route : joined) {
    const long long before = g_allocations.load();
    const auto poses = smooth_path(route, scene.map->cost, {}, {}, nullptr, &field);
    const long long during = g_allocations.load() - before;
    ASSERT_FALSE(poses.empty());
    EXPECT_EQ(during, 1) << "the returned poses are the only allocation";
  }
  EXPECT_EQ(smoothing_scratch_bytes(), scratch);
  // The same with the straight runs reported into a buffer the caller keeps.
  std::vector<StraightRun> runs;
  for (const auto& route : joined) {
    smooth_path(route, scene.map->cost, {}, {}, nullptr, &field, &runs);
  }
  const std::size_t runs_capacity = runs.capacity();
  ASSERT_GT(runs_capacity, 0u);
  for (const auto& route : joined) {
    const long long before = g_allocations.load();
    const auto poses = smooth_path(route, scene.map->cost, {}, {}, nullptr, &field, &runs);
    const long long during = g_allocations.load() - before;
    ASSERT_FALSE(runs.empty());
    EXPECT_EQ(during, 1) << "the returned poses are the only allocation";
  }
  EXPECT_EQ(runs.capacity(), runs_capacity);
  EXPECT_EQ(smoothing_scratch_bytes(), scratch);
}

TEST(QueryAllocations, PlannerScratchAndAllocationsStayConstantOver1000Queries) {
  BlockScene b;
  b.rows = 6;
  b.trees = 20;
  const auto scene = test::make_scene({b});
  const Planner planner(scene.map);
  const auto routes = random_routes(b, 1000, 5);
  std::vector<long long> first_round;
  for (const auto& r : routes) {  // warm-up: every buffer grows to what these queries need
    const long long before = g_allocations.load();
    ASSERT_TRUE(planner.plan(r.start, r.goal, r.via).ok());
    first_round.push_back(g_allocations.load() - before);
  }
  const std::size_t scratch = smoothing_scratch_bytes();
  long long total = 0;
  for (std::size_t i = 0; i < routes.size(); ++i) {
    const long long before = g_allocations.load();
    const PlanResult res = planner.plan(routes[i].start, routes[i].goal, routes[i].via);
    const long long during = g_allocations.load() - before;
    ASSERT_TRUE(res.ok());
    // The same query allocates no more than when the buffers were cold: nothing accumulates.
    EXPECT_LE(during, first_round[i]) << "query " << i;
    total += during;
  }
  EXPECT_EQ(smoothing_scratch_bytes(), scratch);
  // What a query still allocates is its result, the small per-leg lists and the through-route
  // search over the corridors' directions (about 250 small blocks a query), not the poses' work.
  EXPECT_LT(total / static_cast<long long>(routes.size()), 400);
}

}  // namespace
}  // namespace agronav
