/* White-box checks of internal mechanisms that the public API cannot observe: this file
   holds a private copy of the implementation (RAVAC_STATIC), so its static functions are
   callable here. It includes nothing else of the project's. */
#define RAVAC_STATIC
#define RAVAC_IMPLEMENTATION
#include "ravac.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <vector>

/* A side whose extremity geodesics are the distances between points p (3 per point). */
static void points_side(ravac__side &side, const std::vector<double> &p)
{
    const uint32_t n = (uint32_t)(p.size() / 3);
    std::memset(&side, 0, sizeof side);
    side.n = n;
    for (uint32_t i = 0; i < n; ++i) {
        side.is_max[i] = 1;
        for (uint32_t j = 0; j < n; ++j) {
            double d = 0.0;
            for (int k = 0; k < 3; ++k) d += (p[3 * i + k] - p[3 * j + k]) * (p[3 * i + k] - p[3 * j + k]);
            side.g[i * RAVAC__MAX_MATCH + j] = std::sqrt(d);
        }
    }
}

/* A side whose extremity geodesics are the distances between random points. */
static void random_side(ravac__side &side, uint32_t n, std::mt19937 &rng)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> p(3 * n);
    for (double &x : p) x = u(rng);
    points_side(side, p);
}

/* The levels as a build from scratch makes them: every rebuild starts with an empty set
   at the start of the scan (the method before rebuilds resumed). *rebuilt counts the
   levels that needed at least two rebuilds. */
static void levels_from_scratch(const ravac__side &S, const ravac__side &T, const ravac__match_config &cfg,
                                std::vector<std::vector<uint64_t>> &out, int *rebuilt, ravac__pool *pool)
{
    ravac__binomials bin;
    ravac__keyset level[RAVAC__MAX_K + 1];
    std::memset(level, 0, sizeof level);
    ravac__binomials_init(&bin);
    out.assign(RAVAC__MAX_K + 1, {});
    *rebuilt = 0;
    for (int k = 3; k <= cfg.max_tuple; ++k) {
        double tau = cfg.generator_threshold, *cons_s = nullptr, *cons_t = nullptr;
        if (k > 3) {
            REQUIRE(ravac__consistency_table(&S, k, &bin, &cons_s, pool) == RAVAC_OK);
            REQUIRE(ravac__consistency_table(&T, k, &bin, &cons_t, pool) == RAVAC_OK);
        }
        for (int rebuilds = 0;; ++rebuilds) {
            ravac__build_cursor cursor;
            ravac__gaps gaps;
            int full = 0;
            std::memset(&cursor, 0, sizeof cursor);
            std::memset(&gaps, 0, sizeof gaps);
            std::memset(&level[k], 0, sizeof level[k]);
            ravac_status status =
                k == 3 ? ravac__generators3(&S, &T, tau, cfg.max_generators, &cursor, &gaps, &level[3], &full, pool)
                       : ravac__generators_grow(&S, &T, &level[k - 1], tau, cfg.max_generators, &bin, cons_s,
                                                cons_t, &cursor, &gaps, &level[k], &full, pool);
            REQUIRE(status == RAVAC_OK);
            if (!full || rebuilds == RAVAC__MAX_REBUILDS) {
                if (rebuilds >= 2) ++*rebuilt;
                break;
            }
            tau *= 0.7;
        }
        out[k].assign(level[k].list, level[k].list + level[k].count);
    }
}

TEST_CASE("a rebuilt generator level resumes its scan and keeps what a build from scratch keeps")
{
    std::mt19937 rng(7);
    int cases_with_rebuilds = 0;
    for (int trial = 0; trial < 12; ++trial) {
        CAPTURE(trial);
        ravac__side S, T;
        random_side(S, 9 + (uint32_t)(trial % 4), rng);
        random_side(T, 8 + (uint32_t)(trial % 3), rng);
        ravac__match_config cfg;
        std::memset(&cfg, 0, sizeof cfg);
        cfg.generator_threshold = 0.15;
        cfg.max_tuple = 5;
        cfg.max_generators = trial < 6 ? 300 : 2000; /* small caps: levels overflow and shrink tau */
        ravac_allocator none;
        std::memset(&none, 0, sizeof none);
        ravac__pool pool;
        ravac__pool_init(&pool, &none);
        std::unique_ptr<ravac__ranking> rank(new ravac__ranking);
        std::memset(rank.get(), 0, sizeof *rank);
        REQUIRE(ravac__generators(&S, &T, &cfg, rank.get(), &pool) == RAVAC_OK);
        std::vector<std::vector<uint64_t>> expected;
        int rebuilt = 0;
        levels_from_scratch(S, T, cfg, expected, &rebuilt, &pool);
        cases_with_rebuilds += rebuilt > 0;
        for (int k = 3; k <= cfg.max_tuple; ++k) {
            CAPTURE(k);
            const ravac__keyset &got = rank->generators[k];
            REQUIRE(got.count == expected[k].size());
            CHECK(std::memcmp(got.list, expected[k].data(), got.count * sizeof(uint64_t)) == 0);
            /* every key is findable: the filtered set's hash table was rebuilt */
            for (size_t i = 0; i < got.count; ++i) {
                size_t h = ravac__hash(got.list[i], got.capacity - 1);
                while (got.slots[h] && got.slots[h] != got.list[i]) h = (h + 1) & (got.capacity - 1);
                CHECK(got.slots[h] == got.list[i]);
            }
        }
        ravac__pool_release(&pool);
    }
    CHECK(cases_with_rebuilds >= 6); /* the resumed scans were exercised, not only single builds */
}

/* A shape from positions (3 per vertex) and triangles, default options. */
static ravac_shape *shape_of(const std::vector<float> &p, const std::vector<uint32_t> &t)
{
    ravac_mesh_desc desc;
    std::memset(&desc, 0, sizeof desc);
    desc.positions = p.data();
    desc.vertex_count = p.size() / 3;
    desc.indices = t.data();
    desc.triangle_count = t.size() / 3;
    ravac_shape *shape = nullptr;
    REQUIRE(ravac_shape_create(&desc, nullptr, &shape) == RAVAC_OK);
    return shape;
}

/* The library's sort (ravac__sort, which replaced libc's qsort: glibc's takes its buffer
   from malloc, past the allocator hook): the order std::stable_sort gives, for items of 16
   and 24 bytes, counts 0 to 700 (runs of 16 and the merge passes past them), many equal
   keys (stability: the payload keeps its order); its buffer comes from the pool (its peak
   grows, nothing is left held) and a pool that cannot allocate gives OUT_OF_MEMORY above
   16 items, the items then left as a permutation of the input. */
namespace {
struct SortItem16 {
    uint32_t key, payload, pad[2];
};
struct SortItem24 {
    double key;
    uint32_t payload, pad[3];
};
template <class T> int sort_item_compare(const void *a, const void *b)
{
    const T *x = (const T *)a, *y = (const T *)b;
    return x->key < y->key ? -1 : x->key > y->key ? 1 : 0;
}
template <class T> void check_sort(std::mt19937 &rng, size_t n, int distinct)
{
    std::vector<T> items(n);
    for (size_t i = 0; i < n; ++i) {
        std::memset(&items[i], 0, sizeof items[i]);
        items[i].key = (decltype(items[i].key))(rng() % (unsigned)distinct);
        items[i].payload = (uint32_t)i;
    }
    std::vector<T> expected = items;
    std::stable_sort(expected.begin(), expected.end(),
                     [](const T &a, const T &b) { return a.key < b.key; });
    ravac_allocator none{};
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    REQUIRE(ravac__sort(items.data(), n, sizeof(T), sort_item_compare<T>, &pool) == RAVAC_OK);
    for (size_t i = 0; i < n; ++i) {
        CHECK(items[i].key == expected[i].key);
        CHECK(items[i].payload == expected[i].payload);
    }
    CHECK(pool.bytes == 0);
    CHECK((pool.peak > 0) == (n > 16));
    if (n > 16) CHECK(pool.peak >= n * sizeof(T));
    ravac__pool_release(&pool);
}
int refuse_sort_buffer_count = 0;
void *refuse_allocation(size_t, void *) { ++refuse_sort_buffer_count; return nullptr; }
void unused_deallocation(void *, void *) {}
} // namespace

TEST_CASE("the library's sort gives the stable order, with its buffer from the pool")
{
    std::mt19937 rng(7);
    for (size_t n : {0, 1, 2, 15, 16, 17, 31, 32, 33, 100, 257, 700})
        for (int distinct : {3, 1000000}) {
            check_sort<SortItem16>(rng, n, distinct);
            check_sort<SortItem24>(rng, n, distinct);
        }
    ravac_allocator refuse{};
    refuse.allocate = refuse_allocation;
    refuse.deallocate = unused_deallocation;
    ravac__pool pool;
    ravac__pool_init(&pool, &refuse);
    std::vector<SortItem16> items(40);
    for (size_t i = 0; i < items.size(); ++i) items[i] = {(uint32_t)(40 - i), (uint32_t)i, {0, 0}};
    CHECK(ravac__sort(items.data(), items.size(), sizeof items[0], sort_item_compare<SortItem16>,
                      &pool) == RAVAC_ERROR_OUT_OF_MEMORY);
    CHECK(refuse_sort_buffer_count == 1);
    std::vector<bool> seen(items.size(), false);
    for (const SortItem16 &x : items) seen[x.payload] = true;
    for (bool b : seen) CHECK(b);
    CHECK(ravac__sort(items.data(), 16, sizeof items[0], sort_item_compare<SortItem16>, &pool) ==
          RAVAC_OK); /* one run: no buffer */
    CHECK(refuse_sort_buffer_count == 1);
}

/* The chords through a hub (RAVAC__CHORD_DEGREE): a double cone of 3000 ring vertices has
   two centres of degree 3000, whose 2-ring chords alone would be 2 x 3000^2 arcs (and every
   Dijkstra run as many relaxations). The graph keeps the chords through the ring vertices
   (degree 4) and leaves out those through the two centres: each ring vertex has its 4 edges
   (both centres, two ring vertices) and 2 chords (the ring vertices two steps away), each
   centre its 3000 edges and 1 chord (the other centre). The edge rows are sorted (the
   centres' long rows too, which the graph builder sorts by merge sort). A ring of 40 keeps
   every chord. */
TEST_CASE("the graph leaves out the chords through a vertex of many neighbours")
{
    for (uint32_t ring : {3000u, 40u}) {
        std::vector<float> p = {0, 0, 1};
        std::vector<uint32_t> t;
        for (uint32_t i = 0; i < ring; ++i) {
            const double a = 6.283185307179586 * i / ring;
            p.insert(p.end(), {(float)std::cos(a), (float)std::sin(a), 0.0f});
        }
        p.insert(p.end(), {0.0f, 0.0f, -0.2f});
        for (uint32_t i = 0; i < ring; ++i) {
            const uint32_t a = 1 + i, b = 1 + (i + 1) % ring;
            t.insert(t.end(), {0, a, b, ring + 1, b, a});
        }
        ravac_shape *shape = shape_of(p, t);
        const ravac__graph &g = shape->mesh.graph;
        const uint32_t n = ring + 2;
        REQUIRE(g.vertex_count == n);
        for (uint32_t v = 0; v < n; ++v) {
            const uint32_t edges = g.edge_end[v] - g.offsets[v], row = g.offsets[v + 1] - g.offsets[v];
            const bool hub = v == 0 || v == ring + 1;
            CHECK(edges == (hub ? ring : 4u));
            /* a centre: the other centre (through a ring vertex); a ring vertex: the ring
               vertices two steps away, or through a centre the whole ring but its 1-ring */
            CHECK(row - edges == (hub ? 1u : ring > RAVAC__CHORD_DEGREE ? 2u : ring - 3u));
            for (uint32_t j = g.offsets[v] + 1; j < g.edge_end[v]; ++j) CHECK(g.targets[j - 1] < g.targets[j]);
        }
        ravac_shape_destroy(shape);
    }
}

/* A wavy grid of (cells + 1)^2 vertices: uneven edge lengths, so that runs differ. */
static ravac_shape *wavy_grid(int cells)
{
    std::vector<float> p;
    std::vector<uint32_t> t;
    for (int y = 0; y <= cells; ++y)
        for (int x = 0; x <= cells; ++x) {
            p.push_back((float)x + 0.3f * std::sin(0.7f * (float)y));
            p.push_back((float)y);
            p.push_back(0.8f * std::sin(0.5f * (float)x) * std::cos(0.3f * (float)y));
        }
    for (int y = 0; y < cells; ++y)
        for (int x = 0; x < cells; ++x) {
            uint32_t a = (uint32_t)(y * (cells + 1) + x), b = a + 1, c = a + (uint32_t)cells + 1, d = c + 1;
            t.insert(t.end(), {a, b, d, a, d, c});
        }
    return shape_of(p, t);
}

static bool same_fields(const ravac__local_fields &a, const ravac__local_fields &b, uint32_t n)
{
    if (std::memcmp(a.offsets, b.offsets, (n + 1) * sizeof *a.offsets) != 0) return false;
    return std::memcmp(a.entry, b.entry, a.offsets[n] * sizeof *a.entry) == 0;
}

