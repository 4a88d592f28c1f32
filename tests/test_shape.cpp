/* Shape creation: version, statuses, validation of every bad input, welding, components,
   and allocation failure at every allocation of a real shape creation. */
#include <doctest/doctest.h>

#include "test_util.h"

#include <cmath>
#include <cstring>
#include <limits>

TEST_CASE("version and status strings")
{
    CHECK(ravac_version() == (uint32_t)RAVAC_VERSION);
    CHECK(std::strcmp(ravac_status_string(RAVAC_OK), "success") == 0);
    const ravac_status all[] = {RAVAC_ERROR_INVALID_ARGUMENT, RAVAC_ERROR_INVALID_MESH,
                                RAVAC_ERROR_OUT_OF_MEMORY, RAVAC_ERROR_CANCELLED,
                                RAVAC_ERROR_TOO_FEW_EXTREMITIES};
    for (ravac_status s : all) {
        CHECK(std::strcmp(ravac_status_string(s), "unknown status") != 0);
        CHECK(std::strcmp(ravac_status_string(s), "success") != 0);
    }
    CHECK(std::strcmp(ravac_status_string((ravac_status)999), "unknown status") == 0);
}

TEST_CASE("default options are named and resolved")
{
    ravac_shape_options o;
    std::memset(&o, 0, sizeof o);
    ravac_shape_options_default(&o);
    CHECK(o.sampling_scale == RAVAC_DEFAULT_SAMPLING_SCALE);
    CHECK(o.smoothing_iterations == RAVAC_DEFAULT_SMOOTHING_ITERATIONS);
    CHECK(o.base_vertex_count == RAVAC_DEFAULT_BASE_VERTEX_COUNT);
    CHECK(o.geodesic_graph == RAVAC_GEODESIC_CHORDS);
    o.sampling_scale = 12.0f;
    ravac_shape_options_default(&o);
    CHECK(o.sampling_scale == 12.0f);
}

static ravac_status try_create(const ravac_mesh_desc &d, const ravac_shape_options *o = nullptr)
{
    ravac_shape *s = reinterpret_cast<ravac_shape *>(&s); /* garbage that must become NULL */
    ravac_status st = ravac_shape_create(&d, o, &s);
    if (st != RAVAC_OK) CHECK(s == nullptr);
    ravac_shape_destroy(st == RAVAC_OK ? s : nullptr);
    return st;
}

