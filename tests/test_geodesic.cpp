/* Geodesics: against Floyd-Warshall over the same graphs on small meshes, against exact
   distances on a plane, a cylinder and a sphere, bounds, the radius-bounded variant. */
#include <doctest/doctest.h>

#include "test_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

static double dist3(const TestMesh &m, size_t a, size_t b)
{
    double s = 0;
    for (int k = 0; k < 3; ++k) {
        double d = (double)m.positions[3 * a + k] - m.positions[3 * b + k];
        s += d * d;
    }
    return std::sqrt(s);
}

/* All-pairs shortest paths over the edge graph, or edges plus 2-ring chords, built here
   independently of the library (the mesh must have no coincident positions). */
static std::vector<double> floyd_warshall(const TestMesh &m, bool chords)
{
    size_t n = m.vertex_count();
    std::vector<std::set<size_t>> ring(n);
    for (size_t t = 0; t < m.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            size_t a = m.indices[t + k], b = m.indices[t + (k + 1) % 3];
            ring[a].insert(b);
            ring[b].insert(a);
        }
    const double inf = INFINITY;
    std::vector<double> d(n * n, inf);
    for (size_t i = 0; i < n; ++i) {
        d[i * n + i] = 0;
        for (size_t j : ring[i]) {
            d[i * n + j] = dist3(m, i, j);
            if (!chords) continue;
            for (size_t k : ring[j])
                if (k != i) d[i * n + k] = dist3(m, i, k);
        }
    }
    for (size_t k = 0; k < n; ++k)
        for (size_t i = 0; i < n; ++i) {
            double dik = d[i * n + k];
            if (dik == inf) continue;
            for (size_t j = 0; j < n; ++j)
                if (dik + d[k * n + j] < d[i * n + j]) d[i * n + j] = dik + d[k * n + j];
        }
    return d;
}

static void check_against_brute_force(const TestMesh &m, int graph)
{
    ravac_shape_options o;
    std::memset(&o, 0, sizeof o);
    o.geodesic_graph = graph;
    ShapeHolder s(create_shape(m, &o));
    REQUIRE(s.shape);
    std::vector<double> ref = floyd_warshall(m, graph == RAVAC_GEODESIC_CHORDS);
    size_t n = m.vertex_count();
    std::vector<float> d(n);
    for (uint32_t src = 0; src < n; src += 7) {
        REQUIRE(ravac_shape_geodesics(s.shape, &src, 1, d.data()) == RAVAC_OK);
        for (size_t j = 0; j < n; ++j) {
            if (std::isinf(ref[src * n + j])) CHECK(std::isinf(d[j]));
            else CHECK(d[j] == doctest::Approx(ref[src * n + j]).epsilon(1e-5));
        }
    }
    /* multi-source: the minimum over the sources */
    uint32_t srcs[3] = {1, (uint32_t)n / 2, (uint32_t)n - 2};
    REQUIRE(ravac_shape_geodesics(s.shape, srcs, 3, d.data()) == RAVAC_OK);
    for (size_t j = 0; j < n; ++j) {
        double best = std::min({ref[srcs[0] * n + j], ref[srcs[1] * n + j], ref[srcs[2] * n + j]});
        CHECK(d[j] == doctest::Approx(best).epsilon(1e-5));
    }
}

TEST_CASE("geodesics equal Floyd-Warshall on small meshes, both graphs")
{
    TestMesh plane = make_plane(9, 8, 11);
    TestMesh sphere = make_sphere(2, 12);
    TestMesh cyl = make_cylinder(10, 6, 1.0f, 2.0f, 13);
    TestMesh two = make_plane(5, 5, 14);
    append_mesh(two, make_plane(4, 6, 15), 3.0f);
    for (const TestMesh *m : {&plane, &sphere, &cyl, &two}) {
        check_against_brute_force(*m, RAVAC_GEODESIC_CHORDS);
        check_against_brute_force(*m, RAVAC_GEODESIC_EDGES);
    }
}

struct Accuracy {
    double chords = 0, edges = 0;
};

/* Mean relative error of both graphs against exact distances, from a few sources, over
   vertices farther than min_distance from the source. */
template <class Exact>
static Accuracy accuracy(const TestMesh &m, Exact exact, double min_distance)
{
    ravac_shape_options o;
    std::memset(&o, 0, sizeof o);
    ShapeHolder chords(create_shape(m, &o));
    o.geodesic_graph = RAVAC_GEODESIC_EDGES;
    ShapeHolder edges(create_shape(m, &o));
    REQUIRE(chords.shape);
    REQUIRE(edges.shape);
    size_t n = m.vertex_count();
    std::vector<float> dc(n), de(n);
    Accuracy acc;
    size_t count = 0;
    Rng rng(99);
    for (int s = 0; s < 6; ++s) {
        uint32_t src = (uint32_t)rng.below((int)n);
        ravac_shape_geodesics(chords.shape, &src, 1, dc.data());
        ravac_shape_geodesics(edges.shape, &src, 1, de.data());
        for (size_t j = 0; j < n; ++j) {
            double e = exact(src, j);
            /* bounds: never below the straight line, never above the edge graph */
            CHECK(dc[j] >= dist3(m, src, j) * (1 - 1e-6));
            CHECK(dc[j] <= de[j] * (1 + 1e-6));
            if (e < min_distance) continue;
            acc.chords += std::fabs(dc[j] - e) / e;
            acc.edges += std::fabs(de[j] - e) / e;
            ++count;
        }
    }
    acc.chords /= count;
    acc.edges /= count;
    return acc;
}