/* The bucket queue (ravac__bucket_run) against the heap (ravac__heap_run): the same distance
   bits and the same reached vertices, for full and bounded runs, one and two sources, edges
   and chords, a run that only enters what it lowers (as the farthest-point sampling does),
   on buckets of the graph's width and on buckets four times its longest weight (where most
   vertices are scanned again), in a workspace larger than the graph (as ravac__beyond_rim
   uses one for two meshes). Every bucket is empty after each run. */
TEST_CASE("the bucket queue reaches the heap's vertices with the heap's distances")
{
    ravac_shape *shape = wavy_grid(30);
    const ravac__graph *g = &shape->mesh.graph;
    const uint32_t n = g->vertex_count, extra = 9;
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac__dijkstra heap, bucket;
    REQUIRE(ravac__dijkstra_init(&heap, n, &pool) == RAVAC_OK);
    REQUIRE(ravac__dijkstra_init(&bucket, n + extra, &pool) == RAVAC_OK);
    float longest = 0.0f;
    for (uint32_t j = 0; j < g->offsets[n]; ++j) longest = std::max(longest, g->weights[j]);
    REQUIRE(g->bucket_width > 0.0);
    CHECK(g->bucket_width < longest);
    ravac__graph wide = *g;
    wide.bucket_width = 4.0 * longest;
    std::vector<float> a(n), b(n), previous(n);
    const uint32_t sources[2] = {17, n - 40};
    ravac__geodesic_field(g, &heap, previous.data(), &sources[1], 1, 0);
    int runs = 0;
    for (const ravac__graph *graph : {g, (const ravac__graph *)&wide})
        for (int edges_only = 0; edges_only < 2; ++edges_only)
            for (int kind = 0; kind < 5; ++kind) {
                const float radius = kind == 2 ? 6.5f : kind == 3 ? 0.0f : INFINITY;
                const size_t count = kind == 1 ? 2 : 1;
                if (kind == 4) { /* lowers a field of sources[1] from sources[0] */
                    a = previous;
                    b = previous;
                } else {
                    std::fill(a.begin(), a.end(), INFINITY);
                    std::fill(b.begin(), b.end(), INFINITY);
                }
                ravac__heap_run(graph, &heap, a.data(), sources, count, radius, edges_only, RAVAC_NO_MATCH);
                ravac__bucket_run(graph, &bucket, b.data(), sources, count, radius, edges_only);
                CHECK(std::memcmp(a.data(), b.data(), n * sizeof a[0]) == 0);
                std::vector<uint32_t> ta(heap.touched, heap.touched + heap.touched_count);
                std::vector<uint32_t> tb(bucket.touched, bucket.touched + bucket.touched_count);
                std::sort(ta.begin(), ta.end());
                std::sort(tb.begin(), tb.end());
                CHECK(ta == tb);
                const size_t reached = ta.size();
                if (kind == 0 || kind == 1) CHECK(reached == n);
                if (kind == 2) CHECK((reached > 50 && reached < n / 2));
                if (kind == 3) CHECK(reached == 1);
                if (kind == 4) CHECK((reached > n / 4 && reached < 3 * n / 4));
                ravac__dijkstra_clear(&heap, nullptr);
                ravac__dijkstra_clear(&bucket, nullptr);
                size_t left = 0; /* queued or scanned vertices, non-empty buckets */
                for (uint32_t v = 0; v < n; ++v) left += bucket.slot[v] != RAVAC__UNSEEN;
                for (uint32_t i = n + extra; i < n + extra + RAVAC__BUCKETS; ++i)
                    left += bucket.heap[i].link.next != i || bucket.heap[i].link.prev != i;
                CHECK(left == 0);
                ++runs;
            }
    CHECK(runs == 20);
    /* a few edges over 1000 times the mean would make the buckets wider than the mean: the
       graph then keeps to the heap */
    std::vector<float> weights(g->weights, g->weights + g->offsets[n]);
    double mean = 0.0;
    for (float x : weights) mean += x;
    mean /= (double)weights.size();
    ravac__graph odd = *g;
    odd.weights = weights.data();
    weights[0] = (float)(500.0 * mean);
    ravac__graph_buckets(&odd);
    CHECK(odd.bucket_width > 0.0);
    CHECK(odd.bucket_width <= mean);
    weights[0] = (float)(5000.0 * mean);
    ravac__graph_buckets(&odd);
    CHECK(odd.bucket_width == 0.0);
    ravac__pool_release(&pool);
    ravac_shape_destroy(shape);
}

/* With chords, the graph packs its edge rows again on their own (ravac__edge_rows): the
   same neighbours in the same order at the same weights; a run along the edges through
   them (bounded, full, and with an early stop, which takes the heap) gives the same
   distances and reaches the same vertices in the same order as on the unpacked rows. A
   graph of edges only has no packed copy. */
TEST_CASE("packed edge rows: the edges of the chord graph, and the same runs along them")
{
    ravac_shape *shape = wavy_grid(30);
    const ravac__graph *g = &shape->mesh.graph;
    const uint32_t n = g->vertex_count;
    REQUIRE(!shape->edges_only);
    REQUIRE(g->edge_offsets != nullptr);
    ravac__graph view;
    const ravac__graph *e = ravac__edge_rows(g, &view);
    REQUIRE(e == &view);
    size_t chords = 0;
    for (uint32_t v = 0; v < n; ++v) {
        REQUIRE(e->edge_end[v] - e->offsets[v] == g->edge_end[v] - g->offsets[v]);
        CHECK(std::memcmp(e->targets + e->offsets[v], g->targets + g->offsets[v],
                          (g->edge_end[v] - g->offsets[v]) * sizeof *g->targets) == 0);
        CHECK(std::memcmp(e->weights + e->offsets[v], g->weights + g->offsets[v],
                          (g->edge_end[v] - g->offsets[v]) * sizeof *g->weights) == 0);
        chords += g->offsets[v + 1] - g->edge_end[v];
    }
    CHECK(chords > n); /* the full rows hold more than the edges */
    CHECK(e->offsets[n] < g->offsets[n] / 2);
    ravac__graph unpacked = *g;
    unpacked.edge_offsets = nullptr;
    CHECK(ravac__edge_rows(&unpacked, &view) == &unpacked);
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac__dijkstra a, b;
    REQUIRE(ravac__dijkstra_init(&a, n, &pool) == RAVAC_OK);
    REQUIRE(ravac__dijkstra_init(&b, n, &pool) == RAVAC_OK);
    std::vector<float> da(n, INFINITY), db(n, INFINITY);
    const uint32_t source = 40, stop = n - 35;
    for (float radius : {5.5f, INFINITY})
        for (uint32_t until : {(uint32_t)RAVAC_NO_MATCH, stop}) {
            ravac__dijkstra_run(g, &a, da.data(), &source, 1, radius, 1, until);
            ravac__dijkstra_run(&unpacked, &b, db.data(), &source, 1, radius, 1, until);
            CHECK(a.touched_count > 30);
            REQUIRE(a.touched_count == b.touched_count);
            CHECK(std::memcmp(a.touched, b.touched, a.touched_count * sizeof *a.touched) == 0);
            CHECK(std::memcmp(da.data(), db.data(), n * sizeof da[0]) == 0);
            ravac__dijkstra_clear(&a, da.data());
            ravac__dijkstra_clear(&b, db.data());
        }
    ravac_shape_options options;
    std::memset(&options, 0, sizeof options);
    options.geodesic_graph = RAVAC_GEODESIC_EDGES;
    ravac_shape *edges = nullptr;
    ravac_mesh_desc desc;
    std::memset(&desc, 0, sizeof desc);
    std::vector<float> p(shape->mesh.positions, shape->mesh.positions + 3 * (size_t)n);
    std::vector<uint32_t> t(shape->mesh.triangles, shape->mesh.triangles + 3 * (size_t)shape->mesh.triangle_count);
    desc.positions = p.data();
    desc.vertex_count = n;
    desc.indices = t.data();
    desc.triangle_count = shape->mesh.triangle_count;
    REQUIRE(ravac_shape_create(&desc, &options, &edges) == RAVAC_OK);
    CHECK(edges->edges_only);
    CHECK(edges->mesh.graph.edge_offsets == nullptr);
    CHECK(ravac__edge_rows(&edges->mesh.graph, &view) == &edges->mesh.graph);
    ravac_shape_destroy(edges);
    ravac__pool_release(&pool);
    ravac_shape_destroy(shape);
}

/* The kept runs of f and g are the same, landmark by landmark. */
static bool same_runs(const ravac__local_fields &f, const ravac__local_fields &g)
{
    if (f.count != g.count || !f.run || !g.run) return false;
    for (uint32_t k = 0; k < f.count; ++k)
        if (f.landmark[k] != g.landmark[k] || f.length[k] != g.length[k] ||
            (f.length[k] && std::memcmp(f.run[k], g.run[k], f.length[k] * sizeof *f.run[k]) != 0))
            return false;
    return true;
}

static size_t chunk_count(const ravac__local_fields &f)
{
    size_t count = 0;
    for (const ravac__run_chunk *c = f.chunks; c; c = c->next) ++count;
    return count;
}

/* A rebuild takes over the previous fields' runs (in chunks) and arrays, reruns the moved
   landmarks only, and gives what a build from scratch gives, over four rounds: a third and
   the unmatched move (the lists grow), all but one move into the middle (half the runs
   outgrow their places), one moves to a neighbour (its new run is written over the old),
   and seven eighths become unmatched (the dead places then outnumber the live runs: the
   live are moved together into one chunk). The first build needs more than one chunk. */
TEST_CASE("local fields rebuilt from the runs of unmoved landmarks equal a build from scratch")
{
    const int cells = 40;
    ravac_shape *shape = wavy_grid(cells);
    const uint32_t n = shape->mesh.vertex_count;
    REQUIRE(n == (uint32_t)((cells + 1) * (cells + 1)));
    std::mt19937 rng(11);
    std::uniform_int_distribution<uint32_t> vertex(0, n - 1), middle(10, 30);
    std::vector<uint32_t> first(200), moved;
    for (size_t k = 0; k < first.size(); ++k) /* an unmatched sample has no field */
        first[k] = k % 5 == 0 ? RAVAC_NO_MATCH : vertex(rng);
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac__local_fields current, next, scratch;
    const float radius = 6.0f;
    REQUIRE(ravac__local_fields_build(shape, first.data(), (uint32_t)first.size(), radius, nullptr, 1, nullptr,
                                      &current, &pool) == RAVAC_OK);
    CHECK(current.offsets[n] > 20 * first.size()); /* the runs reach well beyond one ring */
    CHECK(current.offsets[n] > 4 * (size_t)n);     /* more than the first chunk holds */
    CHECK(chunk_count(current) > 1);
    CHECK(current.live == current.offsets[n]);
    CHECK(current.stale == 0);
    /* room for the unmatched fifth at the mean run length, and a 32nd more */
    CHECK(current.room >= current.offsets[n] + current.offsets[n] / 4);
    std::vector<ravac__reach> first_entry(current.entry, current.entry + current.offsets[n]);
    moved = first;
    for (int round = 0; round < 4; ++round) {
        const size_t room = current.room, stale = current.stale, chunks = chunk_count(current);
        for (size_t k = 0; k < moved.size(); ++k) {
            if (round == 0 && (k % 3 == 0 || k % 5 == 0)) moved[k] = vertex(rng);
            if (round == 1 && k != 50) moved[k] = middle(rng) * (uint32_t)(cells + 1) + middle(rng);
            if (round == 2 && k == 9) moved[k] += 1; /* in the middle: its right neighbour */
            if (round == 3 && k % 8 != 0) moved[k] = RAVAC_NO_MATCH;
        }
        REQUIRE(ravac__local_fields_build(shape, moved.data(), (uint32_t)moved.size(), radius,
                                          &current, 1, nullptr, &next, &pool) == RAVAC_OK);
        CHECK(current.run == nullptr); /* taken over */
        CHECK(current.offsets == nullptr);
        REQUIRE(ravac__local_fields_build(shape, moved.data(), (uint32_t)moved.size(), radius,
                                          nullptr, 1, nullptr, &scratch, &pool) == RAVAC_OK);
        CHECK(same_fields(next, scratch, n));
        CHECK(same_runs(next, scratch));
        CHECK(next.live == scratch.offsets[n]);
        CHECK(next.stale <= next.live);
        if (round == 0) /* a fifth more runs: the lists are reused where they fit */
            CHECK((next.offsets[n] < room ? next.room == room : next.room > room));
        if (round == 1) CHECK(next.stale > stale + next.live / 8); /* many new places */
        if (round == 2) CHECK((next.stale == stale && chunk_count(next) == chunks)); /* in place */
        INFO("round " << round << " stale " << stale << " -> " << next.stale << " live " << next.live << " chunks " << chunk_count(next));
        if (round == 3) CHECK((next.stale == 0 && chunk_count(next) == 1 && stale > next.live));
        ravac__local_fields_free(&pool, &scratch);
        current = next;
    }
    /* the first build differs from the last (most landmarks moved) */
    CHECK((first_entry.size() != current.offsets[n] ||
           std::memcmp(first_entry.data(), current.entry, first_entry.size() * sizeof first_entry[0]) != 0));
    /* after the gathering, a run longer than before but within its place: written over it */
    uint32_t chosen = RAVAC_NO_MATCH;
    for (int d : {1, -1, cells + 1, -(cells + 1), cells + 2, -(cells + 2), 2, -2, cells, -cells}) {
        const uint32_t candidate = (uint32_t)((int)moved[0] + d);
        ravac__local_fields one;
        REQUIRE(ravac__local_fields_build(shape, &candidate, 1, radius, nullptr, 0, nullptr, &one, &pool) == RAVAC_OK);
        const uint32_t length = one.offsets[n];
        ravac__local_fields_free(&pool, &one);
        if (length > current.length[0] && length <= current.place[0]) {
            chosen = candidate;
            break;
        }
    }
    REQUIRE(chosen != RAVAC_NO_MATCH);
    moved[0] = chosen;
    ravac__local_fields last;
    REQUIRE(ravac__local_fields_build(shape, moved.data(), (uint32_t)moved.size(), radius, &current, 0, nullptr,
                                      &last, &pool) == RAVAC_OK);
    REQUIRE(ravac__local_fields_build(shape, moved.data(), (uint32_t)moved.size(), radius, nullptr, 0, nullptr,
                                      &scratch, &pool) == RAVAC_OK);
    CHECK(same_fields(last, scratch, n));
    CHECK(last.run == nullptr); /* not kept */
    CHECK(last.chunks == nullptr);
    /* with a spare list, fields not kept leave their chunks there, and the next build takes
       its memory from them: the same fields */
    ravac__run_chunk *spare = nullptr;
    ravac__local_fields a, b;
    REQUIRE(ravac__local_fields_build(shape, first.data(), (uint32_t)first.size(), radius, nullptr, 0,
                                      &spare, &a, &pool) == RAVAC_OK);
    CHECK(a.chunks == nullptr);
    REQUIRE(spare != nullptr);
    size_t spared = 0;
    std::vector<const ravac__run_chunk *> spared_chunks;
    for (const ravac__run_chunk *c = spare; c; c = c->next) spared += c->capacity, spared_chunks.push_back(c);
    CHECK(spared >= a.offsets[n]);
    REQUIRE(ravac__local_fields_build(shape, moved.data(), (uint32_t)moved.size(), radius, nullptr, 1,
                                      &spare, &b, &pool) == RAVAC_OK);
    CHECK(same_fields(b, scratch, n));
    CHECK(chunk_count(b) >= 1);
    size_t left = 0;
    for (const ravac__run_chunk *c = spare; c; c = c->next) left += c->capacity;
    CHECK(left < spared); /* taken from the spare list */
    size_t reused = 0;
    for (const ravac__run_chunk *c = b.chunks; c; c = c->next)
        reused += std::find(spared_chunks.begin(), spared_chunks.end(), c) != spared_chunks.end();
    CHECK(reused >= 1);
    ravac__run_chunks_free(&spare, &pool);
    ravac__local_fields_free(&pool, &a);
    ravac__local_fields_free(&pool, &b);
    ravac__local_fields_free(&pool, &last);
    ravac__local_fields_free(&pool, &scratch);
    CHECK(pool.bytes == 0); /* nothing left behind */
    ravac__pool_release(&pool);
    ravac_shape_destroy(shape);
}

