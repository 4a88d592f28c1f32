/* RAVAC matching (sections 4-6): a known answer on synthetic shapes (a body and a copy with
   one limb removed and the rest scaled by 2), determinism with and without threads,
   cancellation, allocation failure, options and their defaults. */
#include <doctest/doctest.h>

#include "test_util.h"

#include <cmath>
#include <cstring>

namespace {

struct CorrespondenceHolder {
    ravac_correspondence *c = nullptr;
    ~CorrespondenceHolder() { ravac_correspondence_destroy(c); }
};

/* Source: a body with 6 spikes of different lengths. Target: the same sphere with spike 2
   left out, scaled by 2 and moved. Vertex ids are shared, so the truth is the identity,
   except on the missing spike (no counterpart). */
struct KnownPair {
    TestMesh source, target;
    std::vector<uint32_t> tips, truth;
    uint32_t removed_tip;
    ShapeHolder s, t;
    explicit KnownPair(int level = 4, int limbs = 6)
    {
        source = make_hedgehog(level, limbs, &tips, 21);
        TestMesh five = source;
        /* flatten spike 2 back to the sphere */
        TestMesh sphere = make_sphere(level, 21, 0.2f);
        target = five;
        removed_tip = tips[2];
        const float *d = &sphere.positions[3 * removed_tip];
        truth.assign(source.vertex_count(), 0);
        for (size_t v = 0; v < target.vertex_count(); ++v) {
            const float *p = &sphere.positions[3 * v];
            double dot = (p[0] * d[0] + p[1] * d[1] + p[2] * d[2]);
            double ang = std::acos(std::max(-1.0, std::min(1.0, dot)));
            truth[v] = ang < 0.6 ? RAVAC_NO_MATCH : (uint32_t)v;
            if (ang < 0.6)
                for (int k = 0; k < 3; ++k) target.positions[3 * v + k] = sphere.positions[3 * v + k];
        }
        const float shift[3] = {3.0f, -1.0f, 0.5f};
        transform_mesh(target, 0.4, 2.0f, shift);
        s.shape = create_shape(source);
        t.shape = create_shape(target);
    }
};

} // namespace

TEST_CASE("match: a body and a scaled copy with a limb removed")
{
    KnownPair k;
    REQUIRE(k.s.shape);
    REQUIRE(k.t.shape);
    CorrespondenceHolder c;
    REQUIRE(ravac_match(k.s.shape, k.t.shape, nullptr, &c.c) == RAVAC_OK);
    size_t n = ravac_correspondence_extremity_count(c.c);
    const ravac_pair *p = ravac_correspondence_extremities(c.c);
    CHECK(n >= 4);
    CHECK(n <= 6);
    double err = 1;
    size_t evaluated = 0;
    REQUIRE(ravac_geodesic_error(k.t.shape, p, n, k.truth.data(), &err, &evaluated) == RAVAC_OK);
    CHECK(evaluated >= 4);
    CHECK(err < 0.05);
    /* the removed spike's tip is left unmatched */
    std::vector<float> d(k.source.vertex_count());
    ravac_shape_geodesics(k.s.shape, &k.removed_tip, 1, d.data());
    for (size_t i = 0; i < n; ++i) {
        CHECK(d[p[i].source] > 0.1f * ravac_shape_diameter(k.s.shape));
        CHECK(p[i].confidence >= 0.0f);
        CHECK(p[i].confidence <= 1.0f);
        if (i) CHECK(p[i].confidence <= p[i - 1].confidence);
    }
    /* one-to-one */
    for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j) {
            CHECK(p[i].source != p[j].source);
            CHECK(p[i].target != p[j].target);
        }
    ravac_match_stats st;
    REQUIRE(ravac_correspondence_stats(c.c, &st) == RAVAC_OK);
    CHECK(st.generators[3] > 0);
    CHECK(st.maps_voted > 0);
}

