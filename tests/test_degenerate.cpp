/* Degenerate and hostile geometry through the whole pipeline (shape, match, dense map, vertex
   map). Each case gives a status or a sensible result; what each gives is asserted and is
   what ravac.h documents:
     all vertices coincident           INVALID_MESH (no triangle with area)
     one triangle                      a shape; matching it: TOO_FEW_EXTREMITIES
     a flat sheet, a needle            a shape; a match of either with itself is OK or
                                       TOO_FEW_EXTREMITIES, and an OK result keeps the contract
     two disconnected copies of a body matched to one copy: OK; no pair or map entry joins
                                       unreachable parts (the map stays on the copy matched)
     a body plus 1000 isolated vertices the same extremity pairs as the clean body; the isolated
                                       vertices get RAVAC_NO_MATCH in the vertex map
     every triangle duplicated/flipped the same result as the clean mesh, bit for bit */
#include <doctest/doctest.h>

#include "test_util.h"

#include <cstring>

namespace {

struct Match {
    ravac_status status = RAVAC_ERROR_INVALID_ARGUMENT;
    std::vector<ravac_pair> extremities, dense;
    std::vector<uint32_t> map;
};

/* Creates both shapes and matches them; REQUIREs both shapes. */
Match match_meshes(const TestMesh &a, const TestMesh &b)
{
    ShapeHolder sa, sb;
    sa.shape = create_shape(a);
    sb.shape = create_shape(b);
    REQUIRE(sa.shape);
    REQUIRE(sb.shape);
    Match m;
    ravac_correspondence *c = nullptr;
    m.status = ravac_match(sa.shape, sb.shape, nullptr, &c);
    if (m.status != RAVAC_OK) {
        CHECK(c == nullptr);
        return m;
    }
    const ravac_pair *e = ravac_correspondence_extremities(c), *d = ravac_correspondence_dense(c);
    m.extremities.assign(e, e + ravac_correspondence_extremity_count(c));
    m.dense.assign(d, d + ravac_correspondence_dense_count(c));
    const uint32_t *map = ravac_correspondence_vertex_map(c);
    REQUIRE(map);
    m.map.assign(map, map + a.vertex_count());
    ravac_correspondence_destroy(c);
    /* the contract of every successful match */
    for (const std::vector<ravac_pair> *list : {&m.extremities, &m.dense})
        for (const ravac_pair &p : *list) {
            CHECK(p.source < a.vertex_count());
            CHECK(p.target < b.vertex_count());
            CHECK(p.confidence >= 0.0f);
            CHECK(p.confidence <= 1.0f);
        }
    for (uint32_t t : m.map) CHECK((t == RAVAC_NO_MATCH || t < b.vertex_count()));
    return m;
}

bool same_pairs(const std::vector<ravac_pair> &x, const std::vector<ravac_pair> &y)
{
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof x[0]) == 0);
}

} // namespace

TEST_CASE("degenerate: all vertices coincident is INVALID_MESH")
{
    TestMesh m = make_sphere(2, 3);
    for (size_t i = 0; i < m.positions.size(); ++i) m.positions[i] = 0.25f;
    ravac_mesh_desc d = m.desc();
    ravac_shape *s = reinterpret_cast<ravac_shape *>(&d);
    CHECK(ravac_shape_create(&d, nullptr, &s) == RAVAC_ERROR_INVALID_MESH);
    CHECK(s == nullptr);
}

TEST_CASE("degenerate: one triangle has too few extremities to match")
{
    TestMesh t;
    t.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    t.indices = {0, 1, 2};
    ShapeHolder s;
    s.shape = create_shape(t);
    REQUIRE(s.shape);
    CHECK(ravac_shape_extremity_count(s.shape) < 3);
    ravac_correspondence *c = nullptr;
    CHECK(ravac_match(s.shape, s.shape, nullptr, &c) == RAVAC_ERROR_TOO_FEW_EXTREMITIES);
    CHECK(c == nullptr);
}

TEST_CASE("degenerate: a flat sheet and a needle give a status or keep the contract")
{
    TestMesh sheet = make_plane(30, 30, 5), needle = make_cylinder(6, 200, 0.002f, 1.0f, 6);
    for (const TestMesh *m : {&sheet, &needle}) {
        Match r = match_meshes(*m, *m);
        CHECK((r.status == RAVAC_OK || r.status == RAVAC_ERROR_TOO_FEW_EXTREMITIES));
    }
}