/* A spare list of chunks: chunks given to it come back emptied, a request takes the
   smallest that holds it (the large stay for large requests), and a new chunk is made only
   when none does. The dense stage's cover disks leave their chunks there. */
TEST_CASE("spare chunks: given back emptied, the smallest that holds a request taken")
{
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac__run_chunk *list = nullptr, *spare = nullptr, *taker = nullptr;
    for (size_t capacity : {100, 400, 200}) {
        REQUIRE(ravac__run_room(&list, nullptr, capacity, capacity, &pool) != nullptr);
        list->used = capacity; /* full: the next request makes a new chunk */
    }
    const size_t held = pool.bytes;
    ravac__run_chunks_give(&list, &spare, &pool);
    CHECK(list == nullptr);
    size_t count = 0;
    for (const ravac__run_chunk *c = spare; c; c = c->next, ++count) CHECK(c->used == 0);
    CHECK(count == 3);
    CHECK(pool.bytes == held); /* kept, not freed */
    ravac__reach *r = ravac__run_room(&taker, &spare, 150, 1000, &pool);
    REQUIRE(r != nullptr);
    CHECK(taker->capacity == 200);
    CHECK(r == RAVAC__CHUNK_ITEMS(taker));
    taker->used = 150;
    REQUIRE(ravac__run_room(&taker, &spare, 60, 1000, &pool) != nullptr); /* 50 left: the 100 */
    CHECK(taker->capacity == 100);
    CHECK(spare != nullptr);
    CHECK(spare->next == nullptr);
    CHECK(spare->capacity == 400);
    REQUIRE(ravac__run_room(&taker, &spare, 500, 700, &pool) != nullptr); /* none holds 500 */
    CHECK(taker->capacity == 700);
    CHECK(pool.bytes > held);
    ravac__run_chunks_give(&taker, nullptr, &pool); /* no spare list: freed */
    CHECK(taker == nullptr);
    ravac__disks k;
    REQUIRE(ravac__disks_init(&k, 50, &pool) == RAVAC_OK);
    REQUIRE(ravac__run_room(&k.chunks, nullptr, 30, 30, &pool) != nullptr);
    ravac__run_chunk *disk_chunk = k.chunks;
    ravac__disks_free(&k, &spare);
    CHECK(spare == disk_chunk);
    CHECK(spare->next != nullptr);
    ravac__run_chunks_free(&spare, &pool);
    CHECK(pool.bytes == 0);
    ravac__pool_release(&pool);
}

/* The orientation filter drops the dense pairs of a patch that the map reflects, and only
   those: on a wavy grid mapped to itself, samples every 4 cells, the patch x, y in 6..18
   is mirrored about x = 12. A map reflected everywhere (a mirror image as a whole) keeps
   every pair. */
TEST_CASE("the orientation filter drops the dense pairs of a reflected patch, and only those")
{
    const int cells = 40, stride = cells + 1;
    ravac_shape *shape = wavy_grid(cells);
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac__side side;
    ravac__side_init(&side, shape, nullptr, 0);
    ravac__dense D;
    std::memset(&D, 0, sizeof D);
    D.S = D.T = &side;
    REQUIRE(ravac__dense_normals(&D, &pool) == RAVAC_OK);
    ravac__sample_set ss;
    REQUIRE(ravac__sample_set_init(&ss, shape->mesh.vertex_count, &pool) == RAVAC_OK);
    std::vector<int> xs, ys;
    for (int y = 2; y < cells; y += 4)
        for (int x = 2; x < cells; x += 4) {
            ravac__sample_set_add(&ss, (uint32_t)(y * stride + x));
            xs.push_back(x);
            ys.push_back(y);
        }
    REQUIRE(shape->mesh.vertex_count == (uint32_t)(stride * stride)); /* no welding moved ids */
    ravac__local_fields ls;
    REQUIRE(ravac__local_fields_build(shape, ss.list, ss.count, 6.0f, nullptr, 0, nullptr, &ls, &pool) == RAVAC_OK);
    auto in_patch = [](int v) { return v >= 6 && v <= 18; };
    std::vector<uint32_t> blend(ss.count);
    for (uint32_t i = 0; i < ss.count; ++i) {
        int x = xs[i], y = ys[i];
        if (in_patch(x) && in_patch(y)) x = 24 - x;
        blend[i] = (uint32_t)(y * stride + x);
    }
    REQUIRE(ravac__orientation_filter(&D, &ss, &ls, blend.data(), &pool) == RAVAC_OK);
    int dropped = 0;
    for (uint32_t i = 0; i < ss.count; ++i) {
        bool interior = (xs[i] == 10 || xs[i] == 14) && (ys[i] == 10 || ys[i] == 14);
        bool far = xs[i] >= 26 || ys[i] >= 26;
        if (interior) CHECK(blend[i] == RAVAC_NO_MATCH);
        if (far) CHECK(blend[i] == (uint32_t)(ys[i] * stride + xs[i]));
        dropped += blend[i] == RAVAC_NO_MATCH;
    }
    CHECK(dropped <= 16); /* the patch's 16 samples at most */
    for (uint32_t i = 0; i < ss.count; ++i) blend[i] = (uint32_t)(ys[i] * stride + (cells - xs[i]));
    REQUIRE(ravac__orientation_filter(&D, &ss, &ls, blend.data(), &pool) == RAVAC_OK);
    for (uint32_t i = 0; i < ss.count; ++i) CHECK(blend[i] == (uint32_t)(ys[i] * stride + (cells - xs[i])));
    ravac__local_fields_free(&pool, &ls);
    ravac__pool_release(&pool);
    ravac_shape_destroy(shape);
}

/* A closed, lumpy ellipsoid (rings of latitude; not mirror-symmetric: the bump grows with
   x z), or with mirrored its reflection z -> -z, rewound so that it is still consistently
   oriented. Vertex i is the same point of the surface in both. */
static void lumpy_ellipsoid_mesh(bool mirrored, int rings, int around, std::vector<float> &p,
                                 std::vector<uint32_t> &t)
{
    const double pi = 3.14159265358979323846;
    p.clear();
    t.clear();
    auto put = [&](double lat, double lon) {
        double x = 2.0 * std::cos(lat) * std::cos(lon), y = 1.4 * std::cos(lat) * std::sin(lon);
        double z = std::sin(lat), s = 1.0 + 0.15 * x * z;
        p.push_back((float)(s * x));
        p.push_back((float)(s * y));
        p.push_back((float)((mirrored ? -s : s) * z));
    };
    for (int r = 0; r < rings; ++r) /* latitudes symmetric about the equator (ring rings / 2) */
        for (int a = 0; a < around; ++a) put(pi * (r + 1 - 0.5 * (rings + 1)) / (rings + 1), 2.0 * pi * a / around);
    const uint32_t south = (uint32_t)(rings * around), north = south + 1;
    put(-0.5 * pi, 0.0);
    put(0.5 * pi, 0.0);
    auto tri = [&](uint32_t a, uint32_t b, uint32_t c) { t.insert(t.end(), {a, mirrored ? c : b, mirrored ? b : c}); };
    for (int r = 0; r + 1 < rings; ++r)
        for (int a = 0; a < around; ++a) {
            uint32_t i = (uint32_t)(r * around + a), j = (uint32_t)(r * around + (a + 1) % around);
            tri(i, j, j + (uint32_t)around);
            tri(i, j + (uint32_t)around, i + (uint32_t)around);
        }
    for (int a = 0; a < around; ++a) {
        tri(south, (uint32_t)((a + 1) % around), (uint32_t)a);
        tri(north, (uint32_t)((rings - 1) * around + a), (uint32_t)((rings - 1) * around + (a + 1) % around));
    }
}

static ravac_shape *lumpy_ellipsoid(bool mirrored, int rings, int around)
{
    std::vector<float> p;
    std::vector<uint32_t> t;
    lumpy_ellipsoid_mesh(mirrored, rings, around, p, t);
    ravac_shape *shape = shape_of(p, t);
    REQUIRE(shape->mesh.vertex_count == p.size() / 3); /* no welding moved ids */
    return shape;
}

/* A side of the given extremity vertices, with their fields in storage. */
static void side_of(ravac__side &side, const ravac_shape *shape, const std::vector<uint32_t> &v,
                    std::vector<float> &storage, ravac__pool *pool)
{
    const uint32_t n = shape->mesh.vertex_count;
    ravac__dijkstra w;
    REQUIRE(ravac__dijkstra_init(&w, n, pool) == RAVAC_OK);
    storage.assign(v.size() * (size_t)n, 0.0f);
    std::memset(&side, 0, sizeof side);
    side.shape = shape;
    side.n = (uint32_t)v.size();
    for (size_t l = 0; l < v.size(); ++l) {
        float *f = storage.data() + l * n;
        ravac__geodesic_field(&shape->mesh.graph, &w, f, &v[l], 1, shape->edges_only);
        side.vertex[l] = v[l];
        side.is_max[l] = 1;
        side.field[l] = f;
    }
    for (size_t a = 0; a < v.size(); ++a)
        for (size_t b = 0; b < v.size(); ++b) side.g[a * RAVAC__MAX_MATCH + b] = side.field[a][v[b]];
}

/* A lumpy ellipsoid (shapes[0]) and its mirror image (shapes[1]), and a pool. */
struct MirrorPair {
    static constexpr int rings = 13, around = 24;
    ravac_shape *shapes[2];
    ravac__pool pool;
    MirrorPair()
    {
        ravac_allocator none;
        std::memset(&none, 0, sizeof none);
        ravac__pool_init(&pool, &none);
        shapes[0] = lumpy_ellipsoid(false, rings, around);
        shapes[1] = lumpy_ellipsoid(true, rings, around);
    }
    /* six vertices spread over the ellipsoid (rings 2, 6 and 10), the same on both shapes */
    static std::vector<uint32_t> six_points()
    {
        return {2 * around, 2 * around + 12, 6 * around + 6, 10 * around + 3, 10 * around + 15,
                6 * around + 18};
    }
    ~MirrorPair()
    {
        ravac__pool_release(&pool);
        ravac_shape_destroy(shapes[0]);
        ravac_shape_destroy(shapes[1]);
    }
};

