// bench_memory.cpp - peak memory of ravac_shape_create and ravac_match, measured through the
// allocator hook (every byte the library takes goes through it), beside the estimate of
// ravac_memory_estimate. A benchmark program, not a test.
//   build/bench-memory [--threads N] SOURCE TARGET [SOURCE TARGET ...]
// For each pair: vertices, extremities, the bytes each shape keeps, the peak bytes during its
// creation, the peak during the match (shapes excluded), and the estimates.
#include "mesh_io.h"
#include "ravac.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <vector>

namespace {

struct Tracker {
    size_t live = 0, peak = 0;
    std::map<void *, size_t> sizes;
    static void *allocate(size_t n, void *user)
    {
        Tracker *t = static_cast<Tracker *>(user);
        void *p = std::malloc(n);
        if (!p) return nullptr;
        t->sizes[p] = n;
        t->live += n;
        if (t->live > t->peak) t->peak = t->live;
        return p;
    }
    static void deallocate(void *p, void *user)
    {
        Tracker *t = static_cast<Tracker *>(user);
        if (!p) return;
        t->live -= t->sizes[p];
        t->sizes.erase(p);
        std::free(p);
    }
    ravac_allocator get() { return ravac_allocator{allocate, deallocate, this}; }
    void reset_peak() { peak = live; }
};

void parallel_for(size_t count, void (*body)(size_t, void *), void *context, void *user)
{
    size_t threads = (size_t)(intptr_t)user;
    std::vector<std::thread> pool;
    for (size_t t = 0; t < threads; ++t)
        pool.emplace_back([=] {
            for (size_t i = t; i < count; i += threads) body(i, context);
        });
    for (std::thread &th : pool) th.join();
}

double mb(size_t bytes) { return (double)bytes / (1024.0 * 1024.0); }

} // namespace

int main(int argc, char **argv)
{
    int threads = 1, first = 1;
    if (argc > 2 && std::strcmp(argv[1], "--threads") == 0) threads = std::atoi(argv[2]), first = 3;
    if ((argc - first) < 2 || (argc - first) % 2) {
        std::fprintf(stderr, "usage: %s [--threads N] SOURCE TARGET [SOURCE TARGET ...]\n", argv[0]);
        return 2;
    }
    std::printf("| pair | V | N | shapes keep MB | create peak MB | match peak MB | match estimate MB |\n"
                "|---|---|---|---|---|---|---|\n");
    for (int i = first; i + 1 < argc; i += 2) {
        Tracker tr;
        ravac_shape *s[2] = {nullptr, nullptr};
        size_t kept[2], create_peaks[2], create_est[2], vcount[2];
        for (int k = 0; k < 2; ++k) {
            mesh_io_mesh m;
            char err[512];
            if (mesh_io_read(argv[i + k], &m, err, sizeof err)) {
                std::fprintf(stderr, "%s\n", err);
                return 1;
            }
            ravac_mesh_desc d{};
            d.positions = m.positions;
            d.vertex_count = m.vertex_count;
            d.indices = m.indices;
            d.triangle_count = m.triangle_count;
            ravac_shape_options so{};
            so.hooks.allocator = tr.get();
            if (threads > 1) so.hooks.parallel_for = parallel_for, so.hooks.user = (void *)(intptr_t)threads;
            size_t before = tr.live;
            tr.reset_peak();
            ravac_status st = ravac_shape_create(&d, &so, &s[k]);
            mesh_io_free(&m);
            if (st != RAVAC_OK) {
                std::fprintf(stderr, "%s: %s\n", argv[i + k], ravac_status_string(st));
                return 1;
            }
            kept[k] = tr.live - before;
            create_peaks[k] = tr.peak - before;
            vcount[k] = d.vertex_count;
            create_est[k] = ravac_estimate_shape_memory(d.vertex_count, d.triangle_count,
                                                        ravac_shape_extremity_count(s[k]), threads > 1);
        }
        ravac_match_options mo{};
        mo.hooks.allocator = tr.get();
        if (threads > 1) mo.hooks.parallel_for = parallel_for, mo.hooks.user = (void *)(intptr_t)threads;
        size_t before = tr.live;
        tr.reset_peak();
        ravac_correspondence *c = nullptr;
        ravac_status st = ravac_match(s[0], s[1], &mo, &c);
        if (st != RAVAC_OK) {
            std::fprintf(stderr, "match: %s\n", ravac_status_string(st));
            return 1;
        }
        size_t match_peak = tr.peak - before;
        ravac_match_stats ms;
        ravac_correspondence_stats(c, &ms);
        size_t est_match = ravac_estimate_match_memory(s[0], s[1], &mo);
        std::string name = std::string(argv[i]).substr(std::string(argv[i]).find_last_of('/') + 1) + " -> " +
                           std::string(argv[i + 1]).substr(std::string(argv[i + 1]).find_last_of('/') + 1);
        std::printf("| %s | %zu / %zu | %zu / %zu | %.1f / %.1f (memory() %.1f / %.1f) | %.1f / %.1f "
                    "(estimate %.1f / %.1f) | %.1f (stats %.1f) | %.1f |\n", name.c_str(),
                    vcount[0], vcount[1], ravac_shape_extremity_count(s[0]), ravac_shape_extremity_count(s[1]),
                    mb(kept[0]), mb(kept[1]), mb(ravac_shape_memory(s[0])), mb(ravac_shape_memory(s[1])),
                    mb(create_peaks[0]), mb(create_peaks[1]), mb(create_est[0]), mb(create_est[1]),
                    mb(match_peak), mb(ms.peak_bytes), mb(est_match));
        ravac_correspondence_destroy(c);
        ravac_shape_destroy(s[0]);
        ravac_shape_destroy(s[1]);
    }
    return 0;
}