TEST_CASE("validation: every bad input gets its status and a NULL shape")
{
    TestMesh m = make_plane(4, 4, 1);
    ravac_mesh_desc good = m.desc();
    CHECK(try_create(good) == RAVAC_OK);

    ravac_shape *s = nullptr;
    CHECK(ravac_shape_create(nullptr, nullptr, &s) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(s == nullptr);
    CHECK(ravac_shape_create(&good, nullptr, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);

    ravac_mesh_desc d = good;
    d.positions = nullptr;
    CHECK(try_create(d) == RAVAC_ERROR_INVALID_ARGUMENT);
    d = good;
    d.indices = nullptr;
    CHECK(try_create(d) == RAVAC_ERROR_INVALID_ARGUMENT);
    for (size_t stride = 1; stride < 12; ++stride) {
        d = good;
        d.position_stride = stride;
        CHECK(try_create(d) == RAVAC_ERROR_INVALID_ARGUMENT);
    }
    d = good;
    d.vertex_count = (size_t)RAVAC_MAX_VERTICES + 1;
    CHECK(try_create(d) == RAVAC_ERROR_INVALID_ARGUMENT);
    d = good;
    d.triangle_count = (size_t)RAVAC_MAX_TRIANGLES + 1;
    CHECK(try_create(d) == RAVAC_ERROR_INVALID_ARGUMENT);
    d = good;
    d.vertex_count = std::numeric_limits<size_t>::max() / 2;
    d.position_stride = 16;
    CHECK(try_create(d) == RAVAC_ERROR_INVALID_ARGUMENT);
    d = good;
    d.triangle_count = std::numeric_limits<size_t>::max() / 3;
    CHECK(try_create(d) == RAVAC_ERROR_INVALID_ARGUMENT);

    /* counts of zero: no triangle */
    d = good;
    d.triangle_count = 0;
    CHECK(try_create(d) == RAVAC_ERROR_INVALID_MESH);
    d = good;
    d.vertex_count = 0;
    CHECK(try_create(d) == RAVAC_ERROR_INVALID_MESH);

    /* an index out of range, at the last slot */
    TestMesh bad = m;
    bad.indices.back() = (uint32_t)bad.vertex_count();
    CHECK(try_create(bad.desc()) == RAVAC_ERROR_INVALID_MESH);
    bad.indices.back() = RAVAC_NO_MATCH;
    CHECK(try_create(bad.desc()) == RAVAC_ERROR_INVALID_MESH);

    /* non-finite coordinates anywhere */
    const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
    for (float x : specials)
        for (size_t k : {size_t(0), size_t(7), m.positions.size() - 1}) {
            bad = m;
            bad.positions[k] = x;
            CHECK(try_create(bad.desc()) == RAVAC_ERROR_INVALID_MESH);
        }

    /* only degenerate triangles: repeated indices, coincident positions, collinear */
    TestMesh deg;
    deg.positions = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 0, 0};
    deg.indices = {0, 0, 1, 0, 1, 2, 0, 3, 1};
    CHECK(try_create(deg.desc()) == RAVAC_ERROR_INVALID_MESH);

    /* bad options */
    ravac_shape_options o;
    std::memset(&o, 0, sizeof o);
    o.sampling_scale = -1.0f;
    CHECK(try_create(good, &o) == RAVAC_ERROR_INVALID_ARGUMENT);
    o.sampling_scale = std::numeric_limits<float>::quiet_NaN();
    CHECK(try_create(good, &o) == RAVAC_ERROR_INVALID_ARGUMENT);
    std::memset(&o, 0, sizeof o);
    o.geodesic_graph = 7;
    CHECK(try_create(good, &o) == RAVAC_ERROR_INVALID_ARGUMENT);
    std::memset(&o, 0, sizeof o);
    o.base_vertex_count = -3;
    CHECK(try_create(good, &o) == RAVAC_ERROR_INVALID_ARGUMENT);
    std::memset(&o, 0, sizeof o);
    CountingAllocator counter;
    o.hooks.allocator = counter.get();
    o.hooks.allocator.deallocate = nullptr;
    CHECK(try_create(good, &o) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(counter.live == 0);

    /* NULL handles are harmless */
    ravac_shape_destroy(nullptr);
    CHECK(ravac_shape_vertex_count(nullptr) == 0);
    CHECK(ravac_shape_extremity_count(nullptr) == 0);
    CHECK(ravac_shape_extremities(nullptr) == nullptr);
}

TEST_CASE("accepted oddities: degenerate and duplicate triangles, isolated vertices, non-manifold edges")
{
    TestMesh m = make_plane(6, 6, 2);
    TestMesh odd = m;
    /* a degenerate triangle, every triangle once more, flipped */
    odd.indices.insert(odd.indices.end(), {0u, 0u, 1u});
    size_t n = m.indices.size();
    for (size_t i = 0; i < n; i += 3) {
        odd.indices.push_back(m.indices[i]);
        odd.indices.push_back(m.indices[i + 2]);
        odd.indices.push_back(m.indices[i + 1]);
    }
    /* a fin on an interior edge: three triangles share it */
    odd.positions.insert(odd.positions.end(), {0.5f, 0.5f, 1.0f});
    uint32_t fin = (uint32_t)odd.vertex_count() - 1;
    odd.indices.insert(odd.indices.end(), {m.indices[0], m.indices[1], fin});
    /* an isolated vertex */
    odd.positions.insert(odd.positions.end(), {5.0f, 5.0f, 5.0f});
    uint32_t lonely = (uint32_t)odd.vertex_count() - 1;

    ShapeHolder a(create_shape(m)), b(create_shape(odd));
    REQUIRE(a.shape);
    REQUIRE(b.shape);
    CHECK(ravac_shape_vertex_count(b.shape) == odd.vertex_count());
    /* duplicates (also flipped) count once (twice would be 2x); the fin adds a little */
    CHECK(ravac_shape_area(b.shape) > ravac_shape_area(a.shape));
    CHECK(ravac_shape_area(b.shape) < ravac_shape_area(a.shape) * 1.3f);
    std::vector<float> da(m.vertex_count()), db(odd.vertex_count());
    uint32_t src = 7;
    REQUIRE(ravac_shape_geodesics(a.shape, &src, 1, da.data()) == RAVAC_OK);
    REQUIRE(ravac_shape_geodesics(b.shape, &src, 1, db.data()) == RAVAC_OK);
    for (size_t i = 0; i < m.vertex_count(); ++i) CHECK(db[i] == doctest::Approx(da[i]));
    CHECK(std::isinf(db[lonely]));
    CHECK(std::isfinite(db[fin]));
    uint32_t from_lonely = lonely;
    REQUIRE(ravac_shape_geodesics(b.shape, &from_lonely, 1, db.data()) == RAVAC_OK);
    CHECK(db[lonely] == 0.0f);
    CHECK(std::isinf(db[0]));
}

TEST_CASE("interleaved vertex buffers: the stride is honoured")
{
    TestMesh m = make_plane(7, 5, 3);
    std::vector<float> inter;
    for (size_t i = 0; i < m.vertex_count(); ++i) {
        inter.insert(inter.end(), {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]});
        inter.insert(inter.end(), {9.0f, -1.0f, 0.5f, 2.0f, 7.0f}); /* normal, uv ... */
    }
    ravac_mesh_desc d = m.desc();
    d.positions = inter.data();
    d.position_stride = 8 * sizeof(float);
    ravac_shape *s = nullptr;
    REQUIRE(ravac_shape_create(&d, nullptr, &s) == RAVAC_OK);
    ShapeHolder hs(s), plain(create_shape(m));
    std::vector<float> a(m.vertex_count()), b(m.vertex_count());
    uint32_t src = 3;
    ravac_shape_geodesics(s, &src, 1, a.data());
    ravac_shape_geodesics(plain.shape, &src, 1, b.data());
    for (size_t i = 0; i < a.size(); ++i) CHECK(a[i] == b[i]);
}

TEST_CASE("welding: a seam of duplicated positions does not cut the surface")
{
    /* split the grid along column 3: vertices of that column get a copy, used by the
       triangles on its right side, as an engine does for a UV seam */
    const int nx = 8, ny = 6;
    TestMesh m = make_plane(nx, ny, 4);
    TestMesh split = m;
    std::vector<uint32_t> copy_of(m.vertex_count(), RAVAC_NO_MATCH);
    for (int j = 0; j < ny; ++j) {
        uint32_t v = (uint32_t)(j * nx + 3);
        copy_of[v] = (uint32_t)split.vertex_count();
        split.positions.insert(split.positions.end(), {m.positions[3 * v], m.positions[3 * v + 1], -0.0f});
    }
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        bool right = false;
        for (int k = 0; k < 3; ++k) right |= (m.indices[t + k] % nx) > 3;
        if (!right) continue;
        for (int k = 0; k < 3; ++k)
            if (copy_of[m.indices[t + k]] != RAVAC_NO_MATCH) split.indices[t + k] = copy_of[m.indices[t + k]];
    }
    ShapeHolder a(create_shape(m)), b(create_shape(split));
    REQUIRE(a.shape);
    REQUIRE(b.shape);
    CHECK(ravac_shape_vertex_count(b.shape) == split.vertex_count());
    std::vector<float> da(m.vertex_count()), db(split.vertex_count());
    uint32_t src = 1; /* left of the seam */
    ravac_shape_geodesics(a.shape, &src, 1, da.data());
    ravac_shape_geodesics(b.shape, &src, 1, db.data());
    for (size_t i = 0; i < m.vertex_count(); ++i) CHECK(db[i] == doctest::Approx(da[i]).epsilon(1e-6));
    for (size_t i = 0; i < m.vertex_count(); ++i)
        if (copy_of[i] != RAVAC_NO_MATCH) CHECK(db[copy_of[i]] == db[i]);
    /* a source given as the copy is the same source */
    uint32_t copy_src = copy_of[3];
    ravac_shape_geodesics(b.shape, &copy_src, 1, db.data());
    uint32_t orig_src = 3;
    ravac_shape_geodesics(a.shape, &orig_src, 1, da.data());
    for (size_t i = 0; i < m.vertex_count(); ++i) CHECK(db[i] == doctest::Approx(da[i]).epsilon(1e-6));
    /* without welding the cut would show: the far side would be reached only around */
    CHECK(ravac_shape_diameter(b.shape) == doctest::Approx(ravac_shape_diameter(a.shape)));
}

