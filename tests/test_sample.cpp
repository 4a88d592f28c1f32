/* Extremity sampling (paper section 3): tips found, determinism with and without threads,
   invariance to scale, rigid motion and renumbering, holes, several components, corpus. */
#include <doctest/doctest.h>

#include "test_util.h"

#include <cmath>
#include <cstdio>
#include <cstring>

static std::vector<ravac_extremity> extremities(const ravac_shape *s)
{
    const ravac_extremity *e = ravac_shape_extremities(s);
    return std::vector<ravac_extremity>(e, e + ravac_shape_extremity_count(s));
}

static std::vector<float> field(const ravac_shape *s, uint32_t v)
{
    std::vector<float> d(ravac_shape_vertex_count(s));
    REQUIRE(ravac_shape_geodesics(s, &v, 1, d.data()) == RAVAC_OK);
    return d;
}

/* Every extremity of a (mapped through map, if given) lies within tol * diameter of an
   extremity of b of the same kind, and the counts agree. */
static void check_same_extremities(const ravac_shape *a, const ravac_shape *b, double tol,
                                   const std::vector<uint32_t> *map = nullptr)
{
    auto ea = extremities(a), eb = extremities(b);
    CHECK(ea.size() == eb.size());
    for (const ravac_extremity &x : ea) {
        uint32_t v = map ? (*map)[x.vertex] : x.vertex;
        std::vector<float> d = field(b, v);
        double best = INFINITY;
        for (const ravac_extremity &y : eb)
            if (y.is_maximum == x.is_maximum) best = std::min(best, (double)d[y.vertex]);
        CHECK(best <= tol * ravac_shape_diameter(b));
    }
}

TEST_CASE("sampling: a maximum at every tip of a spiky body, one central minimum")
{
    std::vector<uint32_t> tips;
    TestMesh m = make_hedgehog(4, 6, &tips);
    ravac_shape_options o;
    std::memset(&o, 0, sizeof o);
    o.minima = RAVAC_MINIMA_CENTRAL;
    ShapeHolder s(create_shape(m, &o));
    REQUIRE(s.shape);
    ShapeHolder tips_only(create_shape(m)); /* the default: no minima */
    for (const auto &x : extremities(tips_only.shape)) CHECK(x.is_maximum == 1);
    CHECK(ravac_shape_extremity_count(tips_only.shape) == 6);
    auto e = extremities(s.shape);
    int maxima = 0, minima = 0;
    for (const auto &x : e) {
        (x.is_maximum ? maxima : minima)++;
        CHECK(x.integral_geodesic >= 0.0f);
        CHECK(x.integral_geodesic <= 1.0f);
        CHECK(x.vertex < m.vertex_count());
    }
    CHECK(maxima == 6);
    CHECK(minima == 1);
    float g = ravac_shape_diameter(s.shape);
    for (uint32_t tip : tips) {
        std::vector<float> d = field(s.shape, tip);
        double best = INFINITY;
        for (const auto &x : e)
            if (x.is_maximum) best = std::min(best, (double)d[x.vertex]);
        CHECK(best <= 0.05 * g);
    }
    /* maxima first, most extreme first */
    for (size_t i = 1; i < e.size(); ++i) {
        if (e[i].is_maximum && e[i - 1].is_maximum) CHECK(e[i].integral_geodesic <= e[i - 1].integral_geodesic);
        CHECK(!(e[i].is_maximum && !e[i - 1].is_maximum));
    }
}

TEST_CASE("sampling: minima policies and the 1-ring reading")
{
    TestMesh m = make_hedgehog(4, 6, nullptr);
    ravac_shape_options o;
    std::memset(&o, 0, sizeof o);
    o.minima = RAVAC_MINIMA_NONE;
    ShapeHolder none(create_shape(m, &o));
    o.minima = RAVAC_MINIMA_ALL;
    ShapeHolder all(create_shape(m, &o));
    o.minima = RAVAC_MINIMA_CENTRAL;
    o.extremum_radius = -1.0f;
    ShapeHolder ring(create_shape(m, &o));
    REQUIRE(none.shape);
    REQUIRE(all.shape);
    REQUIRE(ring.shape);
    for (const auto &x : extremities(none.shape)) CHECK(x.is_maximum == 1);
    size_t all_minima = 0;
    for (const auto &x : extremities(all.shape)) all_minima += !x.is_maximum;
    CHECK(all_minima >= 1);
    CHECK(ravac_shape_extremity_count(ring.shape) >= 7);
}

TEST_CASE("sampling: deterministic, and the same bits with a threaded parallel_for")
{
    TestMesh m = make_hedgehog(4, 7, nullptr, 3);
    ravac_shape_options o;
    std::memset(&o, 0, sizeof o);
    ShapeHolder a(create_shape(m, &o)), b(create_shape(m, &o));
    o.hooks.parallel_for = thread_parallel_for;
    o.hooks.user = (void *)(intptr_t)3;
    ShapeHolder c(create_shape(m, &o));
    REQUIRE(a.shape);
    REQUIRE(b.shape);
    REQUIRE(c.shape);
    auto ea = extremities(a.shape), eb = extremities(b.shape), ec = extremities(c.shape);
    REQUIRE(ea.size() == eb.size());
    REQUIRE(ea.size() == ec.size());
    REQUIRE(ea.size() >= 3);
    CHECK(std::memcmp(ea.data(), eb.data(), ea.size() * sizeof(ravac_extremity)) == 0);
    CHECK(std::memcmp(ea.data(), ec.data(), ea.size() * sizeof(ravac_extremity)) == 0);
}

