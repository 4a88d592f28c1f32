/* Shared helpers of the ravac test suites: meshes (made here or read from ../shared/data),
   a counting allocator that can fail the n-th allocation, small geometry. */
#ifndef RAVAC_TEST_UTIL_H
#define RAVAC_TEST_UTIL_H

#include "ravac.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

struct TestMesh {
    std::vector<float> positions; /* xyz */
    std::vector<uint32_t> indices;
    size_t vertex_count() const { return positions.size() / 3; }
    size_t triangle_count() const { return indices.size() / 3; }
    ravac_mesh_desc desc() const;
};

/* ../shared/data relative to the project root (tests run from the root or from build/);
   empty when the corpus is not there. */
std::string corpus_dir();
/* Reads an OBJ of the corpus (path relative to the corpus dir) with tinyobjloader. */
bool load_obj(const std::string &path, TestMesh &out);
/* Prints once per name that a corpus test was skipped. */
void report_skip(const char *what);

/* A jittered grid of nx x ny vertices over [0,1]^2 (z = 0) with random diagonals. */
TestMesh make_plane(int nx, int ny, unsigned seed, float jitter = 0.35f);
/* A cylinder of radius r and height h: n_around x n_up jittered vertices, random diagonals. */
TestMesh make_cylinder(int n_around, int n_up, float r, float h, unsigned seed);
/* A unit sphere: icosahedron subdivided `levels` times, jittered tangentially. */
TestMesh make_sphere(int levels, unsigned seed, float jitter = 0.3f);
/* Appends b to a (a second component). */
void append_mesh(TestMesh &a, const TestMesh &b, float dx);

/* A deterministic pseudo-random generator for tests (xorshift). */
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed * 2654435761u + 88172645463325252ull) {}
    uint64_t next() { s ^= s << 13; s ^= s >> 7; s ^= s << 17; return s; }
    double uniform() { return (double)(next() >> 11) * (1.0 / 9007199254740992.0); }
    int below(int n) { return (int)(next() % (uint64_t)n); }
};

/* An allocator that counts live blocks and fails the fail_at-th allocation (1-based;
   0 never fails). */
struct CountingAllocator {
    long live = 0;
    long calls = 0;
    long fail_at = 0;
    size_t peak_bytes = 0, bytes = 0;
    ravac_allocator get();
};

struct ShapeHolder {
    ravac_shape *shape = nullptr;
    ShapeHolder() = default;
    explicit ShapeHolder(ravac_shape *s) : shape(s) {}
    ~ShapeHolder() { ravac_shape_destroy(shape); }
    ShapeHolder(const ShapeHolder &) = delete;
    ShapeHolder &operator=(const ShapeHolder &) = delete;
};

ravac_shape *create_shape(const TestMesh &mesh, const ravac_shape_options *options = nullptr,
                          ravac_status *status = nullptr);

#endif

/* A sphere with `limbs` smooth spikes along fixed directions (a toy body with tips):
   tip[k] receives the vertex at the end of spike k. */
TestMesh make_hedgehog(int levels, int limbs, std::vector<uint32_t> *tips, unsigned seed = 1);
/* x -> R x * scale + t for a rotation R about a fixed axis. */
void transform_mesh(TestMesh &m, double angle, float scale, const float t[3]);
/* Renumbers the vertices by a random permutation and shuffles the triangles;
   new_of_old[v] is the new index of old vertex v. */
TestMesh renumber(const TestMesh &m, unsigned seed, std::vector<uint32_t> &new_of_old);
/* A std::thread parallel_for for the hooks (user: the thread count as intptr_t). */
void thread_parallel_for(size_t count, void (*body)(size_t, void *), void *context, void *user);

#include <doctest/doctest.h>

/* What one run of a library call reports to the failure checks below. */
struct RunResult {
    ravac_status status;
    bool has_result; /* the call returned an object (already destroyed by the run) */
};

/* Runs run(allocator) once with a counting allocator, then failing each of its allocations
   in turn: every failure must give RAVAC_ERROR_OUT_OF_MEMORY, no object, nothing live. */
template <class Run> void check_every_allocation_failure(Run run, long at_least)
{
    CountingAllocator probe;
    REQUIRE(run(probe.get()).status == RAVAC_OK);
    REQUIRE(probe.live == 0);
    long total = probe.calls;
    REQUIRE(total >= at_least);
    for (long n = 1; n <= total; ++n) {
        CountingAllocator c;
        c.fail_at = n;
        RunResult r = run(c.get());
        CHECK(r.status == RAVAC_ERROR_OUT_OF_MEMORY);
        CHECK(!r.has_result);
        CHECK(c.live == 0);
    }
}

/* The progress hook of check_every_cancellation: counts calls, cancels at one of them. */
struct CancelLog {
    int calls = 0, cancel_at = -1;
    static int hook(float f, const char *stage, void *user)
    {
        CancelLog *l = static_cast<CancelLog *>(user);
        (void)f; /* unused when doctest is disabled */
        (void)stage;
        CHECK(f >= 0.0f);
        CHECK(f <= 1.0f);
        CHECK(stage != nullptr);
        return l->calls++ == l->cancel_at;
    }
};

/* Runs run(hooks) once, counting its progress calls, then cancelling at each of them in
   turn: every run must give RAVAC_ERROR_CANCELLED, no object, nothing live. */
template <class Run> void check_every_cancellation(Run run, int at_least)
{
    CancelLog log;
    ravac_hooks hooks{};
    hooks.progress = CancelLog::hook;
    hooks.user = &log;
    REQUIRE(run(hooks).status == RAVAC_OK);
    int total = log.calls;
    REQUIRE(total >= at_least);
    for (int k = 0; k < total; ++k) {
        CountingAllocator counter;
        hooks.allocator = counter.get();
        log.calls = 0;
        log.cancel_at = k;
        RunResult r = run(hooks);
        CHECK(r.status == RAVAC_ERROR_CANCELLED);
        CHECK(!r.has_result);
        CHECK(counter.live == 0);
    }
}
