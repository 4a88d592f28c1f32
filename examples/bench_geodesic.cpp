// bench_geodesic - time one single-source full geodesic field on real meshes:
//   (a) ravac_shape_geodesics, default graph (RAVAC_GEODESIC_CHORDS: edges + 2-ring chords)
//   (b) ravac_shape_geodesics, options.geodesic_graph = RAVAC_GEODESIC_EDGES
//   (c) a reference Dijkstra in plain C++ (std::priority_queue with lazy deletion over a
//       vector-of-vectors adjacency of the edge graph, Euclidean edge lengths)
// Every source runs a, b, c back to back (interleaved, so machine noise hits all three);
// the table shows the median per field. Checks that b and c agree (relative 1e-5) and that
// a <= b everywhere (chords only add paths).
//
// Build and run from the repository root:
//   make build/ravac.o
//   g++ -std=c++17 -Wall -Wextra -Wpedantic -Werror -O2 -I. examples/bench_geodesic.cpp
//       build/ravac.o -o build/bench-geodesic
//   build/bench-geodesic [mesh.obj ...]   (no arguments: three corpus meshes, 3.4K-52K verts)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <queue>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ravac.h"

namespace {

struct Mesh {
    std::vector<float> xyz;
    std::vector<uint32_t> tri;
};

// "v x y z" and "f a b c ..." (1-based, "a/b/c" tokens, polygons fanned); the rest ignored.
bool read_obj(const std::string &path, Mesh &mesh)
{
    std::ifstream in(path);
    if (!in) return false;
    std::string line, tag, token;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        if (!(s >> tag)) continue;
        if (tag == "v") {
            float x = 0, y = 0, z = 0;
            s >> x >> y >> z;
            mesh.xyz.insert(mesh.xyz.end(), {x, y, z});
        } else if (tag == "f") {
            std::vector<uint32_t> face;
            while (s >> token) {
                long k = std::atol(token.c_str());
                if (k < 0) k += (long)(mesh.xyz.size() / 3) + 1;
                if (k < 1) return false;
                face.push_back((uint32_t)(k - 1));
            }
            for (size_t i = 2; i < face.size(); ++i)
                mesh.tri.insert(mesh.tri.end(), {face[0], face[i - 1], face[i]});
        }
    }
    return !mesh.tri.empty();
}

using Adjacency = std::vector<std::vector<std::pair<uint32_t, float>>>;

float length(const Mesh &m, uint32_t a, uint32_t b)
{
    double d = 0;
    for (int k = 0; k < 3; ++k) {
        double e = (double)m.xyz[3 * a + k] - m.xyz[3 * b + k];
        d += e * e;
    }
    return (float)std::sqrt(d);
}