/* The handedness term of the dense matching: a shape S onto its mirror image T, one triplet
   of three points on the equator (fixed by the mirror). Distances alone are matched best by
   the reflection (vertex i to vertex i, an exact isometry); with the handedness term, the
   samples off the equator keep their side instead (the map turns nothing over). */
TEST_CASE("the dense matching's handedness term keeps a triplet's samples on their side")
{
    MirrorPair mp;
    ravac_shape *const *shapes = mp.shapes;
    ravac__pool &pool = mp.pool;
    const int rings = MirrorPair::rings, around = MirrorPair::around;
    const uint32_t n = shapes[0]->mesh.vertex_count;
    const std::vector<uint32_t> equator = {(uint32_t)(rings / 2 * around), (uint32_t)(rings / 2 * around + 8),
                                           (uint32_t)(rings / 2 * around + 16)};
    ravac__side side[2];
    std::vector<float> fields[2];
    for (int q = 0; q < 2; ++q) side_of(side[q], shapes[q], equator, fields[q], &pool);
    ravac__match_pair pairs[3];
    for (uint32_t l = 0; l < 3; ++l) pairs[l].source = pairs[l].target = l, pairs[l].confidence = 1.0;
    std::vector<uint32_t> samples(equator), match(RAVAC__MAX_DENSE);
    const float *ps = shapes[0]->mesh.positions, *pt = shapes[1]->mesh.positions;
    for (uint32_t v = 0; v < n; ++v)
        if (std::fabs(ps[3 * v + 2]) > 0.3f) samples.push_back(v);
    REQUIRE(samples.size() <= RAVAC__MAX_DENSE);
    ravac__dense_triplet R;
    std::memset(&R, 0, sizeof R);
    R.pair[0] = 0, R.pair[1] = 1, R.pair[2] = 2;
    R.source = R.target = samples.data();
    R.ns = R.nt = (uint32_t)samples.size();
    R.kappa = 1.0;
    R.match = match.data();
    std::vector<float> costs((size_t)RAVAC__MAX_DENSE * RAVAC__MAX_DENSE);
    std::vector<double> hand(2 * (size_t)RAVAC__MAX_DENSE);
    float *cost_list[1] = {costs.data()};
    double *hand_list[1] = {hand.data()};
    ravac__sap sap;
    REQUIRE(ravac__sap_init(&sap, RAVAC__MAX_DENSE, RAVAC__MAX_DENSE, &pool) == RAVAC_OK);
    ravac__dense D;
    std::memset(&D, 0, sizeof D);
    D.S = &side[0];
    D.T = &side[1];
    D.pairs = pairs;
    D.pair_count = 3;
    D.kappa = 1.0;
    D.triplets = &R;
    D.triplet_count = 1;
    D.tasks = 1;
    D.costs = cost_list;
    D.sap = &sap;
    REQUIRE(ravac__dense_normals(&D, &pool) == RAVAC_OK);
    for (int with_term = 0; with_term < 2; ++with_term) {
        CAPTURE(with_term);
        D.handedness = with_term ? hand_list : nullptr;
        ravac__dense_match_task(0, &D);
        size_t kept = 0, turned = 0;
        for (uint32_t k = 3; k < R.ns; ++k) {
            REQUIRE(R.match[k] != RAVAC_NO_MATCH);
            float zs = ps[3 * (size_t)samples[k] + 2], zt = pt[3 * (size_t)samples[R.match[k]] + 2];
            (zs > 0.0f) == (zt > 0.0f) ? ++kept : ++turned;
        }
        if (with_term) CHECK(kept >= 9 * (R.ns - 3) / 10);
        else CHECK(turned >= 9 * (R.ns - 3) / 10); /* the reflection: vertex i to vertex i */
    }
}

/* Consistent winding: the outward normals of a closed shape do not change when some of its
   triangles are given reversed (a patch of them, and scattered ones), nor when all are;
   the normals of the triangles as given do. */
TEST_CASE("outward normals are those of a consistently wound mesh whatever the winding given")
{
    const int rings = 11, around = 20;
    std::vector<float> p;
    std::vector<uint32_t> t;
    lumpy_ellipsoid_mesh(false, rings, around, p, t);
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac_shape *good = shape_of(p, t);
    const uint32_t n = good->mesh.vertex_count, triangles = (uint32_t)(t.size() / 3);
    float *reference = ravac__outward_normals(&good->mesh, &pool);
    REQUIRE(reference != nullptr);
    for (int variant = 0; variant < 3; ++variant) {
        CAPTURE(variant);
        std::vector<uint32_t> u = t;
        uint32_t reversed = 0;
        for (uint32_t k = 0; k < triangles; ++k) {
            bool flip = variant == 0 ? (k >= 40 && k < 100) : variant == 1 ? (k % 7 == 3) : true;
            if (flip) std::swap(u[3 * k + 1], u[3 * k + 2]), ++reversed;
        }
        REQUIRE(reversed > 0);
        ravac_shape *shape = shape_of(p, u);
        REQUIRE(shape->mesh.vertex_count == n);
        float *normal = ravac__outward_normals(&shape->mesh, &pool);
        REQUIRE(normal != nullptr);
        std::vector<float> raw(3 * (size_t)n);
        std::vector<double> work(5 * (size_t)shape->mesh.component_count);
        ravac__vertex_normals(&shape->mesh, nullptr, raw.data(), work.data());
        size_t same = 0, raw_same = 0; /* equal within rounding (contracted products may differ) */
        for (size_t k = 0; k < raw.size(); ++k)
            same += std::fabs(normal[k] - reference[k]) <= 1e-6f, raw_same += std::fabs(raw[k] - reference[k]) <= 1e-6f;
        CHECK(same == raw.size());
        if (variant < 2) CHECK(raw_same < raw.size());
        ravac_shape_destroy(shape);
    }
    ravac__pool_release(&pool);
    ravac_shape_destroy(good);
}

/* The pairing of half-edges in ravac__consistent_winding against a plain one (a map from
   each edge to its half-edges, then the same breadth-first walk and majority): a closed
   surface with a patch of reversed triangles, a hole (boundary edges), a fin on one edge
   (three triangles there: no join across it) and a second component wound the other way.
   The flips agree triangle by triangle. */
TEST_CASE("consistent winding pairs the half-edges of an edge as a plain map does")
{
    const int rings = 9, around = 14;
    std::vector<float> p;
    std::vector<uint32_t> t;
    lumpy_ellipsoid_mesh(false, rings, around, p, t);
    const uint32_t n0 = (uint32_t)(p.size() / 3);
    std::vector<uint32_t> u;
    for (size_t k = 0; k < t.size() / 3; ++k) {
        if (k >= 30 && k < 34) continue; /* a hole */
        uint32_t a = t[3 * k], b = t[3 * k + 1], c = t[3 * k + 2];
        if (k >= 50 && k < 90) std::swap(b, c); /* a reversed patch */
        u.insert(u.end(), {a, b, c});
    }
    p.insert(p.end(), {0.3f, 2.5f, 0.1f}); /* a fin on the edge of the first triangle */
    u.insert(u.end(), {u[0], u[1], n0});
    for (size_t k = 0; k < t.size() / 3; ++k) { /* the second component, shifted, reversed */
        u.insert(u.end(), {t[3 * k] + n0 + 1, t[3 * k + 2] + n0 + 1, t[3 * k + 1] + n0 + 1});
    }
    for (uint32_t v = 0; v < n0; ++v)
        p.insert(p.end(), {p[3 * v] + 9.0f, p[3 * v + 1], p[3 * v + 2]});
    ravac_shape *shape = shape_of(p, u);
    const ravac__mesh &m = shape->mesh;
    const uint32_t n = m.triangle_count;
    REQUIRE(n == u.size() / 3);
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    std::vector<unsigned char> flip(n);
    REQUIRE(ravac__consistent_winding(&m, flip.data(), &pool) == RAVAC_OK);
    /* the plain pairing */
    std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edges;
    for (uint32_t x = 0; x < 3 * n; ++x) {
        uint32_t a = m.triangles[x], b = m.triangles[x % 3 == 2 ? x - 2 : x + 1];
        edges[{std::min(a, b), std::max(a, b)}].push_back(x);
    }
    std::vector<uint32_t> across(3 * (size_t)n, RAVAC_NO_MATCH);
    std::vector<unsigned char> same(3 * (size_t)n, 0);
    size_t joined = 0, fins = 0, open = 0;
    for (const auto &e : edges) {
        if (e.second.size() != 2) {
            (e.second.size() == 1 ? open : fins) += 1;
            continue;
        }
        uint32_t x = e.second[0], y = e.second[1];
        across[x] = y / 3, across[y] = x / 3;
        auto forward = [&](uint32_t z) { return m.triangles[z] < m.triangles[z % 3 == 2 ? z - 2 : z + 1]; };
        same[x] = same[y] = forward(x) == forward(y);
        ++joined;
    }
    CHECK(open >= 6);
    CHECK(fins == 1);
    std::vector<unsigned char> expect(n, 0), seen(n, 0);
    for (uint32_t s = 0; s < n; ++s) {
        if (seen[s]) continue;
        std::vector<uint32_t> queue{s};
        seen[s] = 1;
        size_t flipped = 0;
        for (size_t i = 0; i < queue.size(); ++i) {
            uint32_t a = queue[i];
            flipped += expect[a];
            for (int k = 0; k < 3; ++k) {
                uint32_t b = across[3 * (size_t)a + k];
                if (b == RAVAC_NO_MATCH || seen[b]) continue;
                expect[b] = (unsigned char)(expect[a] ^ same[3 * (size_t)a + k]);
                seen[b] = 1;
                queue.push_back(b);
            }
        }
        if (2 * flipped > queue.size())
            for (uint32_t a : queue) expect[a] ^= 1;
    }
    CHECK(flip == expect);
    size_t flips = 0;
    for (unsigned char f : flip) flips += f;
    CHECK(flips >= 40); /* the reversed patch turned back */
    ravac__pool_release(&pool);
    ravac_shape_destroy(shape);
}

/* The sides test of the flip resolution: a map of six points of a lumpy ellipsoid onto
   themselves agrees (1), onto the same points of its mirror image disagrees (-1), with two
   points swapped lies between, and the table is antisymmetric in its first two
   extremities. */
TEST_CASE("the sides agreement tells a map from its mirror image")
{
    MirrorPair mp;
    ravac_shape *const *shapes = mp.shapes;
    ravac__pool &pool = mp.pool;
    const std::vector<uint32_t> points = MirrorPair::six_points();
    ravac__side side[2];
    std::vector<float> storage[2];
    std::unique_ptr<ravac__sides[]> table(new ravac__sides[3]);
    float *normal[2];
    for (int q = 0; q < 2; ++q) {
        side_of(side[q], shapes[q], points, storage[q], &pool);
        normal[q] = ravac__outward_normals(&shapes[q]->mesh, &pool);
        REQUIRE(normal[q] != nullptr);
        ravac__sides_build(&side[q], normal[q], &table[q]);
    }
    /* the points in reverse order: each path is measured from its other end, so the table
       must come out negated (as far as the band agrees) */
    ravac__side reversed;
    std::vector<float> reversed_storage;
    side_of(reversed, shapes[0], std::vector<uint32_t>(points.rbegin(), points.rend()), reversed_storage, &pool);
    ravac__sides_build(&reversed, normal[0], &table[2]);
    size_t defined = 0, opposite = 0;
    for (uint32_t a = 0; a < 6; ++a)
        for (uint32_t b = a + 1; b < 6; ++b)
            for (uint32_t c = 0; c < 6; ++c) {
                if (c == a || c == b) continue;
                const float h = table[0].h[a][b][c], r = table[2].h[5 - b][5 - a][5 - c];
                defined += h != 0.0f;
                opposite += h * r < 0.0f && std::fabs(h + r) <= 0.1f * std::fabs(h) + 1e-3f;
            }
    CHECK(defined >= 50); /* most of the 60 (a < b; c) */
    CHECK(opposite >= defined - 2);
    ravac__flip_search f;
    std::memset(&f, 0, sizeof f);
    f.n = 6;
    for (uint32_t i = 0; i < 6; ++i) f.source[i] = f.target[i] = i;
    f.sides_s = &table[0];
    f.sides_t = &table[0];
    CHECK(ravac__sides_agreement(&f) == doctest::Approx(1.0));
    f.sides_t = &table[1];
    CHECK(ravac__sides_agreement(&f) < -0.9);
    f.sides_t = &table[0];
    std::swap(f.target[0], f.target[1]); /* two points swapped: neither a proper map nor a mirror */
    const double mixed = ravac__sides_agreement(&f);
    CHECK(mixed < 0.9);
    CHECK(mixed > -0.9);
}

/* The central-order term (ravac__central_agreement): the cyclic order of the directions to
   the matched extremities about the two centres. A proper map and a whole mirror image keep
   it (the term leaves whole mirrors to the other terms); two twins swapped alone break it;
   triples of near directions are left out. On a real mesh and its mirror image the
   directions at the centres come out in reverse cyclic order. */
