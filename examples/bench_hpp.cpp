// bench_hpp.cpp - the C++ layer's overhead: one pair matched through the C API and through
// ravac.hpp, interleaved, medians of N runs each, and the results compared byte for byte.
//   build/bench-hpp SOURCE TARGET [RUNS]
#include "mesh_io.h"
#include "ravac.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

int main(int argc, char **argv)
{
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s SOURCE TARGET [RUNS]\n", argv[0]);
        return 2;
    }
    int runs = argc > 3 ? std::atoi(argv[3]) : 5;
    mesh_io_mesh m[2];
    char err[512];
    for (int k = 0; k < 2; ++k)
        if (mesh_io_read(argv[1 + k], &m[k], err, sizeof err)) {
            std::fprintf(stderr, "%s\n", err);
            return 1;
        }
    ravac_mesh_desc d[2] = {};
    for (int k = 0; k < 2; ++k) {
        d[k].positions = m[k].positions;
        d[k].vertex_count = m[k].vertex_count;
        d[k].indices = m[k].indices;
        d[k].triangle_count = m[k].triangle_count;
    }
    ravac::Shape a = ravac::Shape::create(d[0]), b = ravac::Shape::create(d[1]);
    std::vector<double> tc, tcpp;
    bool same = true;
    for (int r = 0; r < runs; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        ravac_correspondence *c = nullptr;
        if (ravac_match(a.get(), b.get(), nullptr, &c) != RAVAC_OK) return 1;
        auto t1 = std::chrono::steady_clock::now();
        ravac::Correspondence cc = ravac::match(a, b);
        auto t2 = std::chrono::steady_clock::now();
        tc.push_back(std::chrono::duration<double>(t1 - t0).count());
        tcpp.push_back(std::chrono::duration<double>(t2 - t1).count());
        size_t n = ravac_correspondence_extremity_count(c), nd = ravac_correspondence_dense_count(c);
        same = same && cc.extremities().size() == n && cc.dense().size() == nd &&
               std::memcmp(cc.extremities().data(), ravac_correspondence_extremities(c), n * sizeof(ravac_pair)) == 0 &&
               std::memcmp(cc.dense().data(), ravac_correspondence_dense(c), nd * sizeof(ravac_pair)) == 0 &&
               std::memcmp(cc.vertex_map().data(), ravac_correspondence_vertex_map(c), cc.vertex_map().size() * 4) == 0;
        ravac_correspondence_destroy(c);
    }
    std::sort(tc.begin(), tc.end());
    std::sort(tcpp.begin(), tcpp.end());
    double mc = tc[tc.size() / 2], mcpp = tcpp[tcpp.size() / 2];
    std::printf("C %.4f s, C++ %.4f s (medians of %d, interleaved), C++/C %.3f, results %s\n", mc, mcpp, runs,
                mcpp / mc, same ? "identical" : "DIFFERENT");
    mesh_io_free(&m[0]);
    mesh_io_free(&m[1]);
    return same ? 0 : 1;
}
