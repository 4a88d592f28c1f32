/* ravac.hpp: the C++ layer gives the same results as the C API, throws ravac::Error with
   the status, has non-throwing twins, routes lambdas to the hooks, and is move-only. */
#include <doctest/doctest.h>

#include "ravac.hpp"
#include "test_util.h"

#include <cstring>
#include <type_traits>

static_assert(!std::is_copy_constructible<ravac::Shape>::value, "Shape is move-only");
static_assert(std::is_nothrow_move_constructible<ravac::Shape>::value, "Shape moves");
static_assert(!std::is_copy_constructible<ravac::Correspondence>::value, "move-only");

TEST_CASE("C++ layer: the same pairs as the C API, through lambdas and threads")
{
    TestMesh a = make_hedgehog(3, 5, nullptr, 31), b = make_hedgehog(3, 5, nullptr, 32);
    ravac::Shape sa = ravac::Shape::create(a.desc()), sb = ravac::Shape::create(b.desc());
    CHECK(sa.vertex_count() == a.vertex_count());
    CHECK(sa.extremities().size() == ravac_shape_extremity_count(sa.get()));
    ravac::MatchOptions mo;
    int calls = 0;
    mo.hooks.progress = [&](float, const char *) { ++calls; return false; };
    mo.hooks.parallel_for = ravac::thread_parallel_for(3);
    ravac::Correspondence c = ravac::match(sa, sb, mo);
    CHECK(calls > 0);
    ravac_correspondence *plain = nullptr;
    REQUIRE(ravac_match(sa.get(), sb.get(), nullptr, &plain) == RAVAC_OK);
    REQUIRE(c.extremities().size() == ravac_correspondence_extremity_count(plain));
    CHECK(std::memcmp(c.extremities().data(), ravac_correspondence_extremities(plain),
                      c.extremities().size() * sizeof(ravac_pair)) == 0);
    REQUIRE(c.dense().size() == ravac_correspondence_dense_count(plain));
    CHECK(std::memcmp(c.dense().data(), ravac_correspondence_dense(plain),
                      c.dense().size() * sizeof(ravac_pair)) == 0);
    REQUIRE(c.vertex_map().size() == a.vertex_count());
    CHECK(std::memcmp(c.vertex_map().data(), ravac_correspondence_vertex_map(plain),
                      a.vertex_count() * sizeof(uint32_t)) == 0);
    ravac_correspondence_destroy(plain);
    CHECK(c.stats().maps_voted > 0);
    ravac::Correspondence moved = std::move(c);
    CHECK(moved);
    CHECK(!c);
    std::vector<float> d = sa.geodesics({0});
    CHECK(d[0] == 0.0f);
}

TEST_CASE("C++ layer: errors carry the status; non-throwing twins return it")
{
    TestMesh m = make_plane(4, 4, 1);
    ravac_mesh_desc bad = m.desc();
    bad.position_stride = 5;
    try {
        ravac::Shape::create(bad);
        CHECK(false);
    } catch (const ravac::Error &e) {
        CHECK(e.status() == RAVAC_ERROR_INVALID_ARGUMENT);
        CHECK(std::string(e.what()) == ravac_status_string(RAVAC_ERROR_INVALID_ARGUMENT));
    }
    ravac::Shape s;
    CHECK(ravac::Shape::try_create(bad, ravac::ShapeOptions(), s) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(!s);
    ravac::ShapeOptions cancel;
    cancel.hooks.progress = [](float, const char *) { return true; };
    CHECK(ravac::Shape::try_create(m.desc(), cancel, s) == RAVAC_ERROR_CANCELLED);
    REQUIRE(ravac::Shape::try_create(m.desc(), ravac::ShapeOptions(), s) == RAVAC_OK);
    ravac::Correspondence c;
    ravac::MatchOptions bad_match;
    bad_match.max_tuple = 9;
    CHECK(ravac::try_match(s, s, bad_match, c) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(!c);
    try {
        ravac::match(s, s, bad_match);
        CHECK(false);
    } catch (const ravac::Error &e) {
        CHECK(e.status() == RAVAC_ERROR_INVALID_ARGUMENT);
    }
}