TEST_CASE("components: distances across components are infinite")
{
    TestMesh m = make_plane(6, 6, 5);
    TestMesh two = m;
    TestMesh big = make_plane(9, 9, 6);
    for (float &p : big.positions) p *= 3.0f;
    append_mesh(two, big, 10.0f);
    ShapeHolder s(create_shape(two));
    REQUIRE(s.shape);
    std::vector<float> d(two.vertex_count());
    uint32_t src = 0;
    REQUIRE(ravac_shape_geodesics(s.shape, &src, 1, d.data()) == RAVAC_OK);
    for (size_t i = 0; i < two.vertex_count(); ++i) {
        if (i < m.vertex_count()) CHECK(std::isfinite(d[i]));
        else CHECK(std::isinf(d[i]));
    }
    /* the diameter is that of the larger component (3x the small one's square: ~3*sqrt2) */
    CHECK(ravac_shape_diameter(s.shape) > 3.9f);
    CHECK(ravac_shape_diameter(s.shape) < 4.6f);
    /* a multi-source field from both components reaches everything */
    uint32_t both[2] = {0, (uint32_t)m.vertex_count()};
    REQUIRE(ravac_shape_geodesics(s.shape, both, 2, d.data()) == RAVAC_OK);
    for (float x : d) CHECK(std::isfinite(x));
}