Adjacency edge_graph(const Mesh &m)
{
    Adjacency adj(m.xyz.size() / 3);
    for (size_t t = 0; t < m.tri.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = m.tri[t + k], b = m.tri[t + (k + 1) % 3];
            if (a == b) continue;
            adj[a].push_back({b, length(m, a, b)});
            adj[b].push_back({a, length(m, a, b)});
        }
    for (auto &list : adj) { // each interior edge was added twice
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    return adj;
}

std::vector<float> reference_dijkstra(const Adjacency &adj, uint32_t source)
{
    using Item = std::pair<float, uint32_t>;
    std::vector<float> dist(adj.size(), INFINITY);
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    dist[source] = 0.0f;
    queue.push({0.0f, source});
    while (!queue.empty()) {
        auto [d, u] = queue.top();
        queue.pop();
        if (d > dist[u]) continue; // stale entry
        for (auto [v, w] : adj[u]) {
            float nd = d + w;
            if (nd < dist[v]) {
                dist[v] = nd;
                queue.push({nd, v});
            }
        }
    }
    return dist;
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <class F> double time_ms(F &&f)
{
    auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

size_t duplicate_positions(const Mesh &m)
{
    std::vector<std::vector<float>> p;
    for (size_t i = 0; i < m.xyz.size(); i += 3) p.push_back({m.xyz[i], m.xyz[i + 1], m.xyz[i + 2]});
    std::sort(p.begin(), p.end());
    return p.size() - (size_t)(std::unique(p.begin(), p.end()) - p.begin());
}

// Benchmarks one mesh; returns false when a check failed.
bool bench(const std::string &path, const Mesh &mesh, int sources, int rounds)
{
    const size_t n = mesh.xyz.size() / 3;
    ravac_mesh_desc desc = {};
    desc.positions = mesh.xyz.data();
    desc.vertex_count = n;
    desc.indices = mesh.tri.data();
    desc.triangle_count = mesh.tri.size() / 3;
    ravac_shape_options options = {};
    ravac_shape *chords = nullptr, *edges = nullptr;
    ravac_status status = ravac_shape_create(&desc, &options, &chords);
    options.geodesic_graph = RAVAC_GEODESIC_EDGES;
    if (status == RAVAC_OK) status = ravac_shape_create(&desc, &options, &edges);
    if (status != RAVAC_OK) {
        std::printf("%s: ravac_shape_create: %s\n", path.c_str(), ravac_status_string(status));
        ravac_shape_destroy(chords);
        return false;
    }
    if (size_t dup = duplicate_positions(mesh))
        std::printf("note: %s has %zu duplicate positions (ravac welds them, the reference "
                    "does not)\n", path.c_str(), dup);
    const Adjacency adj = edge_graph(mesh);

    std::vector<float> da(n), db(n), dc;
    std::vector<double> ta, tb, tc;
    double worst_bc = 0.0, worst_ab = 0.0;
    size_t bad_bc = 0, bad_ab = 0;
    for (int r = 0; r < rounds; ++r)
        for (int s = 0; s < sources; ++s) {
            uint32_t src = (uint32_t)(((size_t)s * n) / (size_t)sources + (size_t)r) % (uint32_t)n;
            ravac_status sa = RAVAC_OK, sb = RAVAC_OK;
            ta.push_back(time_ms([&] { sa = ravac_shape_geodesics(chords, &src, 1, da.data()); }));
            tb.push_back(time_ms([&] { sb = ravac_shape_geodesics(edges, &src, 1, db.data()); }));
            tc.push_back(time_ms([&] { dc = reference_dijkstra(adj, src); }));
            if (sa != RAVAC_OK || sb != RAVAC_OK) {
                std::printf("%s: ravac_shape_geodesics failed\n", path.c_str());
                ravac_shape_destroy(chords);
                ravac_shape_destroy(edges);
                return false;
            }
            for (size_t i = 0; i < n; ++i) {
                if (db[i] != dc[i]) {
                    double rel = std::isinf(db[i]) || std::isinf(dc[i])
                                     ? INFINITY
                                     : std::fabs((double)db[i] - dc[i]) / std::max(1e-30, (double)dc[i]);
                    worst_bc = std::max(worst_bc, rel);
                    bad_bc += rel >= 1e-5;
                }
                if (!(da[i] <= db[i])) {
                    worst_ab = std::max(worst_ab, (double)da[i] - db[i]);
                    ++bad_ab;
                }
            }
        }
    ravac_shape_destroy(chords);
    ravac_shape_destroy(edges);

    double ma = median(ta), mb = median(tb), mc = median(tc);
    const char *name = std::strrchr(path.c_str(), '/') ? std::strrchr(path.c_str(), '/') + 1 : path.c_str();
    std::printf("%-16s %8zu %10.3f %10.3f %10.3f %8.2f %8.2f   %s (b vs c max rel %.1g)\n", name, n,
                ma, mb, mc, ma / mc, mb / mc, bad_bc || bad_ab ? "FAIL" : "ok", worst_bc);
    if (bad_bc)
        std::printf("  FAIL: edges vs reference differ at %zu entries (max relative %.3g)\n", bad_bc,
                    worst_bc);
    if (bad_ab)
        std::printf("  FAIL: chords > edges at %zu entries (max excess %.3g)\n", bad_ab, worst_ab);
    return !bad_bc && !bad_ab;
}

} // namespace

int main(int argc, char **argv)
{
    std::vector<std::string> paths(argv + 1, argv + argc);
    const bool corpus = paths.empty();
    if (corpus) {
        paths = {"../shared/data/meshes/tosca-lowres/horse0.obj",
                 "../shared/data/meshes/scape/mesh000.obj",
                 "../shared/data/meshes/tosca-hires/michael0.obj"};
        for (const auto &path : paths)
            if (!std::ifstream(path)) {
                std::printf("corpus mesh %s not found (run from the repository root): "
                            "nothing to benchmark\n", path.c_str());
                return 0;
            }
    }
    const int sources = 30, rounds = 3;
    std::printf("median ms per single-source full field, %d sources x %d rounds, interleaved\n"
                "a = ravac chords (default), b = ravac edges, c = std::priority_queue reference\n\n",
                sources, rounds);
    std::printf("%-16s %8s %10s %10s %10s %8s %8s   %s\n", "mesh", "vertices", "a ms", "b ms", "c ms",
                "a/c", "b/c", "checks");
    bool ok = true;
    for (const auto &path : paths) {
        Mesh mesh;
        if (!read_obj(path, mesh)) {
            std::printf("%s: cannot read mesh\n", path.c_str());
            return 1;
        }
        ok = bench(path, mesh, sources, rounds) && ok;
    }
    return ok ? 0 : 1;
}