TEST_CASE("geodesic accuracy against exact distances: plane, cylinder, sphere")
{
    TestMesh plane = make_plane(60, 60, 21);
    Accuracy a = accuracy(plane, [&](size_t i, size_t j) { return dist3(plane, i, j); }, 0.1);

    const float r = 1.0f, h = 4.0f;
    TestMesh cyl = make_cylinder(80, 50, r, h, 22);
    auto cyl_exact = [&](size_t i, size_t j) {
        const float *p = &cyl.positions[3 * i], *q = &cyl.positions[3 * j];
        double da = std::fabs(std::atan2(p[1], p[0]) - std::atan2(q[1], q[0]));
        da = std::min(da, 2 * 3.14159265358979323846 - da);
        double dz = (double)p[2] - q[2];
        return std::sqrt(da * da * r * r + dz * dz);
    };
    Accuracy b = accuracy(cyl, cyl_exact, 0.3);

    TestMesh sph = make_sphere(4, 23); /* 2562 vertices */
    auto sph_exact = [&](size_t i, size_t j) {
        const float *p = &sph.positions[3 * i], *q = &sph.positions[3 * j];
        double dot = (double)p[0] * q[0] + (double)p[1] * q[1] + (double)p[2] * q[2];
        return std::acos(std::max(-1.0, std::min(1.0, dot)));
    };
    Accuracy c = accuracy(sph, sph_exact, 0.2);

    std::printf("geodesic mean relative error (chords / edges): plane %.4f / %.4f, "
                "cylinder %.4f / %.4f, sphere %.4f / %.4f\n",
                a.chords, a.edges, b.chords, b.edges, c.chords, c.edges);
    for (const Accuracy &x : {a, b, c}) {
        CHECK(x.chords <= 0.015);
        CHECK(x.edges > 0.03); /* the plain graph really is worse: the test measures it */
    }
}

TEST_CASE("bounded geodesics equal the full field inside the radius and INFINITY outside")
{
    TestMesh m = make_sphere(3, 31);
    ShapeHolder s(create_shape(m));
    REQUIRE(s.shape);
    size_t n = m.vertex_count();
    std::vector<float> full(n), part(n);
    uint32_t src[2] = {5, 100};
    REQUIRE(ravac_shape_geodesics(s.shape, src, 2, full.data()) == RAVAC_OK);
    for (float radius : {0.0f, 0.2f, 0.7f, 10.0f}) {
        REQUIRE(ravac_shape_geodesics_bounded(s.shape, src, 2, radius, part.data()) == RAVAC_OK);
        size_t inside = 0;
        for (size_t i = 0; i < n; ++i) {
            if (full[i] <= radius) {
                CHECK(part[i] == full[i]);
                ++inside;
            } else {
                CHECK(std::isinf(part[i]));
            }
        }
        CHECK(inside >= 2);
    }
    CHECK(ravac_shape_geodesics_bounded(s.shape, src, 2, -1.0f, part.data()) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_shape_geodesics_bounded(s.shape, src, 2, NAN, part.data()) == RAVAC_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("geodesics: bad arguments")
{
    TestMesh m = make_plane(5, 5, 41);
    ShapeHolder s(create_shape(m));
    REQUIRE(s.shape);
    std::vector<float> d(m.vertex_count());
    uint32_t src = 0, bad = (uint32_t)m.vertex_count();
    CHECK(ravac_shape_geodesics(nullptr, &src, 1, d.data()) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_shape_geodesics(s.shape, nullptr, 1, d.data()) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_shape_geodesics(s.shape, &src, 0, d.data()) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_shape_geodesics(s.shape, &src, 1, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_shape_geodesics(s.shape, &bad, 1, d.data()) == RAVAC_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("diameter: the largest geodesic of a known surface")
{
    TestMesh sph = make_sphere(4, 51);
    ShapeHolder s(create_shape(sph));
    REQUIRE(s.shape);
    CHECK(ravac_shape_diameter(s.shape) == doctest::Approx(3.14159).epsilon(0.02));
    TestMesh plane = make_plane(30, 30, 52);
    ShapeHolder p(create_shape(plane));
    CHECK(ravac_shape_diameter(p.shape) == doctest::Approx(std::sqrt(2.0)).epsilon(0.02));
}