TEST_CASE("the central order tells twins swapped alone from a proper map and a whole mirror")
{
    const double pi = 3.14159265358979323846;
    /* a body seen from its belly: head, right hand, right foot, left foot, left hand, tail */
    const double angles[6] = {0.5 * pi, 0.1 * pi, -0.35 * pi, -0.65 * pi, 0.9 * pi, -0.5 * pi};
    ravac__flip_search f;
    std::memset(&f, 0, sizeof f);
    f.n = 6;
    for (uint32_t i = 0; i < 6; ++i) {
        f.source[i] = f.target[i] = i;
        f.theta_s[i] = angles[i];
        f.theta_t[i] = angles[i] + 0.7; /* turned: the order is the same */
        f.theta_ok_s[i] = f.theta_ok_t[i] = 1;
    }
    CHECK(ravac__central_agreement(&f) == doctest::Approx(1.0));
    for (uint32_t i = 0; i < 6; ++i) f.theta_t[i] = -angles[i]; /* a whole mirror image */
    CHECK(ravac__central_agreement(&f) == doctest::Approx(1.0));
    for (uint32_t i = 0; i < 6; ++i) f.theta_t[i] = angles[i];
    std::swap(f.target[1], f.target[4]); /* the hands swapped alone */
    const double swapped = ravac__central_agreement(&f);
    CHECK(swapped < 0.8);
    std::swap(f.target[1], f.target[4]);
    f.theta_t[1] = angles[0] - 0.1; /* the right hand's direction next to the head's: its */
    f.theta_t[0] = angles[0];       /* order against the head is noise, and left out */
    f.theta_s[1] = angles[0] + 0.1;
    CHECK(ravac__central_agreement(&f) == doctest::Approx(1.0));
    f.theta_ok_t[2] = 0; /* undefined directions are left out too */
    CHECK(ravac__central_agreement(&f) == doctest::Approx(1.0));

    MirrorPair mp; /* the directions at the centres of a real mesh and of its mirror image */
    double theta[2][RAVAC__MAX_MATCH];
    unsigned char ok[2][RAVAC__MAX_MATCH];
    for (int q = 0; q < 2; ++q) {
        ravac__side side;
        std::vector<float> storage;
        side_of(side, mp.shapes[q], MirrorPair::six_points(), storage, &mp.pool);
        float *normal = ravac__outward_normals(&mp.shapes[q]->mesh, &mp.pool);
        REQUIRE(normal != nullptr);
        const uint32_t centre = ravac__centre(&side);
        REQUIRE(centre != RAVAC_NO_MATCH);
        ravac__central_directions(&side, normal, centre, theta[q], ok[q]);
        ravac__free(&mp.pool, normal);
    }
    size_t defined = 0, reversed = 0;
    for (uint32_t a = 0; a < 6; ++a)
        for (uint32_t b = a + 1; b < 6; ++b)
            for (uint32_t c = b + 1; c < 6; ++c) {
                double g0, g1;
                if (!ok[0][a] || !ok[0][b] || !ok[0][c] || !ok[1][a] || !ok[1][b] || !ok[1][c]) continue;
                const int o0 = ravac__cyclic_order(theta[0][a], theta[0][b], theta[0][c], &g0);
                const int o1 = ravac__cyclic_order(theta[1][a], theta[1][b], theta[1][c], &g1);
                if (g0 < RAVAC__FLIP_CENTRAL_GAP || g1 < RAVAC__FLIP_CENTRAL_GAP) continue;
                ++defined;
                reversed += o0 != o1;
            }
    CHECK(defined >= 5);
    CHECK(reversed == defined);
}

/* The mirror twins (ravac__flip_twins) of a layout symmetric under x -> -x: a body's head top,
   ears, hands, feet and back, listed out of order and with extremity indices that are not
   0..n-1. Every lateral point's twin is its reflection and every point on the mid-plane is
   its own, also with the points moved a little off the symmetry (by up to 2% of the body's
   size). Fewer than three extremities have no twins, and a refused allocation is reported. */
TEST_CASE("the mirror twins of a symmetric layout are its reflection")
{
    /* x, y, z; the mirror of point i is the point with x negated */
    const double body[8][3] = {{0, 1.8, 0},       {-0.15, 1.6, 0}, {0.15, 1.6, 0},  {-1, 0.6, 0.2},
                               {1, 0.6, 0.2},     {-0.4, -1.5, 0.3}, {0.4, -1.5, 0.3}, {0, 0.2, -0.5}};
    const uint32_t mirror_of[8] = {0, 2, 1, 4, 3, 6, 5, 7};
    const uint32_t order[8] = {5, 0, 3, 7, 2, 6, 1, 4}; /* e[k] is body point order[k] */
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.02, 0.02);
    for (int noisy = 0; noisy < 2; ++noisy) {
        CAPTURE(noisy);
        /* the side's extremity 2 + k is body point order[k] (0 and 1 are far decoys) */
        std::vector<double> p(3 * 10, 0.0);
        p[0] = 50, p[3] = -50;
        for (uint32_t k = 0; k < 8; ++k)
            for (int c = 0; c < 3; ++c) p[3 * (2 + k) + c] = body[order[k]][c] + (noisy ? u(rng) : 0.0);
        ravac__side side;
        points_side(side, p);
        uint32_t e[8], sigma[8];
        for (uint32_t k = 0; k < 8; ++k) e[k] = 2 + k;
        ravac_allocator none;
        std::memset(&none, 0, sizeof none);
        ravac__pool pool;
        ravac__pool_init(&pool, &none);
        int found = 0;
        REQUIRE(ravac__flip_twins(&side, e, 8, sigma, &found, &pool) == RAVAC_OK);
        REQUIRE(found);
        for (uint32_t k = 0; k < 8; ++k) {
            CAPTURE(k);
            REQUIRE(sigma[k] < 8);
            CHECK(order[sigma[k]] == mirror_of[order[k]]);
        }
        CHECK(ravac__flip_twins(&side, e, 2, sigma, &found, &pool) == RAVAC_OK);
        CHECK(!found);
        CHECK(pool.bytes == 0);
        ravac__pool_release(&pool);

        ravac_allocator refuse{};
        refuse.allocate = refuse_allocation;
        refuse.deallocate = unused_deallocation;
        ravac__pool_init(&pool, &refuse);
        CHECK(ravac__flip_twins(&side, e, 8, sigma, &found, &pool) == RAVAC_ERROR_OUT_OF_MEMORY);
        CHECK(!found);
        ravac__pool_release(&pool);
    }
}

/* The dense stage's cover cache (ravac__disks): regions sampled with every sample's disk
   computed once give the samples that the incremental runs give, also when a later region
   asks for a larger radius than a disk holds (it is then computed again), and they leave
   the work clean (no covered vertex) for the next region. So does a cache whose disks come
   at a vertex's third cover (as the voting's come at its RAVAC__VOTING_DISK_LATE-th), which
   mixes plain runs and disks in one sampling. */
TEST_CASE("cached covers give the dense samples that fresh covers give")
{
    ravac_shape *shape = wavy_grid(40);
    const uint32_t n = shape->mesh.vertex_count;
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac__sampling_work plain, cached, late;
    ravac__disks disks, late_disks;
    REQUIRE(ravac__sampling_work_init(&plain, n, &pool) == RAVAC_OK);
    REQUIRE(ravac__sampling_work_init(&cached, n, &pool) == RAVAC_OK);
    REQUIRE(ravac__sampling_work_init(&late, n, &pool) == RAVAC_OK);
    REQUIRE(ravac__disks_init(&disks, n, &pool) == RAVAC_OK);
    REQUIRE(ravac__disks_init(&late_disks, n, &pool) == RAVAC_OK);
    cached.disks = &disks;
    late_disks.late = 3;
    late.disks = &late_disks;
    std::vector<uint32_t> a(RAVAC__MAX_DENSE), b(RAVAC__MAX_DENSE), c(RAVAC__MAX_DENSE), first;
    const float radii[] = {2.0f, 2.0f, 1.5f, 3.5f, 2.0f};
    size_t recomputed = 0, total = 0;
    for (int r = 0; r < 5; ++r) {
        /* a band of the grid, shifted per region, so that regions overlap */
        for (ravac__sampling_work *w : {&plain, &cached, &late}) {
            w->region_count = 0;
            for (uint32_t v = 0; v < n; ++v) {
                w->mask[v] = (v % 40 + 5 * r) % 40 < 24;
                if (w->mask[v]) w->region[w->region_count++] = v;
            }
        }
        size_t before = disks.count;
        uint32_t ca = ravac__dense_samples(shape, &plain, first.data(), (uint32_t)first.size(), radii[r], a.data());
        uint32_t cb = ravac__dense_samples(shape, &cached, first.data(), (uint32_t)first.size(), radii[r], b.data());
        uint32_t cc = ravac__dense_samples(shape, &late, first.data(), (uint32_t)first.size(), radii[r], c.data());
        REQUIRE(ca == cb);
        REQUIRE(ca == cc);
        CHECK(ca > 20);
        CHECK(std::memcmp(a.data(), b.data(), ca * sizeof a[0]) == 0);
        CHECK(std::memcmp(a.data(), c.data(), ca * sizeof a[0]) == 0);
        if (r == 3) recomputed = disks.count - before; /* a larger radius than the disks hold */
        total += ca;
        /* the next region starts from these samples, as ravac__resample_region does */
        first.assign(b.begin(), b.begin() + (cb < 40 ? cb : 40));
        uint32_t still = 0;
        for (uint32_t v = 0; v < n; ++v) still += cached.nearest[v] != INFINITY;
        CHECK(still == 0);
    }
    CHECK(recomputed > 0);
    CHECK(total > 100);
    /* the late cache made disks (the first samples are covered in every region), fewer */
    CHECK(late_disks.count > 0);
    CHECK(late_disks.count < disks.count);
    ravac__disks_free(&late_disks, nullptr);
    ravac__disks_free(&disks, nullptr);
    ravac__pool_release(&pool);
    ravac_shape_destroy(shape);
}

/* The cells of a dense sampling (ravac__cells): every region vertex within the radius of a
   sample is in exactly one cell, that of its nearest sample (the earliest on a tie; the
   distances from each sample alone, along the edges as the covers run), and nothing else
   is; with and without the cover cache. Then ravac__dense_images: a source sample whose
   distances equal a vertex of its target sample's cell takes that vertex, the forced
   pairs and the unmatched keep theirs, and without cells every image is the sample. */
TEST_CASE("the cells of a dense sampling: each covered region vertex in its nearest sample's")
{
    ravac_shape *shape = wavy_grid(40);
    const uint32_t n = shape->mesh.vertex_count;
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac__dijkstra d;
    REQUIRE(ravac__dijkstra_init(&d, n, &pool) == RAVAC_OK);
    std::vector<float> field(n);
    for (int cached = 0; cached < 2; ++cached) {
        CAPTURE(cached);
        ravac__sampling_work w;
        ravac__disks disks;
        REQUIRE(ravac__sampling_work_init(&w, n, &pool) == RAVAC_OK);
        REQUIRE(ravac__disks_init(&disks, n, &pool) == RAVAC_OK);
        if (cached) w.disks = &disks;
        std::vector<uint32_t> owner(n), list(n), start(RAVAC__MAX_DENSE + 1);
        w.owner = owner.data();
        w.cell_list = list.data();
        w.cell_start = start.data();
        std::vector<uint32_t> samples(RAVAC__MAX_DENSE), first = {5, 1200};
        for (int r = 0; r < 3; ++r) {
            CAPTURE(r);
            const float radius = 1.5f + 0.5f * (float)r;
            w.region_count = 0;
            for (uint32_t v = 0; v < n; ++v) {
                w.mask[v] = (v % 40 + 7 * r) % 40 < 26;
                if (w.mask[v]) w.region[w.region_count++] = v;
            }
            const uint32_t count = ravac__dense_samples(shape, &w, first.data(), (uint32_t)first.size(), radius,
                                                        samples.data());
            REQUIRE(count > 20);
            CHECK(w.dirty_count == 0);
            uint32_t still = 0;
            for (uint32_t v = 0; v < n; ++v) still += w.nearest[v] != INFINITY;
            CHECK(still == 0);
            /* the nearest sample of every vertex, from each sample's own field */
            std::vector<float> best(n, INFINITY);
            std::vector<uint32_t> nearest(n, RAVAC_NO_MATCH);
            for (uint32_t i = 0; i < count; ++i) {
                std::fill(field.begin(), field.end(), INFINITY);
                ravac__dijkstra_run(&shape->mesh.graph, &d, field.data(), &samples[i], 1, radius, 1, RAVAC_NO_MATCH);
                ravac__dijkstra_clear(&d, nullptr);
                for (uint32_t v = 0; v < n; ++v)
                    if (field[v] <= radius && field[v] < best[v]) best[v] = field[v], nearest[v] = i;
            }
            std::vector<uint32_t> cell_of(n, RAVAC_NO_MATCH);
            CHECK(start[0] == 0);
            for (uint32_t i = 0; i < count; ++i) {
                REQUIRE(start[i] <= start[i + 1]);
                for (uint32_t j = start[i]; j < start[i + 1]; ++j) {
                    CHECK(cell_of[list[j]] == RAVAC_NO_MATCH); /* listed once */
                    cell_of[list[j]] = i;
                }
            }
            uint32_t wrong = 0, listed = 0;
            for (uint32_t v = 0; v < n; ++v) {
                const uint32_t want = w.mask[v] ? nearest[v] : RAVAC_NO_MATCH;
                wrong += cell_of[v] != want;
                listed += cell_of[v] != RAVAC_NO_MATCH;
            }
            CHECK(wrong == 0);
            CHECK(listed == start[count]);
            CHECK(listed > w.region_count / 2);
            if (r == 2) { /* the images, on this last sampling as the target's */
                const uint32_t big = start[count] - start[count - 1] > 1 ? count - 1 : 3;
                REQUIRE(start[big + 1] - start[big] > 1);
                const uint32_t chosen = list[start[big]] != samples[big] ? list[start[big]] : list[start[big] + 1];
                REQUIRE(chosen != samples[big]);
                /* three target fields; the source's (a copy) shifted so that sample p's
                   distances are those of the chosen vertex */
                std::vector<std::vector<float>> ft(3, std::vector<float>(n)), fs(3, std::vector<float>(n));
                const uint32_t corner[3] = {0, 40, 41 * 41 - 1};
                for (int l = 0; l < 3; ++l) {
                    ravac__geodesic_field(&shape->mesh.graph, &d, ft[l].data(), &corner[l], 1, 0);
                    for (uint32_t v = 0; v < n; ++v) fs[l][v] = 2.0f * ft[l][v]; /* kappa 2 */
                }
                std::vector<uint32_t> src(count), r2c(count), image(count, 7u);
                for (uint32_t p = 0; p < count; ++p) src[p] = samples[p], r2c[p] = p;
                src[big] = chosen; /* its exact image lies in the cell of target sample big */
                r2c[4] = RAVAC_NO_MATCH;
                const float *fsp[3] = {fs[0].data(), fs[1].data(), fs[2].data()};
                const float *ftp[3] = {ft[0].data(), ft[1].data(), ft[2].data()};
                ravac__dense_images(&w, src.data(), count, samples.data(), r2c.data(), fsp, ftp, 2.0, image.data());
                CHECK(image[big] == chosen);
                CHECK(image[4] == 7u); /* unmatched: untouched */
                for (uint32_t p = 0; p < 3; ++p) CHECK(image[p] == samples[p]); /* forced */
                for (uint32_t p = 3; p < count; ++p) /* the sample, or a vertex of its cell */
                    if (r2c[p] != RAVAC_NO_MATCH) CHECK((image[p] == samples[p] || cell_of[image[p]] == p));
                ravac__sampling_work bare = w;
                bare.cell_start = nullptr;
                ravac__dense_images(&bare, src.data(), count, samples.data(), r2c.data(), fsp, ftp, 2.0, image.data());
                for (uint32_t p = 0; p < count; ++p)
                    if (r2c[p] != RAVAC_NO_MATCH) CHECK(image[p] == samples[p]);
            }
            first.assign(samples.begin(), samples.begin() + 6);
        }
        w.owner = w.cell_list = w.cell_start = nullptr; /* the vectors' */
        ravac__disks_free(&disks, nullptr);
    }
    ravac__pool_release(&pool);
    ravac_shape_destroy(shape);
}