TEST_CASE("match: the same bits with and without a threaded parallel_for")
{
    KnownPair k;
    ravac_match_options o;
    std::memset(&o, 0, sizeof o);
    CorrespondenceHolder a, b;
    REQUIRE(ravac_match(k.s.shape, k.t.shape, &o, &a.c) == RAVAC_OK);
    o.hooks.parallel_for = thread_parallel_for;
    o.hooks.user = (void *)(intptr_t)4;
    REQUIRE(ravac_match(k.s.shape, k.t.shape, &o, &b.c) == RAVAC_OK);
    size_t n = ravac_correspondence_extremity_count(a.c);
    REQUIRE(n == ravac_correspondence_extremity_count(b.c));
    CHECK(std::memcmp(ravac_correspondence_extremities(a.c), ravac_correspondence_extremities(b.c),
                      n * sizeof(ravac_pair)) == 0);
}

/* One match of k with the given hooks, its result destroyed. */
static RunResult match_once(const KnownPair &k, const ravac_hooks &hooks)
{
    ravac_match_options o;
    std::memset(&o, 0, sizeof o);
    o.hooks = hooks;
    ravac_correspondence *c = reinterpret_cast<ravac_correspondence *>(&o); /* must become NULL */
    ravac_status st = ravac_match(k.s.shape, k.t.shape, &o, &c);
    bool has = c != nullptr;
    if (st == RAVAC_OK) ravac_correspondence_destroy(c); /* on failure c must be NULL */
    return RunResult{st, has};
}

TEST_CASE("match: cancellation at every progress call, nothing leaked")
{
    KnownPair k(3, 5); /* 642 vertices, 5 spikes: many runs */
    check_every_cancellation([&](const ravac_hooks &hooks) { return match_once(k, hooks); }, 4);
}

TEST_CASE("match: allocation failure at every allocation, nothing leaked")
{
    KnownPair k(3, 5);
    check_every_allocation_failure(
        [&](ravac_allocator allocator) {
            ravac_hooks hooks{};
            hooks.allocator = allocator;
            return match_once(k, hooks);
        },
        10);
}