TEST_CASE("sampling: invariant to uniform scale, rigid motion and vertex renumbering")
{
    TestMesh m = make_hedgehog(4, 6, nullptr, 5);
    ShapeHolder base(create_shape(m));
    REQUIRE(base.shape);

    TestMesh twice = m; /* a power of two: the same bits */
    for (float &p : twice.positions) p *= 2.0f;
    ShapeHolder s2(create_shape(twice));
    auto e0 = extremities(base.shape), e2 = extremities(s2.shape);
    REQUIRE(e0.size() == e2.size());
    for (size_t i = 0; i < e0.size(); ++i) {
        CHECK(e0[i].vertex == e2[i].vertex);
        CHECK(e0[i].integral_geodesic == e2[i].integral_geodesic);
    }

    TestMesh moved = m;
    const float t[3] = {12.5f, -3.0f, 40.0f};
    transform_mesh(moved, 1.1, 3.7f, t);
    ShapeHolder sm(create_shape(moved));
    REQUIRE(sm.shape);
    check_same_extremities(base.shape, sm.shape, 0.01);
    check_same_extremities(sm.shape, base.shape, 0.01);
    moved = m;
    transform_mesh(moved, -2.0, 0.013f, t);
    ShapeHolder small(create_shape(moved));
    check_same_extremities(base.shape, small.shape, 0.01);

    std::vector<uint32_t> map;
    TestMesh shuffled = renumber(m, 77, map);
    ShapeHolder sr(create_shape(shuffled));
    REQUIRE(sr.shape);
    check_same_extremities(base.shape, sr.shape, 0.01, &map);
}

TEST_CASE("sampling: a shape with holes keeps its tips")
{
    std::vector<uint32_t> tips;
    TestMesh m = make_hedgehog(4, 6, &tips, 9);
    /* punch 12 holes: drop the triangles touching a vertex's 1-ring, away from the tips */
    ShapeHolder whole(create_shape(m));
    REQUIRE(whole.shape);
    std::vector<char> drop_vertex(m.vertex_count(), 0);
    Rng rng(4);
    float g = ravac_shape_diameter(whole.shape);
    int holes = 0;
    while (holes < 12) {
        uint32_t v = (uint32_t)rng.below((int)m.vertex_count());
        bool near_tip = false;
        for (uint32_t tip : tips) near_tip |= field(whole.shape, tip)[v] < 0.1f * g;
        if (near_tip) continue;
        drop_vertex[v] = 1;
        ++holes;
    }
    TestMesh holed;
    holed.positions = m.positions;
    for (size_t t = 0; t < m.indices.size(); t += 3)
        if (!drop_vertex[m.indices[t]] && !drop_vertex[m.indices[t + 1]] && !drop_vertex[m.indices[t + 2]])
            holed.indices.insert(holed.indices.end(), &m.indices[t], &m.indices[t] + 3);
    REQUIRE(holed.indices.size() < m.indices.size());
    ShapeHolder s(create_shape(holed));
    REQUIRE(s.shape);
    int maxima = 0;
    for (const auto &x : extremities(s.shape)) maxima += x.is_maximum;
    CHECK(maxima == 6);
    check_same_extremities(whole.shape, s.shape, 0.03);
}

TEST_CASE("sampling: two bodies in one mesh are both sampled, a small piece is not")
{
    TestMesh a = make_hedgehog(4, 6, nullptr, 11);
    TestMesh b = make_hedgehog(4, 4, nullptr, 12);
    for (float &p : b.positions) p *= 0.8f;
    TestMesh both = a;
    append_mesh(both, b, 10.0f);
    TestMesh crumb = make_sphere(1, 13);
    for (float &p : crumb.positions) p *= 0.05f;
    append_mesh(both, crumb, -10.0f);
    size_t first_b = a.vertex_count(), first_crumb = a.vertex_count() + b.vertex_count();
    ShapeHolder s(create_shape(both));
    REQUIRE(s.shape);
    int in_a = 0, in_b = 0, in_crumb = 0;
    for (const auto &x : extremities(s.shape)) {
        if (!x.is_maximum) continue;
        if (x.vertex >= first_crumb) ++in_crumb;
        else if (x.vertex >= first_b) ++in_b;
        else ++in_a;
    }
    CHECK(in_a == 6);
    CHECK(in_b == 4);
    CHECK(in_crumb == 0);
}

TEST_CASE("sampling: one mesh of every corpus set gives a sensible set")
{
    if (corpus_dir().empty()) {
        report_skip("sampling on one mesh of every corpus set");
        return;
    }
    const char *meshes[] = {"meshes/tosca-lowres/horse0.obj", "meshes/tosca-lowres/gorilla1.obj",
                            "meshes/tosca-hires/wolf0.obj", "meshes/tosca-hires-part/holes-of-centaur1.obj",
                            "meshes/scape/mesh000.obj", "meshes/scape-part/crop-of-mesh010-left-hand.obj",
                            "meshes/faust/tr_reg_000.obj", "meshes/shrec16-cuts/cuts_cat_shape_1.obj",
                            "meshes/bcicp-5k/faust-tr_reg_000.obj"};
    for (const char *path : meshes) {
        TestMesh m;
        REQUIRE_MESSAGE(load_obj(path, m), path);
        ShapeHolder s(create_shape(m));
        REQUIRE(s.shape);
        size_t n = ravac_shape_extremity_count(s.shape);
        INFO(path << ": " << n << " extremities");
        CHECK(n >= 5);
        CHECK(n <= 30);
    }
}