/* ravac__region with extra cuts (the dense stage's images of tips on a cut): a triplet of
   three corners of a grid, and a field from a fourth point; the region loses exactly the
   vertices within the radius on that field, and nothing for a radius of 0 or less. */
TEST_CASE("a triplet's region also gives way within the radius of an extra field")
{
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    const int cells = 30, w = cells + 1;
    ravac_shape *shape = wavy_grid(cells);
    const uint32_t n = shape->mesh.vertex_count;
    std::vector<uint32_t> tips = {0u, (uint32_t)cells, (uint32_t)(cells * w)};
    std::vector<float> storage;
    ravac__side side;
    side_of(side, shape, tips, storage, &pool);
    ravac__sampling_work work;
    REQUIRE(ravac__sampling_work_init(&work, n, &pool) == RAVAC_OK);
    const uint32_t m[3] = {0, 1, 2}, centre = (uint32_t)(15 * w + 15);
    std::vector<float> field(n);
    ravac__dijkstra d;
    REQUIRE(ravac__dijkstra_init(&d, n, &pool) == RAVAC_OK);
    ravac__geodesic_field(&shape->mesh.graph, &d, field.data(), &centre, 1, shape->edges_only);
    const float *fields[1] = {field.data()};
    double g_lmax = 0.0;
    const double whole = ravac__region(&side, m, nullptr, nullptr, nullptr, 0, &work, &g_lmax);
    const uint32_t all = work.region_count;
    std::vector<unsigned char> before(work.mask, work.mask + n);
    CHECK(all > n / 4);
    for (double radius : {5.0, 0.0, -3.0}) {
        CAPTURE(radius);
        const double area = ravac__region(&side, m, nullptr, fields, &radius, 1, &work, &g_lmax);
        uint32_t expect = 0;
        bool same = true;
        for (uint32_t v = 0; v < n; ++v) {
            const bool in = before[v] && !(radius > 0.0 && field[v] <= radius);
            expect += in;
            same = same && (work.mask[v] != 0) == in;
        }
        CHECK(same);
        CHECK(work.region_count == expect);
        if (radius > 0.0) CHECK((expect < all - 40 && area < whole));
        else CHECK((expect == all && area == whole));
    }
    ravac_shape_destroy(shape);
    ravac__pool_release(&pool);
}

/* A tube (radius 1, length 6 or `length`) open at both ends, each a cut whose rim is a
   crown of points 1.5 high: `top` points above, `bottom` below. mu peaks at every point of
   both crowns. */
static ravac_shape *crowned_tube(int top, int bottom, double length = 6.0)
{
    const double pi = 3.14159265358979323846;
    const int around = 60, rings = (int)(50.0 * length / 6.0);
    std::vector<float> p;
    std::vector<uint32_t> t;
    for (int i = 0; i < rings; ++i)
        for (int a = 0; a < around; ++a) {
            const double theta = 2.0 * pi * a / around, u = (double)i / (rings - 1);
            const double z = length * u + 1.5 * std::pow(u, 4.0) * (0.5 + 0.5 * std::cos(top * theta)) -
                             1.5 * std::pow(1.0 - u, 4.0) * (0.5 + 0.5 * std::cos(bottom * theta));
            p.insert(p.end(), {(float)std::cos(theta), (float)std::sin(theta), (float)z});
        }
    for (int i = 0; i + 1 < rings; ++i)
        for (int a = 0; a < around; ++a) {
            uint32_t v = (uint32_t)(i * around + a), w = (uint32_t)(i * around + (a + 1) % around);
            t.insert(t.end(), {v, w, w + (uint32_t)around, v, w + (uint32_t)around, v + (uint32_t)around});
        }
    return shape_of(p, t);
}

/* ravac__leave_cut_tips on a tube with 3 points above and 8 below: the upper cut holds 3
   (RAVAC__CUT_TIPS_MIN), fewer than half of the 11 extremities, and 8 remain
   (RAVAC__CUT_TIPS_LEFT), so its extremities leave the match; the lower rim holds more than
   half (it is the shape's outline, as a patch's rim is: every extremity of a patch lies on
   it) and its extremities stay. Those left out follow the others, in the shape's order, with
   their fields and geodesics, for the dense stage. With 2 points above (a stump's few) all
   10 stay, with 3 above and 5 below (5 would remain) all 8, and on a tube of length 30 all
   11: the upper rim reaches less than RAVAC__CUT_TIPS_REACH of the diameter (a limb's
   stump). */
TEST_CASE("the extremities of a cut's rim leave the match, those of a stump or an outline stay")
{
    const struct { int above, below; double length; } stays[] = {{2, 8, 6.0}, {3, 5, 6.0}, {3, 8, 30.0}};
    for (const auto &c : stays) {
        const int above = c.above, below = c.below;
        CAPTURE(above);
        CAPTURE(below);
        ravac_shape *kept = crowned_tube(above, below, c.length);
        const uint32_t vn = kept->mesh.vertex_count;
        REQUIRE(kept->extremity_count == (size_t)(above + below));
        ravac__side side;
        ravac__side_init(&side, kept, nullptr, 0);
        std::vector<uint32_t> rim(vn);
        std::vector<unsigned char> seen(vn, 0);
        ravac__leave_cut_tips(&side, rim.data(), seen.data());
        CHECK(side.n == (uint32_t)(above + below));
        CHECK(side.all == (uint32_t)(above + below));
        for (uint32_t i = 0; i < side.all; ++i) CHECK(side.index[i] == i);
        if (c.length > 6.0) { /* the upper rim is a cut, but a short one */
            uint32_t top = 0;
            for (uint32_t e = 1; e < side.all; ++e)
                if (kept->mesh.positions[3 * (size_t)side.vertex[e] + 2] >
                    kept->mesh.positions[3 * (size_t)side.vertex[top] + 2])
                    top = e;
            CHECK(ravac__on_cut(&side, top, seen.data(), rim.data()));
            const uint32_t count = ravac__rim_of(&kept->mesh, side.vertex[top], rim.data(), seen.data());
            CHECK(ravac__rim_reach(&side, top, rim.data(), count) < RAVAC__CUT_TIPS_REACH * kept->diameter);
        }
        ravac_shape_destroy(kept);
    }
    ravac_shape *shape = crowned_tube(3, 8);
    const uint32_t n = (uint32_t)shape->extremity_count, vn = shape->mesh.vertex_count;
    uint32_t up = 0;
    for (uint32_t e = 0; e < n; ++e) {
        REQUIRE(shape->mesh.boundary[shape->extremity_welded[e]]);
        up += shape->mesh.positions[3 * (size_t)shape->extremity_welded[e] + 2] > 3.0f;
    }
    REQUIRE(up == 3);
    REQUIRE(n == 11);
    ravac__side side;
    ravac__side_init(&side, shape, nullptr, 0);
    std::vector<uint32_t> rim(vn);
    std::vector<unsigned char> seen(vn, 0);
    ravac__leave_cut_tips(&side, rim.data(), seen.data());
    CHECK(side.all == n);
    CHECK(side.n == n - up);
    CHECK(std::count(seen.begin(), seen.end(), 0) == (long)vn);
    for (uint32_t i = 0; i < side.all; ++i) {
        const uint32_t e = side.index[i];
        CHECK((shape->mesh.positions[3 * (size_t)side.vertex[i] + 2] > 3.0f) == (i >= side.n));
        if (i + 1 < side.n || (i >= side.n && i + 1 < side.all)) CHECK(side.index[i + 1] > e);
        CHECK(side.vertex[i] == shape->extremity_welded[e]);
        CHECK(side.field[i] == shape->fields + (size_t)e * vn);
        for (uint32_t j = 0; j < side.all; ++j) CHECK(ravac__g(&side, i, j) == side.field[i][side.vertex[j]]);
    }
    ravac_shape_destroy(shape);
}

/* ravac__near_swaps: on a wavy grid matched onto itself (the identity is an exact isometry),
   two tips 3 apart (0.07 of the diameter) with crossed targets are uncrossed; two far corners
   crossed are not its business (the mirror-twin search decides those) and stay crossed. */
TEST_CASE("near tips with crossed partners swap back; far ones are left alone")
{
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    const int cells = 30, w = cells + 1;
    ravac_shape *shape = wavy_grid(cells);
    std::vector<uint32_t> tips = {0u, (uint32_t)cells, (uint32_t)(cells * w), (uint32_t)(cells * w + cells),
                                  (uint32_t)(cells * w + cells - 3)};
    std::vector<float> storage;
    ravac__side side;
    side_of(side, shape, tips, storage, &pool);
    std::vector<double> gamma(RAVAC__MAX_MATCH * RAVAC__MAX_MATCH, 0.5);
    for (int crossed_far = 0; crossed_far < 2; ++crossed_far) {
        CAPTURE(crossed_far);
        ravac__match_pair m[5];
        for (uint32_t i = 0; i < 5; ++i) m[i].source = m[i].target = i, m[i].confidence = 0.5;
        if (crossed_far) m[0].target = 1, m[1].target = 0;
        else m[3].target = 4, m[4].target = 3;
        ravac__near_swaps(&side, &side, gamma.data(), m, 5);
        for (uint32_t i = 0; i < 5; ++i) {
            CAPTURE(m[i].source);
            uint32_t expect = m[i].source;
            if (crossed_far && m[i].source < 2) expect = 1 - m[i].source;
            CHECK(m[i].target == expect);
        }
    }
    ravac_shape_destroy(shape);
    ravac__pool_release(&pool);
}

/* ravac__combine's outlier removal (section 6, RAVAC__OUTLIERS_FEW): a jump removes the few
   matches below it, not the many. The votes are those of TOSCA low-res horse0 -> horse5: ten
   one-to-one pairs on the diagonal, 0.758 ... 0.649 and one outlier at 0.170. After the
   outlier, the nine left have a gap of 0.053 below the second one (more than 3 times their
   mean gap of 0.0136); the paper's rule alone went on removing the least confident of them
   (five were left). */