TEST_CASE("degenerate: two disconnected copies matched to one copy")
{
    TestMesh one = make_hedgehog(3, 5, nullptr, 41), two = one;
    append_mesh(two, one, 5.0f); /* vertices [n, 2n) are the second copy */
    Match r = match_meshes(two, one);
    REQUIRE(r.status == RAVAC_OK);
    REQUIRE(r.extremities.size() >= 3);
    /* the extremities of both copies compete; the pairs come from one of them */
    size_t n = one.vertex_count(), first = 0;
    for (const ravac_pair &p : r.extremities) first += p.source < n;
    CHECK((first == 0 || first == r.extremities.size()));
    /* the vertex map stays on the copy the extremities chose */
    bool on_first = first > 0;
    size_t mapped_other = 0, mapped_chosen = 0;
    for (size_t v = 0; v < 2 * n; ++v) {
        if (r.map[v] == RAVAC_NO_MATCH) continue;
        if ((v < n) == on_first) ++mapped_chosen;
        else ++mapped_other;
    }
    CHECK(mapped_other == 0);
    CHECK(mapped_chosen > n / 2);
}

TEST_CASE("degenerate: a thousand isolated vertices change nothing and stay unmatched")
{
    TestMesh body = make_hedgehog(3, 5, nullptr, 43), noisy = body;
    Rng rng(9);
    for (int i = 0; i < 1000; ++i)
        for (int k = 0; k < 3; ++k) noisy.positions.push_back((float)(rng.next() % 1000) / 250.0f - 2.0f);
    Match clean = match_meshes(body, body), with = match_meshes(noisy, body);
    REQUIRE(clean.status == RAVAC_OK);
    REQUIRE(with.status == RAVAC_OK);
    CHECK(same_pairs(clean.extremities, with.extremities));
    for (size_t v = body.vertex_count(); v < noisy.vertex_count(); ++v) CHECK(with.map[v] == RAVAC_NO_MATCH);
}

TEST_CASE("degenerate: every triangle duplicated and flipped gives the clean result")
{
    TestMesh body = make_hedgehog(3, 5, nullptr, 47), doubled = body;
    for (size_t t = 0; t < body.triangle_count(); ++t) {
        const uint32_t *f = &body.indices[3 * t];
        uint32_t dup[6] = {f[0], f[1], f[2], f[2], f[1], f[0]};
        doubled.indices.insert(doubled.indices.end(), dup, dup + 6);
    }
    Match clean = match_meshes(body, body), twice = match_meshes(doubled, doubled);
    REQUIRE(clean.status == RAVAC_OK);
    REQUIRE(twice.status == RAVAC_OK);
    CHECK(same_pairs(clean.extremities, twice.extremities));
    CHECK(same_pairs(clean.dense, twice.dense));
    CHECK(clean.map == twice.map);
}

TEST_CASE("degenerate: many congruent components keep the ranking bounded (fuzzer finding)")
{
    /* copies of one small body: every triplet of extremities has exact twins, so no
       generator threshold separates them; the level must stop shrinking it (it reached
       1e-155 before RAVAC__MAX_REBUILDS, and then 0 with an empty level) and keep max_generators */
    TestMesh one = make_hedgehog(2, 4, nullptr, 51), many = one;
    for (int copy = 1; copy < 10; ++copy) append_mesh(many, one, 4.0f * (float)copy);
    ShapeHolder s;
    s.shape = create_shape(many);
    REQUIRE(s.shape);
    REQUIRE(ravac_shape_extremity_count(s.shape) >= 30);
    ravac_match_options o;
    std::memset(&o, 0, sizeof o);
    o.max_generators = 16; /* fewer than the exact ties (56 here) */
    ravac_correspondence *c = nullptr;
    REQUIRE(ravac_match(s.shape, s.shape, &o, &c) == RAVAC_OK);
    ravac_match_stats st;
    REQUIRE(ravac_correspondence_stats(c, &st) == RAVAC_OK);
    CHECK(st.generators[3] == 16); /* full: the first 16 kept, not an ever smaller threshold */
    CHECK(ravac_correspondence_extremity_count(c) >= 3);
    ravac_correspondence_destroy(c);
}
