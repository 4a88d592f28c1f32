/* check_threads.cpp - run under ThreadSanitizer by make test: several threads match
   different pairs that share the same ravac_shape objects, each match also running its
   loops on real threads through parallel_for; every result must equal the serial run's,
   bit for bit (extremity pairs, dense map, vertex map). Prints one line; exit 0 = pass. */
#ifndef DOCTEST_CONFIG_DISABLE
#define DOCTEST_CONFIG_DISABLE
#endif
#include "test_util.h"

#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

namespace {

struct Result {
    std::vector<ravac_pair> extremities, dense;
    std::vector<uint32_t> map;
    ravac_status status = RAVAC_ERROR_INVALID_ARGUMENT;
};

Result run(const ravac_shape *a, const ravac_shape *b, bool threaded)
{
    Result r;
    ravac_match_options o;
    std::memset(&o, 0, sizeof o);
    if (threaded) {
        o.hooks.parallel_for = thread_parallel_for;
        o.hooks.user = (void *)(intptr_t)3;
    }
    ravac_correspondence *c = nullptr;
    r.status = ravac_match(a, b, &o, &c);
    if (r.status != RAVAC_OK) return r;
    const ravac_pair *e = ravac_correspondence_extremities(c), *d = ravac_correspondence_dense(c);
    r.extremities.assign(e, e + ravac_correspondence_extremity_count(c));
    r.dense.assign(d, d + ravac_correspondence_dense_count(c));
    const uint32_t *m = ravac_correspondence_vertex_map(c);
    if (m) r.map.assign(m, m + ravac_shape_vertex_count(a));
    ravac_correspondence_destroy(c);
    return r;
}

bool same(const Result &x, const Result &y)
{
    auto eq = [](const std::vector<ravac_pair> &p, const std::vector<ravac_pair> &q) {
        return p.size() == q.size() && (p.empty() || std::memcmp(p.data(), q.data(), p.size() * sizeof p[0]) == 0);
    };
    return x.status == y.status && eq(x.extremities, y.extremities) && eq(x.dense, y.dense) &&
           x.map == y.map;
}

} // namespace

int main()
{
    const int n = 3;
    TestMesh meshes[n] = {make_hedgehog(3, 6, nullptr, 11), make_hedgehog(3, 6, nullptr, 12),
                          make_hedgehog(3, 5, nullptr, 13)};
    ravac_shape *shapes[n];
    for (int i = 0; i < n; ++i) {
        shapes[i] = create_shape(meshes[i]);
        if (!shapes[i]) {
            std::printf("FAIL: shape %d\n", i);
            return 1;
        }
    }
    std::vector<Result> serial(n * 2), concurrent(n * 2);
    for (int k = 0; k < n * 2; ++k) serial[k] = run(shapes[k % n], shapes[(k + 1 + k / n) % n], false);
    std::vector<std::thread> workers;
    for (int k = 0; k < n * 2; ++k)
        workers.emplace_back([&, k] { concurrent[k] = run(shapes[k % n], shapes[(k + 1 + k / n) % n], true); });
    for (std::thread &t : workers) t.join();
    int bad = 0;
    for (int k = 0; k < n * 2; ++k) {
        if (serial[k].status != RAVAC_OK) ++bad, std::printf("FAIL: pair %d: status %d\n", k, (int)serial[k].status);
        else if (!same(serial[k], concurrent[k])) ++bad, std::printf("FAIL: pair %d differs\n", k);
    }
    for (int i = 0; i < n; ++i) ravac_shape_destroy(shapes[i]);
    if (!bad) std::printf("ok: %d matches on %d shared shapes from %d threads, each with a threaded parallel_for, equal the serial runs bit for bit\n", n * 2, n, n * 2);
    return bad ? 1 : 0;
}