TEST_CASE("combining removes the few below a jump of the confidences, not the many")
{
    const double top[10] = {0.758, 0.744, 0.691, 0.687, 0.675, 0.671, 0.661, 0.650, 0.649, 0.170};
    std::vector<double> gamma(RAVAC__MAX_MATCH * RAVAC__MAX_MATCH, 0.0);
    for (uint32_t i = 0; i < 10; ++i) gamma[i * RAVAC__MAX_MATCH + i] = top[i];
    ravac__match_config cfg;
    std::memset(&cfg, 0, sizeof cfg);
    cfg.confidence_jump = RAVAC_DEFAULT_CONFIDENCE_JUMP;
    cfg.outlier_jump = RAVAC_DEFAULT_OUTLIER_JUMP;
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac__match_pair m[RAVAC__MAX_MATCH];
    uint32_t count = 0;
    size_t rounds = 0;
    REQUIRE(ravac__combine(gamma.data(), 10, 10, &cfg, m, &count, &rounds, &pool) == RAVAC_OK);
    CHECK(count == 9);
    CHECK(rounds == 2);
    for (uint32_t i = 0; i < count; ++i) {
        CAPTURE(i);
        CHECK(m[i].source == i);
        CHECK(m[i].target == i);
    }
    /* a jump with few below it still counts: 8 tight matches and two far below */
    for (uint32_t i = 0; i < 10; ++i) m[i].confidence = i < 8 ? 0.70 - 0.002 * i : 0.30 - 0.01 * i;
    CHECK(ravac__has_outlier(m, 10, RAVAC_DEFAULT_OUTLIER_JUMP));
    /* and with many below it, not: 2 far above 8 tight ones */
    for (uint32_t i = 0; i < 10; ++i) m[i].confidence = i < 2 ? 0.90 - 0.01 * i : 0.60 - 0.002 * i;
    CHECK(!ravac__has_outlier(m, 10, RAVAC_DEFAULT_OUTLIER_JUMP));
    ravac__pool_release(&pool);
}

/* ravac__flip_parts: a layout of nine points (a head, two feet, two hands of three
   fingertips each, the hands mirror images of each other) matched onto itself with the two
   hands swapped, and nothing else. Every single move or swap of a fingertip leaves a worse
   mix, but the exchange of the two hands as parts gives back the identity (fit 0); from the
   identity no exchange helps. */
TEST_CASE("the mirror-twin search exchanges two parts whole")
{
    const std::vector<double> p = {0, 1.6, 0,  -0.3, -1.5, 0,   0.3, -1.5, 0,
                                   -1, 0, 0,   -1.05, 0.1, 0,  -1.1, 0.05, 0.1,
                                   1, 0, 0,    1.05, 0.1, 0,   1.1, 0.05, 0.1};
    std::vector<float> positions(p.begin(), p.end());
    ravac_shape shape;
    std::memset(&shape, 0, sizeof shape);
    shape.mesh.positions = positions.data();
    ravac__side side;
    points_side(side, p);
    side.shape = &shape;
    for (uint32_t i = 0; i < 9; ++i) {
        side.vertex[i] = i;
        for (uint32_t j = 0; j < 9; ++j)
            shape.diameter = std::max(shape.diameter, (float)side.g[i * RAVAC__MAX_MATCH + j]);
    }
    std::vector<double> gamma(RAVAC__MAX_MATCH * RAVAC__MAX_MATCH, 0.5);
    ravac__flip_search f;
    std::memset(&f, 0, sizeof f);
    f.S = f.T = &side;
    f.gamma = gamma.data();
    f.n = f.n0 = 9;
    for (uint32_t i = 0; i < 9; ++i) {
        f.source[i] = i;
        f.target[i] = i < 3 ? i : i < 6 ? i + 3 : i - 3; /* the hands swapped */
        f.top[i] = 0.5;
        ravac__extremity_position(&side, i, f.x + 3 * i);
        f.options[i][0] = f.target[i];
        f.option_count[i] = 1;
    }
    ravac__flip_part_init(f.T, f.part);
    ravac__flip_part_init(f.S, f.part_s);
    CHECK(f.part[4] == 3); /* fingertips 0.11-0.15 apart: one part per hand */
    CHECK(f.part[5] == 3);
    CHECK(f.part[8] == 6);
    CHECK(f.part[1] == 1); /* feet 0.6 apart: two parts */
    CHECK(f.part[2] == 2);
    double fit = ravac__flip_fit(&f, INFINITY);
    CHECK(fit > 0.05);
    CHECK(!ravac__flip_step(&f, &fit)); /* the options hold nothing else */
    REQUIRE(ravac__flip_parts(&f, &fit));
    for (uint32_t i = 0; i < 9; ++i) CHECK(f.target[i] == i);
    CHECK(fit == doctest::Approx(0.0).epsilon(1e-9));
    CHECK(!ravac__flip_parts(&f, &fit));
    /* the sources' hands swapped instead: both parts are matched, which is no move of the
       source parts (an exchange of two matched parts is left to the targets') */
    for (uint32_t i = 0; i < 9; ++i) {
        f.source[i] = i < 3 ? i : i < 6 ? i + 3 : i - 3;
        f.target[i] = i;
        ravac__extremity_position(&side, f.source[i], f.x + 3 * i);
    }
    fit = ravac__flip_fit(&f, INFINITY);
    CHECK(fit > 0.05);
    CHECK(!ravac__flip_source_parts(&f, 0.25, &fit));
    for (uint32_t i = 0; i < 9; ++i) CHECK(f.source[i] == (i < 3 ? i : i < 6 ? i + 3 : i - 3));
}

/* Two sides of points (ps, pt: 3 coordinates each), geodesics their distances, on shapes
   whose vertices are the points. */
struct PointSides {
    std::vector<float> fs, ft;
    ravac_shape shape_s, shape_t;
    ravac__side S, T;
    PointSides(const std::vector<double> &ps, const std::vector<double> &pt)
        : fs(ps.begin(), ps.end()), ft(pt.begin(), pt.end())
    {
        std::memset(&shape_s, 0, sizeof shape_s);
        std::memset(&shape_t, 0, sizeof shape_t);
        shape_s.mesh.positions = fs.data();
        shape_t.mesh.positions = ft.data();
        points_side(S, ps);
        points_side(T, pt);
        S.shape = &shape_s;
        T.shape = &shape_t;
        for (uint32_t i = 0; i < S.n; ++i) S.vertex[i] = i;
        for (uint32_t i = 0; i < T.n; ++i) T.vertex[i] = i;
    }
};

/* A search over matches i -> i (i < n) of S and T, each with vote 0.6 and no other option. */
static void identity_search(ravac__flip_search &f, const ravac__side &S, const ravac__side &T,
                            std::vector<double> &gamma, uint32_t n)
{
    std::memset(&f, 0, sizeof f);
    f.S = &S;
    f.T = &T;
    f.gamma = gamma.data();
    f.n = f.n0 = n;
    for (uint32_t i = 0; i < n; ++i) {
        f.source[i] = f.target[i] = i;
        gamma[i * RAVAC__MAX_MATCH + i] = f.top[i] = 0.6;
        ravac__extremity_position(&S, i, f.x + 3 * i);
        f.options[i][0] = i;
        f.option_count[i] = 1;
    }
}

/* The central order's directions of points ps, pt, taken from (0, 0) in the x-y plane. */
static void central_from_origin(ravac__flip_search &f, const std::vector<double> &ps,
                                const std::vector<double> &pt)
{
    for (uint32_t i = 0; i < f.S->n; ++i) {
        f.theta_s[i] = std::atan2(ps[3 * i + 1], ps[3 * i]);
        f.theta_ok_s[i] = 1;
    }
    for (uint32_t i = 0; i < f.T->n; ++i) {
        f.theta_t[i] = std::atan2(pt[3 * i + 1], pt[3 * i]);
        f.theta_ok_t[i] = 1;
    }
}

/* ravac__flip_source_parts: a body (head, feet, two hands of three fingertips, mirror images
   of each other) against a copy without its left hand. The source's left hand holds the
   target's right hand (a mirror image: no geodesic tells it), its own right hand, unmatched,
   votes nearly as much for it. A move of one fingertip leaves a worse mix; the move of the
   whole hand gives the right map, which the central order (directions from the body's
   centre) prefers. No move for votes beyond the tolerance (0.4 against 0.6, with 0.25). */
TEST_CASE("the mirror-twin search moves a hand to the unmatched twin whole")
{
    const std::vector<double> ps = {0, 1.6, 0,  -0.3, -1.5, 0,   0.3, -1.5, 0,
                                    -1, 0, 0,   -1.05, 0.1, 0,  -1.1, 0.05, 0.1,
                                    1, 0, 0,    1.05, 0.1, 0,   1.1, 0.05, 0.1};
    const std::vector<double> pt = {0, 1.6, 0,  -0.3, -1.5, 0,   0.3, -1.5, 0,
                                    1, 0, 0,    1.05, 0.1, 0,   1.1, 0.05, 0.1};
    PointSides sides(ps, pt);
    ravac__side &S = sides.S, &T = sides.T;
    const std::vector<float> &fs = sides.fs;
    sides.shape_s.diameter = sides.shape_t.diameter = 3.2f;
    for (int variant = 0; variant < 2; ++variant) { /* 0: the move; 1: votes too low */
        std::vector<double> gamma(RAVAC__MAX_MATCH * RAVAC__MAX_MATCH, 0.0);
        ravac__flip_search f;
        identity_search(f, S, T, gamma, 6);
        for (uint32_t i = 6; i < 9; ++i) gamma[i * RAVAC__MAX_MATCH + i - 3] = variant ? 0.4 : 0.55;
        gamma[7 * RAVAC__MAX_MATCH + 3] = variant ? 0.4 : 0.5; /* a worse choice for one tip */
        f.central = 1.0;
        central_from_origin(f, ps, pt);
        ravac__flip_part_init(&S, f.part_s);
        ravac__flip_part_init(&T, f.part);
        CHECK(f.part_s[5] == 3); /* one part per hand */
        CHECK(f.part_s[8] == 6);
        double fit = ravac__flip_fit(&f, INFINITY), before = fit;
        CHECK(fit > 0.05); /* the mirrored hand: the central order disagrees */
        ravac__flip_sources(&f, 0.25, &fit); /* one fingertip at a time: no better */
        for (uint32_t i = 0; i < 6; ++i) CHECK(f.source[i] == i);
        const int moved = ravac__flip_source_parts(&f, 0.25, &fit);
        if (variant) {
            CHECK(!moved);
            CHECK(fit == before);
            for (uint32_t i = 0; i < 6; ++i) CHECK(f.source[i] == i);
            continue;
        }
        REQUIRE(moved);
        CHECK(fit < before);
        CHECK(fit == doctest::Approx(ravac__flip_fit(&f, INFINITY)));
        for (uint32_t i = 0; i < 6; ++i) {
            CHECK(f.source[i] == (i < 3 ? i : i + 3)); /* the right hand, tip for tip */
            CHECK(f.x[3 * i] == (double)fs[3 * f.source[i]]); /* the positions moved along */
        }
        /* only the votes given up are left: (0.6 - 0.55) / 0.6 for three of the six */
        CHECK(fit == doctest::Approx(3.0 * 0.05 / 0.6 / 6.0).epsilon(1e-6));
    }
}

/* The drops of the mirror-twin search (ravac__flip_drop): a body whose target lost its left
   arm. The source's left hand and left elbow hold the target's right hand and right elbow
   (a mirror image of the arm), its own right hand, unmatched, votes nearly as much for the
   target's right hand. The move puts it in the left hand's place and drops the left elbow's
   match, the one that disagrees most with it and whose source lies nearest the left hand;
   the dropped vote counts as given up over the five matches there were. The central order
   (directions from the body's centre) is what tells the mirrored arm from the right one, as
   on the real crop. No move is made for a vote beyond the tolerance (0.4 against 0.6, with
   0.25), or when it would not lower the objective by 5%: without the central order the
   mirrored arm scores 0.238, and the move with a vote of 0.46 (0.247) would not pay. */
TEST_CASE("the mirror-twin search drops the match a twin leaves behind")
{
    /* left foot, right foot, head, left hand, left elbow, right hand (z = 0.2 for the hands,
       so that the layout is not flat) */
    const std::vector<double> ps = {-0.4, -1.5, 0,   0.4, -1.5, 0,   0, 1.6, 0,
                                    -1.0, 1.2, 0.2,  -0.5, 1.0, 0,   1.0, 1.2, 0.2};
    /* left foot, right foot, head, right hand, right elbow */
    const std::vector<double> pt = {-0.4, -1.5, 0,   0.4, -1.5, 0,   0, 1.6, 0,
                                    1.0, 1.2, 0.2,   0.5, 1.0, 0};
    PointSides sides(ps, pt);
    ravac__side &S = sides.S, &T = sides.T;
    const std::vector<float> &fs = sides.fs;
    for (int variant = 0; variant < 3; ++variant) { /* 0: the move; 1, 2: none */
        std::vector<double> gamma(RAVAC__MAX_MATCH * RAVAC__MAX_MATCH, 0.0);
        ravac__flip_search f;
        identity_search(f, S, T, gamma, 5);
        f.central = variant == 2 ? 0.0 : 1.0; /* the directions from (0, 0): central order */
        central_from_origin(f, ps, pt);
        gamma[5 * RAVAC__MAX_MATCH + 3] = variant == 1 ? 0.4 : variant == 2 ? 0.46 : 0.55;
        const double distortion = ravac__flip_distortion(&f);
        CHECK(distortion > 0.0);
        CHECK(distortion < RAVAC__FLIP_SIDES_GATE);
        double fit = ravac__flip_fit(&f, INFINITY), before = fit;
        CHECK(ravac__flip_worst_with(&f, 2) != 4); /* the head agrees with the elbow */
        ravac__flip_drop(&f, 0.25, &fit);
        if (variant) { /* a vote beyond the tolerance; an objective the move does not lower */
            CHECK(f.n == 5);
            for (uint32_t i = 0; i < 5; ++i) CHECK(f.source[i] == i);
            CHECK(fit == before);
            continue;
        }
        REQUIRE(f.n == 4);
        CHECK(f.n0 == 5);
        CHECK(f.dropped == 1.0);
        CHECK(fit < 0.95 * before);
        CHECK(fit == doctest::Approx(ravac__flip_fit(&f, INFINITY)));
        CHECK(ravac__flip_distortion(&f) < 1e-6); /* the right map: no distortion at all */
        bool hand = false;
        for (uint32_t i = 0; i < f.n; ++i) {
            CHECK(f.source[i] != 4); /* the left elbow's match is gone */
            CHECK(f.source[i] != 3);
            if (f.target[i] == 3) hand = f.source[i] == 5;
            else CHECK(f.source[i] == f.target[i]);
            CHECK(f.x[3 * i] == (double)fs[3 * f.source[i]]); /* the positions moved along */
        }
        CHECK(hand);
        /* the fit counts the dropped vote: (0.6 - 0.55) / 0.6 and 1, over the five */
        CHECK(fit == doctest::Approx((0.05 / 0.6 + 1.0) / 5.0).epsilon(1e-6));
    }
}