/* A shape keeps the distance fields of its first 32 extremities only (the ones a match
   reads): 2000 separate triangles give 2000 extremities, and one field each over the 6000
   vertices was 48 MB (20000 triangles: 4.8 GB). Measured now: 1.15 MB. */
TEST_CASE("components: a shape of many components keeps the fields of 32 extremities")
{
    TestMesh m;
    const uint32_t count = 2000;
    for (uint32_t i = 0; i < count; ++i) {
        const float x = (float)(i % 50), y = (float)(i / 50), size = 0.3f + 0.01f * (float)(i % 7);
        m.positions.insert(m.positions.end(), {x, y, 0, x + size, y, 0, x, y + size, 0.1f});
        m.indices.insert(m.indices.end(), {3 * i, 3 * i + 1, 3 * i + 2});
    }
    ShapeHolder s(create_shape(m));
    REQUIRE(s.shape);
    const size_t v = m.vertex_count();
    CHECK(ravac_shape_extremity_count(s.shape) > 32);
    CHECK(ravac_shape_memory(s.shape) < 4 * 32 * v + 200 * v);
    CHECK(ravac_shape_memory(s.shape) <
          ravac_estimate_shape_memory(v, count, ravac_shape_extremity_count(s.shape), 0));
}

/* One creation of mesh with the given hooks, the shape destroyed again. */
static RunResult create_once(const TestMesh &mesh, const ravac_hooks &hooks)
{
    ravac_shape_options o;
    std::memset(&o, 0, sizeof o);
    o.hooks = hooks;
    ravac_status st;
    ravac_shape *t = create_shape(mesh, &o, &st);
    ravac_shape_destroy(t);
    return RunResult{st, t != nullptr};
}

static void fail_every_allocation(const TestMesh &mesh)
{
    check_every_allocation_failure(
        [&](ravac_allocator allocator) {
            ravac_hooks hooks{};
            hooks.allocator = allocator;
            return create_once(mesh, hooks);
        },
        6);
}

TEST_CASE("allocation failure at every allocation of a shape creation (synthetic)")
{
    fail_every_allocation(make_sphere(3, 7));
}

TEST_CASE("allocation failure at every allocation of a shape creation (corpus mesh)")
{
    if (corpus_dir().empty()) {
        report_skip("allocation failure on tosca-lowres/horse0");
        return;
    }
    TestMesh m;
    REQUIRE(load_obj("meshes/tosca-lowres/horse0.obj", m));
    fail_every_allocation(m);
}

TEST_CASE("progress reports stages and cancellation returns CANCELLED with nothing leaked")
{
    TestMesh m = make_sphere(3, 8);
    check_every_cancellation([&](const ravac_hooks &hooks) { return create_once(m, hooks); }, 2);
}

TEST_CASE("shape: coordinates beyond RAVAC_MAX_COORDINATE are INVALID_MESH (fuzzer finding)")
{
    /* 1e38 and -1e38 on one axis made areas and the centroid non-finite, and the diameter
       sweep then started from no vertex at all (tests/fuzz/regressions/huge-coordinates) */
    TestMesh m = make_sphere(2, 7);
    for (size_t i = 0; i < m.positions.size(); ++i) m.positions[i] *= 300.0f;
    TestMesh huge = m;
    huge.positions[3 * 5 + 1] = -1.27e38f;
    huge.positions[3 * 9 + 1] = 7.1e37f;
    ravac_mesh_desc d = huge.desc();
    ravac_shape *s = nullptr;
    CHECK(ravac_shape_create(&d, nullptr, &s) == RAVAC_ERROR_INVALID_MESH);
    CHECK(s == nullptr);
    huge.positions[3 * 5 + 1] = -2.0f * RAVAC_MAX_COORDINATE;
    huge.positions[3 * 9 + 1] = 0.0f;
    d = huge.desc();
    CHECK(ravac_shape_create(&d, nullptr, &s) == RAVAC_ERROR_INVALID_MESH);
    /* large but allowed: a shape, with a finite diameter */
    for (size_t i = 0; i < m.positions.size(); ++i) m.positions[i] *= 1e9f / 300.0f;
    d = m.desc();
    REQUIRE(ravac_shape_create(&d, nullptr, &s) == RAVAC_OK);
    CHECK(std::isfinite(ravac_shape_diameter(s)));
    CHECK(ravac_shape_diameter(s) > 1e9f);
    ravac_shape_destroy(s);
}