TEST_CASE("match: options, defaults and bad arguments")
{
    ravac_match_options o;
    std::memset(&o, 0, sizeof o);
    ravac_match_options_default(&o);
    CHECK(o.generator_threshold == RAVAC_DEFAULT_GENERATOR_THRESHOLD);
    CHECK(o.max_tuple == RAVAC_DEFAULT_MAX_TUPLE);
    CHECK(o.region_area_ratio == RAVAC_DEFAULT_REGION_AREA_RATIO);
    CHECK(o.dense_radius_factor == RAVAC_DEFAULT_DENSE_RADIUS_FACTOR);
    CHECK(o.confidence_jump == RAVAC_DEFAULT_CONFIDENCE_JUMP);
    CHECK(o.outlier_jump == RAVAC_DEFAULT_OUTLIER_JUMP);
    CHECK(o.max_generators == RAVAC_DEFAULT_MAX_GENERATORS);
    CHECK(o.vote_scale == RAVAC_DEFAULT_VOTE_SCALE);
    CHECK(o.vote_prior == RAVAC_DEFAULT_VOTE_PRIOR);
    CHECK(o.flip_tolerance == RAVAC_DEFAULT_FLIP_TOLERANCE);
    CHECK(o.flags == 0u);
    /* a zero struct and the resolved defaults give the same result */
    KnownPair k;
    CorrespondenceHolder a, b;
    REQUIRE(ravac_match(k.s.shape, k.t.shape, nullptr, &a.c) == RAVAC_OK);
    REQUIRE(ravac_match(k.s.shape, k.t.shape, &o, &b.c) == RAVAC_OK);
    size_t n = ravac_correspondence_extremity_count(a.c);
    REQUIRE(n == ravac_correspondence_extremity_count(b.c));
    CHECK(std::memcmp(ravac_correspondence_extremities(a.c), ravac_correspondence_extremities(b.c),
                      n * sizeof(ravac_pair)) == 0);

    ravac_correspondence *c = nullptr;
    CHECK(ravac_match(nullptr, k.t.shape, nullptr, &c) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_match(k.s.shape, nullptr, nullptr, &c) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_match(k.s.shape, k.t.shape, nullptr, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);
    struct Bad {
        void (*set)(ravac_match_options &);
    };
    const Bad bad[] = {
        {[](ravac_match_options &x) { x.generator_threshold = -1; }},
        {[](ravac_match_options &x) { x.max_tuple = 1; }},
        {[](ravac_match_options &x) { x.max_tuple = 6; }},
        {[](ravac_match_options &x) { x.region_area_ratio = 0.5f; }},
        {[](ravac_match_options &x) { x.dense_radius_factor = NAN; }},
        {[](ravac_match_options &x) { x.confidence_jump = -2; }},
        {[](ravac_match_options &x) { x.outlier_jump = INFINITY; }},
        {[](ravac_match_options &x) { x.vote_scale = -1; }},
        {[](ravac_match_options &x) { x.vote_prior = NAN; }},
        {[](ravac_match_options &x) { x.flip_tolerance = 1.5f; }},
    };
    for (const Bad &b2 : bad) {
        ravac_match_options x;
        std::memset(&x, 0, sizeof x);
        b2.set(x);
        c = reinterpret_cast<ravac_correspondence *>(&x);
        CHECK(ravac_match(k.s.shape, k.t.shape, &x, &c) == RAVAC_ERROR_INVALID_ARGUMENT);
        CHECK(c == nullptr);
    }
    CHECK(ravac_correspondence_extremity_count(nullptr) == 0);
    CHECK(ravac_correspondence_extremities(nullptr) == nullptr);
    ravac_match_stats st;
    CHECK(ravac_correspondence_stats(nullptr, &st) == RAVAC_ERROR_INVALID_ARGUMENT);
    ravac_correspondence_destroy(nullptr);
}

TEST_CASE("match: fewer than three extremities is a status")
{
    ravac_shape_options so;
    std::memset(&so, 0, sizeof so);
    so.minima = RAVAC_MINIMA_NONE;
    TestMesh two = make_hedgehog(4, 2, nullptr, 5);
    ShapeHolder a(create_shape(two, &so));
    REQUIRE(a.shape);
    REQUIRE(ravac_shape_extremity_count(a.shape) < 3);
    KnownPair k;
    ravac_correspondence *c = nullptr;
    CHECK(ravac_match(a.shape, k.t.shape, nullptr, &c) == RAVAC_ERROR_TOO_FEW_EXTREMITIES);
    CHECK(c == nullptr);
    CHECK(ravac_match(k.s.shape, a.shape, nullptr, &c) == RAVAC_ERROR_TOO_FEW_EXTREMITIES);
}

TEST_CASE("match: ablations run and keep the output contract")
{
    KnownPair k(3, 5); /* 642 vertices, 5 spikes: many runs */
    for (unsigned flags : {RAVAC_ABLATE_PRUNING, RAVAC_ABLATE_RANKING, RAVAC_VOTE_SUM, RAVAC_INTRINSIC_ONLY}) {
        ravac_match_options o;
        std::memset(&o, 0, sizeof o);
        o.flags = flags;
        CorrespondenceHolder c;
        REQUIRE(ravac_match(k.s.shape, k.t.shape, &o, &c.c) == RAVAC_OK);
        size_t n = ravac_correspondence_extremity_count(c.c);
        const ravac_pair *p = ravac_correspondence_extremities(c.c);
        for (size_t i = 0; i < n; ++i) {
            CHECK(p[i].confidence >= 0.0f);
            CHECK(p[i].confidence <= 1.0f);
            for (size_t j = i + 1; j < n; ++j) CHECK(p[i].target != p[j].target);
        }
        ravac_match_stats st;
        ravac_correspondence_stats(c.c, &st);
        if (flags == RAVAC_ABLATE_RANKING) CHECK(st.qualified_pairs == st.source_extremities * st.target_extremities);
    }
}