/* A ball with spikes of lengths len[k] along directions dir[k] (3 each): an extremity at
   every spike's tip. A latitude-longitude mesh, poles included. */
static ravac_shape *spiky_ball(const std::vector<double> &dir, const std::vector<double> &len)
{
    const int rings = 28, sectors = 56;
    std::vector<float> p;
    std::vector<uint32_t> t;
    auto put = [&](double x, double y, double z) {
        double r = 1.0;
        for (size_t k = 0; k < len.size(); ++k) {
            double d[3] = {dir[3 * k], dir[3 * k + 1], dir[3 * k + 2]};
            double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            double c = (x * d[0] + y * d[1] + z * d[2]) / l;
            if (c > 0.0) r += len[k] * std::pow(c, 40.0);
        }
        p.insert(p.end(), {(float)(r * x), (float)(r * y), (float)(r * z)});
    };
    put(0.0, 0.0, 1.0);
    for (int i = 1; i < rings; ++i)
        for (int j = 0; j < sectors; ++j) {
            const double pi = 3.14159265358979323846;
            double th = pi * i / rings, ph = 2.0 * pi * j / sectors;
            put(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        }
    put(0.0, 0.0, -1.0);
    const uint32_t south = (uint32_t)(p.size() / 3 - 1);
    auto at = [&](int i, int j) { return (uint32_t)(1 + (i - 1) * sectors + (j % sectors)); };
    for (int j = 0; j < sectors; ++j) {
        t.insert(t.end(), {0u, at(1, j), at(1, j + 1)});
        for (int i = 1; i + 1 < rings; ++i)
            t.insert(t.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        t.insert(t.end(), {south, at(rings - 1, j + 1), at(rings - 1, j)});
    }
    return shape_of(p, t);
}

/* ravac__vote works through the generators in the order of their target triplets, and a
   task reuses the target region of its previous generator when the triplet is the same.
   Every map's vote must be the one a fresh region gives, generator by generator. */
TEST_CASE("the voting's target order reuses regions and gives every map the vote of a fresh region")
{
    const std::vector<double> dir = {1, 0, 0, -1, 0.2, 0, 0, 1, 0, 0.1, -1, 0.3, 0, 0, 1, 0.3, 0.2, -1, 0.7, 0.7, 0.2};
    ravac_shape *a = spiky_ball(dir, {1.2, 1.0, 0.8, 1.1, 0.9, 1.3, 0.7});
    ravac_shape *b = spiky_ball(dir, {1.1, 1.0, 0.9, 1.2, 0.8, 1.2, 0.8});
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    ravac_match_options o;
    ravac__match_config cfg;
    REQUIRE(ravac__resolve_match_options(nullptr, &o, &cfg) == RAVAC_OK);
    ravac__side sides[2];
    ravac__side_init(&sides[0], a, nullptr, 0);
    ravac__side_init(&sides[1], b, nullptr, 0);
    REQUIRE(sides[0].n >= 6);
    REQUIRE(sides[1].n >= 6);
    ravac__ranking rank;
    std::memset(&rank, 0, sizeof rank);
    REQUIRE(ravac__generators(&sides[0], &sides[1], &cfg, &rank, &pool) == RAVAC_OK);
    REQUIRE(ravac__estimates(&sides[0], &sides[1], &cfg, &rank, &pool) == RAVAC_OK);
    ravac__qualify(&sides[0], &sides[1], &rank, 0);
    ravac__voting V;
    std::memset(&V, 0, sizeof V);
    V.S = &sides[0];
    V.T = &sides[1];
    V.cfg = &cfg;
    V.ranking = &rank;
    ravac_hooks hooks;
    std::memset(&hooks, 0, sizeof hooks);
    std::vector<double> gamma(RAVAC__MAX_MATCH * RAVAC__MAX_MATCH);
    ravac_match_stats stats;
    std::memset(&stats, 0, sizeof stats);
    ravac__run_chunk *spare = nullptr;
    REQUIRE(ravac__vote(&V, &rank.generators[3], &hooks, gamma.data(), &stats, &spare, &pool) == RAVAC_OK);
    ravac__run_chunks_free(&spare, &pool);
    const size_t count = V.generator_count;
    /* the order: every generator once, target triplets ascending, generator order within */
    std::vector<size_t> order(V.order, V.order + count), sorted(order);
    std::sort(sorted.begin(), sorted.end());
    for (size_t g = 0; g < count; ++g) CHECK(sorted[g] == g);
    size_t runs = 0;
    for (size_t k = 0; k < count; ++k) {
        uint32_t B = RAVAC__TARGET_MASK(V.generators[order[k]]);
        if (k == 0 || B != RAVAC__TARGET_MASK(V.generators[order[k - 1]])) ++runs;
        else CHECK(order[k] > order[k - 1]);
        if (k > 0) CHECK(ravac__triplet_rank(B) >= ravac__triplet_rank(RAVAC__TARGET_MASK(V.generators[order[k - 1]])));
    }
    CHECK(runs < count / 2); /* the regions were shared */
    CHECK(stats.maps_voted > 20);
    const std::vector<ravac__map_vote> shared(V.votes, V.votes + 6 * count);
    size_t voted = 0;
    for (size_t g = 0; g < count; ++g) { /* again, each with a region of its own */
        V.region_target[0] = 0;
        ravac__vote_generator(&V, 0, g);
        for (int p = 0; p < 6; ++p) {
            const ravac__map_vote &x = shared[6 * g + (size_t)p], &y = V.votes[6 * g + (size_t)p];
            REQUIRE(x.state == y.state);
            if (x.state != 1) continue;
            ++voted;
            CHECK(x.source_samples == y.source_samples);
            CHECK(x.target_samples == y.target_samples);
            for (int l = 0; l < 3; ++l) {
                CHECK(x.source[l] == y.source[l]);
                CHECK(x.target[l] == y.target[l]);
                CHECK(x.gamma[l] == y.gamma[l]);
            }
        }
    }
    CHECK(voted == stats.maps_voted);
    ravac__pool_release(&pool);
    ravac_shape_destroy(a);
    ravac_shape_destroy(b);
}

/* ravac__fit_energy's local terms: w's landmarks marked with a per-call stamp, then v's terms
   read in v's order. They must equal the sum formed by merging the two ascending lists, bit
   for bit, also across a wrap of the stamps. Source and target are two wavy grids with
   landmarks at different places (so that some of v's landmarks do not reach w). */
TEST_CASE("the vertex map's energy equals the merge of the two landmark lists, across a stamp wrap")
{
    ravac_shape *source = wavy_grid(30), *target = wavy_grid(30);
    const uint32_t n = source->mesh.vertex_count;
    ravac_allocator none;
    std::memset(&none, 0, sizeof none);
    ravac__pool pool;
    ravac__pool_init(&pool, &none);
    std::vector<uint32_t> ls_marks, lt_marks;
    for (uint32_t k = 0; k < 60; ++k) {
        ls_marks.push_back((k * 149u) % n);
        lt_marks.push_back((k * 149u + 33u) % n);
    }
    ravac__local_fields ls, lt;
    REQUIRE(ravac__local_fields_build(source, ls_marks.data(), 60, 6.0f, nullptr, 0, nullptr, &ls, &pool) == RAVAC_OK);
    REQUIRE(ravac__local_fields_build(target, lt_marks.data(), 60, 6.0f, nullptr, 0, nullptr, &lt, &pool) == RAVAC_OK);
    ravac__side T;
    std::memset(&T, 0, sizeof T);
    T.shape = target;
    ravac__dense D;
    std::memset(&D, 0, sizeof D);
    D.T = &T;
    D.kappa = 1.25;
    ravac__fit F;
    std::memset(&F, 0, sizeof F);
    F.D = &D;
    F.ls = &ls;
    F.lt = &lt;
    F.target_radius = 6.0;
    F.local = 1;
    F.r0 = 0.7;
    std::vector<double> weights(n + 1);
    std::vector<uint32_t> stamp(61, 0);
    std::vector<float> reach(61, 0.0f);
    F.weights = weights.data();
    F.stamp = stamp.data();
    F.reach = reach.data();
    F.landmarks = 60;
    stamp[60] = 0xFFFFFFFFu; /* the first call wraps the counter to 0, every unset stamp's value */
    size_t both = 0, only_v = 0;
    for (uint32_t v = 0; v < n; v += 7) {
        ravac__fit_source src;
        ravac__fit_source_init(&F, v, &src);
        for (uint32_t w = (v * 13u) % n, step = 0; step < 6; ++step, w = (w + 97u) % n) {
            double e = 0.0;
            uint32_t j = lt.offsets[w], je = lt.offsets[w + 1];
            for (uint32_t i = ls.offsets[v]; i < ls.offsets[v + 1]; ++i) { /* the merge */
                uint32_t k = ls.entry[i].id;
                double a = ls.entry[i].dist, wt = weights[i - ls.offsets[v]];
                while (j < je && lt.entry[j].id < k) ++j;
                if (j < je && lt.entry[j].id == k) e += std::fabs(a - D.kappa * lt.entry[j].dist) * wt, ++both;
                else e += (D.kappa * F.target_radius - a) * wt, ++only_v;
            }
            CHECK(ravac__fit_energy(&F, &src, w) == e);
        }
    }
    CHECK(stamp[60] < 1000u); /* it wrapped */
    CHECK(both > 100);
    CHECK(only_v > 100);
    ravac__local_fields_free(&pool, &ls);
    ravac__local_fields_free(&pool, &lt);
    ravac__pool_release(&pool);
    ravac_shape_destroy(source);
    ravac_shape_destroy(target);
}

TEST_CASE("the dense map's triplets: every 3-subset up to the cap, and each pair in enough of them")
{
    std::vector<ravac__dense_triplet> t(RAVAC__DENSE_PAIRS * RAVAC__DENSE_PAIRS * RAVAC__DENSE_PAIRS);
    for (uint32_t n = 3; n <= RAVAC__DENSE_PAIRS; ++n) {
        const size_t all = (size_t)n * (n - 1) * (n - 2) / 6, with = (size_t)(n - 1) * (n - 2) / 2;
        CHECK(ravac__dense_plan(n, 1000u, t.data()) == all); /* no cap: the paper's */
        for (uint32_t uses : {1u, 6u, 15u}) {
            size_t kept = ravac__dense_plan(n, uses, t.data());
            std::vector<size_t> in(n, 0);
            CHECK(kept <= all);
            for (size_t k = 0; k < kept; ++k) {
                REQUIRE(t[k].pair[0] < t[k].pair[1]);
                REQUIRE(t[k].pair[1] < t[k].pair[2]);
                REQUIRE(t[k].pair[2] < n);
                if (k) { /* lexicographic, no repeats */
                    const uint32_t *p = t[k - 1].pair, *q = t[k].pair;
                    CHECK((p[0] < q[0] || (p[0] == q[0] && (p[1] < q[1] || (p[1] == q[1] && p[2] < q[2])))));
                }
                for (int l = 0; l < 3; ++l) ++in[t[k].pair[l]];
            }
            for (uint32_t a = 0; a < n; ++a) CHECK(in[a] >= std::min<size_t>(uses, with));
            if (with <= uses) CHECK(kept == all); /* nothing left out up to the cap */
        }
    }
    CHECK(ravac__dense_plan(7, 15u, t.data()) == 35); /* 7 pairs: all */
    CHECK(ravac__dense_plan(10, 15u, t.data()) == 64); /* of 120 */
    CHECK(ravac__dense_plan(12, 15u, t.data()) == 90); /* of 220 */
    CHECK(ravac__dense_plan(RAVAC__DENSE_PAIRS, RAVAC__DENSE_USES, t.data()) <
          (size_t)RAVAC__DENSE_PAIRS * (RAVAC__DENSE_PAIRS - 1) * (RAVAC__DENSE_PAIRS - 2) / 6);
}
