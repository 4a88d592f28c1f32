/* ravac.h - v0.1.0 - partial 3-D shape correspondence from shape extremities
   (RAVAC: rank-and-vote-and-combine; Sahillioglu & Yemez, "Partial 3-D Correspondence
   from Shape Extremities", Computer Graphics Forum 2014).

   One C99 header, no dependency beyond the C standard library.

   USAGE
     In exactly one C or C++ file:
         #define RAVAC_IMPLEMENTATION
         #include "ravac.h"
     Everywhere else, include "ravac.h" for the declarations only.

   MINIMAL EXAMPLE (examples/minimal.c compiles this, so it cannot rot)
         ravac_mesh_desc mesh = {0};
         mesh.positions = xyz;               // float x,y,z per vertex
         mesh.vertex_count = vertex_count;
         mesh.indices = triangles;           // uint32_t, 3 per triangle
         mesh.triangle_count = triangle_count;
         ravac_shape *shape = NULL;
         ravac_status status = ravac_shape_create(&mesh, NULL, &shape);
         if (status != RAVAC_OK) { puts(ravac_status_string(status)); return 1; }
         uint32_t source = 0;
         float *distances = malloc(ravac_shape_vertex_count(shape) * sizeof(float));
         ravac_shape_geodesics(shape, &source, 1, distances);   // geodesic field from vertex 0
         ravac_shape_destroy(shape);

   CONFIGURATION MACROS (define before the implementation)
     RAVAC_STATIC        make every public function static (private copy per file)
     RAVAC_API           linkage of public functions (default: extern; e.g. visibility or
                         dllexport for a shared library)
     RAVAC_MALLOC(n)     default allocation when no allocator hook is given (malloc)
     RAVAC_FREE(p)       default deallocation (free)
     RAVAC_ASSERT(x)     internal invariants only, never input checks (default: assert)

   CONVENTIONS
     - Every fallible function returns ravac_status; outputs come back through pointers and
       are NULL (or untouched) on failure. Nothing prints, exits or aborts on bad input.
     - Option structs work zero-initialised: a zero field is the documented default
       (RAVAC_DEFAULT_* macros; ravac_shape_options_default() returns them resolved).
     - Every allocation goes through the allocator hook; objects remember their allocator.
     - Handles are immutable after creation: any number of threads may read one handle.
     - Indices are uint32_t and always refer to the caller's vertices, also where the library
       welded coincident positions internally.

   GEODESICS
     Distances are shortest paths in a graph over the welded mesh: every edge plus a chord
     from each vertex to every vertex of its 2-ring, weighted by Euclidean length. The plain
     edge graph overestimates true geodesics by 5-10% on irregular triangulations (it can
     only move along ~6 directions per vertex); the 2-ring chords give ~18 directions and a
     mean error of about 1% (measured by tests/test_geodesic.cpp against exact distances on
     a plane, a cylinder and a sphere). A path of chords is never shorter than the straight
     line between its ends, and never longer than the plain edge-graph distance, since every
     edge is kept. RAVAC_GEODESIC_EDGES selects the plain edge graph.

   LIMITS
     RAVAC_MAX_VERTICES and RAVAC_MAX_TRIANGLES; larger meshes are refused with
     RAVAC_ERROR_INVALID_ARGUMENT before anything large is allocated.
*/
#ifndef RAVAC_H
#define RAVAC_H

#include <stddef.h>
#include <stdint.h>

#define RAVAC_VERSION_MAJOR 0
#define RAVAC_VERSION_MINOR 1
#define RAVAC_VERSION_PATCH 0
/* MAJOR*10000 + MINOR*100 + PATCH, the same number ravac_version() returns at run time. */
#define RAVAC_VERSION (RAVAC_VERSION_MAJOR * 10000 + RAVAC_VERSION_MINOR * 100 + RAVAC_VERSION_PATCH)

#ifndef RAVAC_API
#ifdef RAVAC_STATIC
#if defined(__GNUC__) || defined(__clang__)
#define RAVAC_API static __attribute__((unused))
#else
#define RAVAC_API static
#endif
#else
#define RAVAC_API extern
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* >>api ================================================================================ */

/* Marks "no counterpart" in every index output. */
#define RAVAC_NO_MATCH 0xFFFFFFFFu

/* The largest meshes ravac accepts: 2^24 vertices, 2^25 triangles. */
#define RAVAC_MAX_VERTICES  16777216u
#define RAVAC_MAX_TRIANGLES 33554432u

/* The version of the compiled implementation, as RAVAC_VERSION: an FFI caller can check it
   against the header it read. */
RAVAC_API uint32_t ravac_version(void);

/* Status of every fallible call. Values are fixed and never renumbered; more may be added,
   so callers treat any unknown non-zero value as failure. */
typedef enum ravac_status {
    RAVAC_OK = 0,
    RAVAC_ERROR_INVALID_ARGUMENT = 1,   /* NULL where a pointer is required, bad stride/count */
    RAVAC_ERROR_INVALID_MESH = 2,       /* index out of range, non-finite position, no triangle */
    RAVAC_ERROR_OUT_OF_MEMORY = 3,      /* the allocator returned NULL; nothing leaked */
    RAVAC_ERROR_CANCELLED = 4,          /* the progress callback asked to stop */
    RAVAC_ERROR_TOO_FEW_EXTREMITIES = 5 /* a shape has fewer than 3: nothing to vote with */
} ravac_status;

/* A static English sentence for a status ("unknown status" for values not listed). */
RAVAC_API const char *ravac_status_string(ravac_status status);

/* Memory hook. All zero: RAVAC_MALLOC / RAVAC_FREE. If allocate is set, deallocate must be
   too. allocate returns NULL on failure; the library then returns
   RAVAC_ERROR_OUT_OF_MEMORY with everything it allocated freed. Called from the thread that
   called the library function, never from inside parallel_for bodies. */
typedef struct ravac_allocator {
    void *(*allocate)(size_t size, void *user);
    void (*deallocate)(void *pointer, void *user);
    void *user;
} ravac_allocator;

/* Progress: fraction in [0,1] within the named stage (a static string); return non-zero to
   cancel, and the call returns RAVAC_ERROR_CANCELLED. Called a few dozen times per call at
   most, always from the calling thread. */
typedef int (*ravac_progress_fn)(float fraction, const char *stage, void *user);

/* Run body(i, context) for every i in [0, count), possibly concurrently, and return when all
   are done. Lets an engine's job system run the heavy loops. NULL: a plain loop. Results do
   not depend on it, bit for bit. */
typedef void (*ravac_parallel_for_fn)(size_t count, void (*body)(size_t index, void *context),
                                      void *context, void *user);

/* The hooks carried by every options struct that does work. */
typedef struct ravac_hooks {
    ravac_allocator allocator;
    ravac_progress_fn progress;
    ravac_parallel_for_fn parallel_for;
    void *user; /* passed to progress and parallel_for */
} ravac_hooks;

/* A triangle mesh in the caller's buffers; nothing is kept after ravac_shape_create. */
typedef struct ravac_mesh_desc {
    const float *positions;   /* xyz of vertex i at (const char *)positions + i * stride */
    size_t vertex_count;
    size_t position_stride;   /* bytes between vertices; 0 = 3 * sizeof(float); >= 12 */
    const uint32_t *indices;  /* 3 per triangle, each < vertex_count */
    size_t triangle_count;
} ravac_mesh_desc;

/* The graph geodesics are measured on (ravac_shape_options.geodesic_graph). */
typedef enum ravac_geodesic_graph {
    RAVAC_GEODESIC_CHORDS = 0, /* edges plus 2-ring chords (default; ~1% error) */
    RAVAC_GEODESIC_EDGES = 1   /* the plain edge graph (5-10% overestimate) */
} ravac_geodesic_graph;

#define RAVAC_DEFAULT_SAMPLING_SCALE 15.0f
#define RAVAC_DEFAULT_SMOOTHING_ITERATIONS 3
#define RAVAC_DEFAULT_BASE_VERTEX_COUNT 128
#define RAVAC_DEFAULT_EXTREMUM_RADIUS 0.04f

/* Which local minima of mu (points near a centre) become extremities. */
typedef enum ravac_minima {
    RAVAC_MINIMA_DEFAULT = 0, /* RAVAC_DEFAULT_MINIMA */
    RAVAC_MINIMA_ALL = 1,     /* every minimum that survives the pruning (the paper) */
    RAVAC_MINIMA_CENTRAL = 2, /* only the most central one of each component */
    RAVAC_MINIMA_NONE = 3     /* tips only */
} ravac_minima;
#define RAVAC_DEFAULT_MINIMA RAVAC_MINIMA_CENTRAL

/* Options of ravac_shape_create; zero-initialise, then set what you need. */
typedef struct ravac_shape_options {
    float sampling_scale;      /* h of section 3: extremity candidates closer than g_max / h
                                  merge; 0 = RAVAC_DEFAULT_SAMPLING_SCALE; paper: 10..20 */
    int smoothing_iterations;  /* Laplacian passes on a copy before sampling;
                                  0 = RAVAC_DEFAULT_SMOOTHING_ITERATIONS, negative = none */
    int base_vertex_count;     /* base vertices of the integral geodesic mu;
                                  0 = RAVAC_DEFAULT_BASE_VERTEX_COUNT */
    int geodesic_graph;        /* a ravac_geodesic_graph; 0 = RAVAC_GEODESIC_CHORDS */
    float extremum_radius;     /* an extremum beats every vertex within this fraction of
                                  g_max; 0 = RAVAC_DEFAULT_EXTREMUM_RADIUS, negative = the
                                  1-ring only (the paper's literal reading) */
    int minima;                /* a ravac_minima; 0 = RAVAC_DEFAULT_MINIMA */
    ravac_hooks hooks;
} ravac_shape_options;

/* The options with every zero field replaced by its default (hooks left zero). */
RAVAC_API void ravac_shape_options_default(ravac_shape_options *options);

/* One mesh, analysed once, matched many times. Immutable after creation. */
typedef struct ravac_shape ravac_shape;

/* Validates the mesh, welds exactly coincident positions (so UV/normal seams do not cut
   the surface), builds the geodesic graph and samples the extremities. options may be NULL
   (all defaults). On failure *out_shape is NULL and the status says why:
     INVALID_ARGUMENT  mesh, out_shape, positions or indices NULL; stride in 1..11; more than
                       RAVAC_MAX_VERTICES / RAVAC_MAX_TRIANGLES; an option out of range;
                       allocate without deallocate
     INVALID_MESH      an index >= vertex_count; a NaN or infinite coordinate; no triangle
                       with three distinct positions and non-zero area
     OUT_OF_MEMORY, CANCELLED
   Accepted and handled: degenerate and duplicate triangles (ignored for area, kept as
   edges), isolated vertices (unreachable: distance INFINITY), non-manifold edges, several
   connected components. */
RAVAC_API ravac_status ravac_shape_create(const ravac_mesh_desc *mesh,
                                          const ravac_shape_options *options,
                                          ravac_shape **out_shape);

/* Frees the shape through the allocator it was made with. NULL is a no-op. */
RAVAC_API void ravac_shape_destroy(ravac_shape *shape);

/* The caller's vertex count (before welding); 0 for NULL. */
RAVAC_API size_t ravac_shape_vertex_count(const ravac_shape *shape);

/* The largest geodesic distance g_max on the shape (double-sweep estimate on the connected
   component of largest area); 0 for NULL. */
RAVAC_API float ravac_shape_diameter(const ravac_shape *shape);

/* Total surface area of the non-degenerate triangles; 0 for NULL. */
RAVAC_API float ravac_shape_area(const ravac_shape *shape);

/* A shape extremity (section 3). */
typedef struct ravac_extremity {
    uint32_t vertex;          /* caller's vertex index */
    float integral_geodesic;  /* mu, normalised to [0,1] over the shape */
    int is_maximum;           /* 1 on a tip, 0 near a centre */
} ravac_extremity;

/* The extremities in a deterministic order; count 0 / NULL for a NULL shape. */
RAVAC_API size_t ravac_shape_extremity_count(const ravac_shape *shape);
RAVAC_API const ravac_extremity *ravac_shape_extremities(const ravac_shape *shape);

/* Geodesic distance field from the nearest of sources[0..source_count) to every vertex;
   distances has ravac_shape_vertex_count() floats; unreachable vertices get INFINITY.
   INVALID_ARGUMENT for NULL pointers, source_count 0 or a source >= the vertex count.
   Allocates one workspace per call (through the shape's allocator). Thread-safe. */
RAVAC_API ravac_status ravac_shape_geodesics(const ravac_shape *shape, const uint32_t *sources,
                                             size_t source_count, float *distances);

/* As ravac_shape_geodesics, but stops at radius: vertices farther than radius (or
   unreachable) get INFINITY; the work is proportional to the ball, plus one pass over
   distances to fill it. radius must be >= 0 (INFINITY allowed). */
RAVAC_API ravac_status ravac_shape_geodesics_bounded(const ravac_shape *shape,
                                                     const uint32_t *sources,
                                                     size_t source_count, float radius,
                                                     float *distances);

/* Minimum-cost assignment, the engine of the dense matching and combining stages, public
   because it is useful on its own. cost is rows x cols, row-major; an entry that is
   INFINITY or NaN is forbidden (never chosen). forced holds forced_count (row, col) pairs,
   2 * forced_count values, that must be chosen: distinct rows, distinct columns, allowed
   entries. Returns the largest matching of allowed entries, and among those the one of
   least total cost: row_to_col[i] is row i's column or RAVAC_NO_MATCH; *total_cost (may be
   NULL) the sum of the chosen entries. Shortest augmenting paths (Jonker-Volgenant style),
   O(min(rows,cols)^2 * max(rows,cols)). allocator may be NULL (RAVAC_MALLOC/RAVAC_FREE).
   INVALID_ARGUMENT for NULL pointers or a bad forced list. */
RAVAC_API ravac_status ravac_assign(const float *cost, size_t rows, size_t cols,
                                    const uint32_t *forced, size_t forced_count,
                                    const ravac_allocator *allocator, uint32_t *row_to_col,
                                    double *total_cost);

/* A pair of corresponding vertices: source on the source shape, target on the target. */
typedef struct ravac_pair {
    uint32_t source;     /* vertex index on the source shape */
    uint32_t target;     /* vertex index on the target shape */
    float confidence;    /* in [0,1]; higher is surer */
} ravac_pair;

/* The paper's D_grd (eq. 6): the mean over pairs of the geodesic distance on the target
   between pair.target and the ground-truth image truth[pair.source], divided by the
   target's largest geodesic (ravac_shape_diameter). truth must have an entry for every
   pair's source (RAVAC_NO_MATCH: no counterpart, the pair is skipped). A truth image in
   another component than pair.target counts as an error of 1. *evaluated (may be NULL)
   says how many pairs were used; with none, *mean_error is 0. INVALID_ARGUMENT for NULL
   pointers or a target or truth index >= the target's vertex count. Each pair costs a
   Dijkstra that stops at the answer, so it is fast when errors are small. */
RAVAC_API ravac_status ravac_geodesic_error(const ravac_shape *target, const ravac_pair *pairs,
                                            size_t pair_count, const uint32_t *truth,
                                            double *mean_error, size_t *evaluated);

/* As ravac_geodesic_error, and errors[i] (pair_count floats) gets pair i's normalised
   error, NAN where the pair was skipped. */
RAVAC_API ravac_status ravac_geodesic_errors(const ravac_shape *target, const ravac_pair *pairs,
                                             size_t pair_count, const uint32_t *truth,
                                             float *errors, double *mean_error,
                                             size_t *evaluated);

#ifdef __cplusplus
}
#endif

#endif /* RAVAC_H */

/* ====================================================================================== */
/*                                    IMPLEMENTATION                                      */
/* ====================================================================================== */

#if defined(RAVAC_IMPLEMENTATION) && !defined(RAVAC_IMPLEMENTATION_INCLUDED)
#define RAVAC_IMPLEMENTATION_INCLUDED

#include <math.h>
#include <string.h>

#ifndef RAVAC_MALLOC
#include <stdlib.h>
#define RAVAC_MALLOC(size) malloc(size)
#define RAVAC_FREE(pointer) free(pointer)
#endif

#ifndef RAVAC_ASSERT
#include <assert.h>
#define RAVAC_ASSERT(x) assert(x)
#endif

#ifndef INFINITY
#define INFINITY (1e30f * 1e30f)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* >>core =============================================================================== */

RAVAC_API uint32_t ravac_version(void) { return (uint32_t)RAVAC_VERSION; }

RAVAC_API const char *ravac_status_string(ravac_status status)
{
    switch (status) {
    case RAVAC_OK: return "success";
    case RAVAC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RAVAC_ERROR_INVALID_MESH: return "invalid mesh";
    case RAVAC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RAVAC_ERROR_CANCELLED: return "cancelled";
    case RAVAC_ERROR_TOO_FEW_EXTREMITIES: return "too few extremities (fewer than 3)";
    }
    return "unknown status";
}

/* a * b into *out; 0 on overflow. */
static int ravac__mul(size_t a, size_t b, size_t *out)
{
    if (a != 0 && b > (size_t)-1 / a) return 0;
    *out = a * b;
    return 1;
}

/* Every block of a pool carries this header, so that releasing the pool frees everything:
   error paths need no bookkeeping of their own. 16 bytes keeps payloads 16-aligned. */
typedef union ravac__block {
    struct {
        union ravac__block *prev, *next;
    } links;
    long double align_ld;
    double align_d;
    void *align_p;
} ravac__block;

typedef struct ravac__pool {
    ravac_allocator allocator;
    ravac__block *first;
} ravac__pool;

static void *ravac__raw_alloc(const ravac_allocator *a, size_t size)
{
    if (a->allocate) return a->allocate(size, a->user);
    return RAVAC_MALLOC(size);
}

static void ravac__raw_free(const ravac_allocator *a, void *p)
{
    if (!p) return;
    if (a->allocate) a->deallocate(p, a->user);
    else RAVAC_FREE(p);
}

static void ravac__pool_init(ravac__pool *pool, const ravac_allocator *allocator)
{
    pool->allocator = *allocator;
    pool->first = NULL;
}

/* count * size bytes (16-aligned, uninitialised), or NULL on overflow or failure. */
static void *ravac__alloc(ravac__pool *pool, size_t count, size_t size)
{
    size_t bytes;
    ravac__block *b;
    if (!ravac__mul(count, size, &bytes) || bytes > (size_t)-1 - sizeof(ravac__block)) return NULL;
    b = (ravac__block *)ravac__raw_alloc(&pool->allocator, bytes + sizeof(ravac__block));
    if (!b) return NULL;
    b->links.prev = NULL;
    b->links.next = pool->first;
    if (pool->first) pool->first->links.prev = b;
    pool->first = b;
    return (void *)(b + 1);
}

static void ravac__free(ravac__pool *pool, void *p)
{
    ravac__block *b;
    if (!p) return;
    b = (ravac__block *)p - 1;
    if (b->links.prev) b->links.prev->links.next = b->links.next;
    else pool->first = b->links.next;
    if (b->links.next) b->links.next->links.prev = b->links.prev;
    ravac__raw_free(&pool->allocator, b);
}

static void ravac__pool_release(ravac__pool *pool)
{
    ravac__block *b = pool->first;
    while (b) {
        ravac__block *next = b->links.next;
        ravac__raw_free(&pool->allocator, b);
        b = next;
    }
    pool->first = NULL;
}

#define RAVAC__ALLOC(pool, type, count) ((type *)ravac__alloc((pool), (count), sizeof(type)))

static int ravac__valid_allocator(const ravac_allocator *a)
{
    return a->allocate == NULL || a->deallocate != NULL;
}

/* Non-zero when the caller asked to cancel. */
static int ravac__progress(const ravac_hooks *hooks, float fraction, const char *stage)
{
    if (!hooks->progress) return 0;
    return hooks->progress(fraction, stage, hooks->user) != 0;
}

/* body(i) for i in [0, count) through the hook, or a plain loop. */
static void ravac__parallel_for(const ravac_hooks *hooks, size_t count,
                                void (*body)(size_t, void *), void *context)
{
    size_t i;
    if (hooks->parallel_for) {
        hooks->parallel_for(count, body, context, hooks->user);
        return;
    }
    for (i = 0; i < count; ++i) body(i, context);
}

static int ravac__finite(float x)
{
    uint32_t bits;
    memcpy(&bits, &x, sizeof bits);
    return (bits & 0x7f800000u) != 0x7f800000u;
}

/* >>mesh =============================================================================== */

/* Neighbours of welded vertex u: targets[offsets[u] .. edge_end[u]) are its mesh edges,
   targets[edge_end[u] .. offsets[u+1]) its 2-ring chords; weights are Euclidean lengths. */
typedef struct ravac__graph {
    uint32_t vertex_count;
    uint32_t *offsets;  /* vertex_count + 1 */
    uint32_t *edge_end; /* vertex_count */
    uint32_t *targets;
    float *weights;
} ravac__graph;

typedef struct ravac__mesh {
    uint32_t input_count;   /* the caller's vertex count */
    uint32_t vertex_count;  /* welded vertices */
    uint32_t *weld;         /* input_count: caller vertex -> welded vertex */
    uint32_t *representative; /* vertex_count: lowest caller vertex of each welded one */
    float *positions;       /* vertex_count * 3 */
    uint32_t triangle_count;/* triangles with three distinct welded vertices */
    uint32_t *triangles;    /* triangle_count * 3, welded */
    float *vertex_areas;    /* vertex_count: a third of the incident triangle areas */
    double area;
    uint32_t *component;    /* vertex_count: component label, 0.. in order of lowest vertex */
    uint32_t component_count;
    uint32_t largest_component; /* by area */
    uint32_t *seed;         /* component_count: a start vertex independent of numbering */
    ravac__graph graph;
} ravac__mesh;

static float ravac__distance3(const float *a, const float *b)
{
    double dx = (double)a[0] - b[0], dy = (double)a[1] - b[1], dz = (double)a[2] - b[2];
    return (float)sqrt(dx * dx + dy * dy + dz * dz);
}

static double ravac__triangle_area(const float *a, const float *b, const float *c)
{
    double u[3], v[3], n[3];
    int k;
    for (k = 0; k < 3; ++k) {
        u[k] = (double)b[k] - a[k];
        v[k] = (double)c[k] - a[k];
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* Checks the description and options-independent limits; fills the resolved stride. */
static ravac_status ravac__check_desc(const ravac_mesh_desc *mesh, size_t *stride)
{
    size_t bytes;
    if (!mesh) return RAVAC_ERROR_INVALID_ARGUMENT;
    *stride = mesh->position_stride ? mesh->position_stride : 3 * sizeof(float);
    if (*stride < 3 * sizeof(float)) return RAVAC_ERROR_INVALID_ARGUMENT;
    if (mesh->vertex_count > RAVAC_MAX_VERTICES || mesh->triangle_count > RAVAC_MAX_TRIANGLES)
        return RAVAC_ERROR_INVALID_ARGUMENT;
    if ((mesh->vertex_count && !mesh->positions) || (mesh->triangle_count && !mesh->indices))
        return RAVAC_ERROR_INVALID_ARGUMENT;
    if (!ravac__mul(mesh->vertex_count, *stride, &bytes)) return RAVAC_ERROR_INVALID_ARGUMENT;
    if (!ravac__mul(mesh->triangle_count, 3 * sizeof(uint32_t), &bytes))
        return RAVAC_ERROR_INVALID_ARGUMENT;
    if (mesh->vertex_count == 0 || mesh->triangle_count == 0) return RAVAC_ERROR_INVALID_MESH;
    return RAVAC_OK;
}

typedef struct ravac__weld_key {
    uint32_t bits[3];
    uint32_t vertex;
} ravac__weld_key;

static int ravac__weld_compare(const void *pa, const void *pb)
{
    const ravac__weld_key *a = (const ravac__weld_key *)pa, *b = (const ravac__weld_key *)pb;
    int k;
    for (k = 0; k < 3; ++k)
        if (a->bits[k] != b->bits[k]) return a->bits[k] < b->bits[k] ? -1 : 1;
    return a->vertex < b->vertex ? -1 : (a->vertex > b->vertex);
}

/* Reads positions (rejecting non-finite ones) and welds exactly equal positions
   (+0 and -0 are equal). Welded vertices are numbered in the order of their lowest caller
   vertex, so the result does not depend on the sort. */
static ravac_status ravac__weld(ravac__mesh *m, const ravac_mesh_desc *desc, size_t stride,
                                ravac__pool *pool, ravac__pool *scratch)
{
    uint32_t n = (uint32_t)desc->vertex_count, i, welded = 0;
    const char *base = (const char *)desc->positions;
    ravac__weld_key *keys = RAVAC__ALLOC(scratch, ravac__weld_key, n);
    m->weld = RAVAC__ALLOC(pool, uint32_t, n);
    if (!keys || !m->weld) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < n; ++i) {
        float p[3];
        int k;
        memcpy(p, base + (size_t)i * stride, sizeof p);
        for (k = 0; k < 3; ++k) {
            if (!ravac__finite(p[k])) return RAVAC_ERROR_INVALID_MESH;
            if (p[k] == 0.0f) p[k] = 0.0f; /* -0 -> +0 */
            memcpy(&keys[i].bits[k], &p[k], sizeof(float));
        }
        keys[i].vertex = i;
    }
    qsort(keys, n, sizeof *keys, ravac__weld_compare);
    /* first pass: weld[v] = lowest caller vertex of v's group */
    for (i = 0; i < n; ++i) {
        uint32_t head = i;
        if (i > 0 && memcmp(keys[i].bits, keys[i - 1].bits, sizeof keys[i].bits) == 0)
            head = m->weld[keys[i - 1].vertex];
        else
            head = keys[i].vertex; /* sorted by vertex within a group: the lowest */
        m->weld[keys[i].vertex] = head;
    }
    for (i = 0; i < n; ++i)
        if (m->weld[i] == i) ++welded;
    m->input_count = n;
    m->vertex_count = welded;
    m->representative = RAVAC__ALLOC(pool, uint32_t, welded);
    m->positions = RAVAC__ALLOC(pool, float, (size_t)welded * 3);
    if (!m->representative || !m->positions) return RAVAC_ERROR_OUT_OF_MEMORY;
    welded = 0;
    for (i = 0; i < n; ++i) {
        if (m->weld[i] == i) {
            m->representative[welded] = i;
            memcpy(m->positions + (size_t)welded * 3, base + (size_t)i * stride, 3 * sizeof(float));
            m->weld[i] = welded++;
        } else {
            m->weld[i] = m->weld[m->weld[i]]; /* the head was renumbered already (head < i) */
        }
    }
    ravac__free(scratch, keys);
    return RAVAC_OK;
}

typedef struct ravac__triangle_key {
    uint32_t v[3]; /* sorted */
    uint32_t index;
} ravac__triangle_key;

static int ravac__triangle_compare(const void *pa, const void *pb)
{
    const ravac__triangle_key *a = (const ravac__triangle_key *)pa;
    const ravac__triangle_key *b = (const ravac__triangle_key *)pb;
    int k;
    for (k = 0; k < 3; ++k)
        if (a->v[k] != b->v[k]) return a->v[k] < b->v[k] ? -1 : 1;
    return a->index < b->index ? -1 : (a->index > b->index);
}

/* Drops triangles on the same three vertices as an earlier one (duplicates, also flipped),
   keeping the order of the rest. */
static ravac_status ravac__dedupe_triangles(ravac__mesh *m, ravac__pool *scratch)
{
    uint32_t n = m->triangle_count, t, kept = 0;
    ravac__triangle_key *keys = RAVAC__ALLOC(scratch, ravac__triangle_key, n);
    unsigned char *drop = RAVAC__ALLOC(scratch, unsigned char, n);
    if (!keys || !drop) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (t = 0; t < n; ++t) {
        uint32_t *v = keys[t].v, x;
        memcpy(v, m->triangles + 3 * (size_t)t, 3 * sizeof(uint32_t));
        if (v[0] > v[1]) { x = v[0]; v[0] = v[1]; v[1] = x; }
        if (v[1] > v[2]) { x = v[1]; v[1] = v[2]; v[2] = x; }
        if (v[0] > v[1]) { x = v[0]; v[0] = v[1]; v[1] = x; }
        keys[t].index = t;
        drop[t] = 0;
    }
    qsort(keys, n, sizeof *keys, ravac__triangle_compare);
    for (t = 1; t < n; ++t)
        if (memcmp(keys[t].v, keys[t - 1].v, sizeof keys[t].v) == 0) drop[keys[t].index] = 1;
    for (t = 0; t < n; ++t)
        if (!drop[t]) {
            memmove(m->triangles + 3 * (size_t)kept, m->triangles + 3 * (size_t)t, 3 * sizeof(uint32_t));
            ++kept;
        }
    m->triangle_count = kept;
    ravac__free(scratch, drop);
    ravac__free(scratch, keys);
    return RAVAC_OK;
}

/* Keeps the triangles with three distinct welded vertices, once each; computes areas. */
static ravac_status ravac__triangles(ravac__mesh *m, const ravac_mesh_desc *desc,
                                     ravac__pool *pool, ravac__pool *scratch)
{
    size_t t, count = 0, nondegenerate = 0;
    uint32_t i;
    ravac_status status;
    for (t = 0; t < desc->triangle_count * 3; ++t)
        if (desc->indices[t] >= desc->vertex_count) return RAVAC_ERROR_INVALID_MESH;
    m->triangles = RAVAC__ALLOC(pool, uint32_t, desc->triangle_count * 3);
    m->vertex_areas = RAVAC__ALLOC(pool, float, m->vertex_count);
    if (!m->triangles || !m->vertex_areas) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < m->vertex_count; ++i) m->vertex_areas[i] = 0.0f;
    m->area = 0.0;
    for (t = 0; t < desc->triangle_count; ++t) {
        uint32_t a = m->weld[desc->indices[3 * t]], b = m->weld[desc->indices[3 * t + 1]],
                 c = m->weld[desc->indices[3 * t + 2]];
        if (a == b || b == c || a == c) continue;
        m->triangles[3 * count] = a;
        m->triangles[3 * count + 1] = b;
        m->triangles[3 * count + 2] = c;
        ++count;
    }
    m->triangle_count = (uint32_t)count;
    status = ravac__dedupe_triangles(m, scratch);
    if (status != RAVAC_OK) return status;
    for (t = 0; t < m->triangle_count; ++t) {
        uint32_t a = m->triangles[3 * t], b = m->triangles[3 * t + 1], c = m->triangles[3 * t + 2];
        double area = ravac__triangle_area(m->positions + 3 * (size_t)a,
                                           m->positions + 3 * (size_t)b,
                                           m->positions + 3 * (size_t)c);
        if (area > 0.0) ++nondegenerate;
        m->area += area;
        m->vertex_areas[a] += (float)(area / 3.0);
        m->vertex_areas[b] += (float)(area / 3.0);
        m->vertex_areas[c] += (float)(area / 3.0);
    }
    if (nondegenerate == 0) return RAVAC_ERROR_INVALID_MESH;
    return RAVAC_OK;
}

static void ravac__sort_u32(uint32_t *a, size_t n)
{
    size_t i, j; /* insertion sort: rows of a mesh graph are short */
    for (i = 1; i < n; ++i) {
        uint32_t x = a[i];
        for (j = i; j > 0 && a[j - 1] > x; --j) a[j] = a[j - 1];
        a[j] = x;
    }
}

/* The edge rows of the graph: sorted, unique neighbours of every welded vertex. */
static ravac_status ravac__edges(ravac__mesh *m, uint32_t **out_offsets, uint32_t **out_targets,
                                 ravac__pool *scratch)
{
    uint32_t n = m->vertex_count, i, t;
    uint32_t *offsets = RAVAC__ALLOC(scratch, uint32_t, (size_t)n + 1);
    uint32_t *fill = RAVAC__ALLOC(scratch, uint32_t, n);
    uint32_t *targets = RAVAC__ALLOC(scratch, uint32_t, (size_t)m->triangle_count * 6);
    uint32_t write = 0;
    if (!offsets || !fill || !targets) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i <= n; ++i) offsets[i] = 0;
    for (t = 0; t < m->triangle_count * 3; ++t) offsets[m->triangles[t] + 1] += 2;
    for (i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
    for (i = 0; i < n; ++i) fill[i] = offsets[i];
    for (t = 0; t < m->triangle_count; ++t) {
        int k;
        for (k = 0; k < 3; ++k) {
            uint32_t a = m->triangles[3 * t + k];
            targets[fill[a]++] = m->triangles[3 * t + (k + 1) % 3];
            targets[fill[a]++] = m->triangles[3 * t + (k + 2) % 3];
        }
    }
    /* sort and deduplicate each row in place, compacting to the front */
    for (i = 0; i < n; ++i) {
        uint32_t begin = offsets[i], end = offsets[i + 1], j, row = write;
        ravac__sort_u32(targets + begin, end - begin);
        for (j = begin; j < end; ++j)
            if (j == begin || targets[j] != targets[j - 1]) targets[write++] = targets[j];
        offsets[i] = row;
    }
    offsets[n] = write;
    ravac__free(scratch, fill);
    *out_offsets = offsets;
    *out_targets = targets;
    return RAVAC_OK;
}

/* Edges plus (unless edges_only) chords to the 2-ring, weighted by Euclidean length. */
static ravac_status ravac__build_graph(ravac__mesh *m, int edges_only, ravac__pool *pool,
                                       ravac__pool *scratch)
{
    ravac__graph *g = &m->graph;
    uint32_t n = m->vertex_count, u, *eoff = NULL, *etar = NULL, *stamp;
    size_t total = 0, write = 0;
    int pass;
    ravac_status status = ravac__edges(m, &eoff, &etar, scratch);
    if (status != RAVAC_OK) return status;
    stamp = RAVAC__ALLOC(scratch, uint32_t, n);
    g->offsets = RAVAC__ALLOC(pool, uint32_t, (size_t)n + 1);
    g->edge_end = RAVAC__ALLOC(pool, uint32_t, n);
    if (!stamp || !g->offsets || !g->edge_end) return RAVAC_ERROR_OUT_OF_MEMORY;
    g->vertex_count = n;
    /* pass 0 counts, pass 1 writes; stamp[w] == u + 1 marks w as already in u's row */
    for (pass = 0; pass < 2; ++pass) {
        for (u = 0; u < n; ++u) stamp[u] = 0;
        write = 0;
        for (u = 0; u < n; ++u) {
            uint32_t j, k;
            if (pass) g->offsets[u] = (uint32_t)write;
            stamp[u] = u + 1;
            for (j = eoff[u]; j < eoff[u + 1]; ++j) {
                stamp[etar[j]] = u + 1;
                if (pass) g->targets[write] = etar[j];
                ++write;
            }
            if (pass) g->edge_end[u] = (uint32_t)write;
            if (edges_only) continue;
            for (j = eoff[u]; j < eoff[u + 1]; ++j) {
                uint32_t v = etar[j];
                for (k = eoff[v]; k < eoff[v + 1]; ++k) {
                    uint32_t w = etar[k];
                    if (stamp[w] == u + 1) continue;
                    stamp[w] = u + 1;
                    if (pass) g->targets[write] = w;
                    ++write;
                }
            }
        }
        if (pass == 0) {
            total = write;
            if (total > 0xFFFFFFF0u) return RAVAC_ERROR_INVALID_ARGUMENT;
            g->targets = RAVAC__ALLOC(pool, uint32_t, total ? total : 1);
            g->weights = RAVAC__ALLOC(pool, float, total ? total : 1);
            if (!g->targets || !g->weights) return RAVAC_ERROR_OUT_OF_MEMORY;
        }
    }
    g->offsets[n] = (uint32_t)write;
    for (u = 0; u < n; ++u) {
        uint32_t j;
        for (j = g->offsets[u]; j < g->offsets[u + 1]; ++j)
            g->weights[j] = ravac__distance3(m->positions + 3 * (size_t)u,
                                             m->positions + 3 * (size_t)g->targets[j]);
    }
    ravac__free(scratch, stamp);
    ravac__free(scratch, etar);
    ravac__free(scratch, eoff);
    return RAVAC_OK;
}

static uint32_t ravac__find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/* Connected components of the edge graph, labelled in order of their lowest vertex. */
static ravac_status ravac__components(ravac__mesh *m, ravac__pool *pool, ravac__pool *scratch)
{
    uint32_t n = m->vertex_count, i, t, *parent = RAVAC__ALLOC(scratch, uint32_t, n);
    double *areas, best = -1.0;
    m->component = RAVAC__ALLOC(pool, uint32_t, n);
    if (!parent || !m->component) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < n; ++i) parent[i] = i;
    for (t = 0; t < m->triangle_count; ++t) {
        int k;
        for (k = 1; k < 3; ++k) {
            uint32_t a = ravac__find(parent, m->triangles[3 * t]);
            uint32_t b = ravac__find(parent, m->triangles[3 * t + k]);
            if (a != b) parent[a > b ? a : b] = a < b ? a : b;
        }
    }
    m->component_count = 0;
    for (i = 0; i < n; ++i) {
        uint32_t r = ravac__find(parent, i);
        m->component[i] = (r == i) ? m->component_count++ : m->component[r];
    }
    areas = RAVAC__ALLOC(scratch, double, m->component_count);
    if (!areas) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < m->component_count; ++i) areas[i] = 0.0;
    for (i = 0; i < n; ++i) areas[m->component[i]] += m->vertex_areas[i];
    m->largest_component = 0;
    for (i = 0; i < m->component_count; ++i)
        if (areas[i] > best) {
            best = areas[i];
            m->largest_component = i;
        }
    ravac__free(scratch, areas);
    ravac__free(scratch, parent);
    return RAVAC_OK;
}

/* The vertex of each component farthest (Euclidean) from the component's area-weighted
   centroid, lowest index on ties: a start that depends on the geometry only, not on the
   vertex numbering, a rigid motion or the scale. */
static ravac_status ravac__component_seeds(ravac__mesh *m, ravac__pool *pool,
                                           ravac__pool *scratch)
{
    uint32_t v, c, k, *seed = m->seed = RAVAC__ALLOC(pool, uint32_t, m->component_count);
    double *sum = RAVAC__ALLOC(scratch, double, (size_t)m->component_count * 4);
    float *far = RAVAC__ALLOC(scratch, float, m->component_count);
    if (!seed || !sum || !far) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (c = 0; c < m->component_count * 4; ++c) sum[c] = 0.0;
    for (v = 0; v < m->vertex_count; ++v) {
        double a = m->vertex_areas[v];
        c = m->component[v];
        for (k = 0; k < 3; ++k) sum[4 * c + k] += a * m->positions[3 * (size_t)v + k];
        sum[4 * c + 3] += a;
    }
    for (c = 0; c < m->component_count; ++c) {
        far[c] = -1.0f;
        seed[c] = RAVAC_NO_MATCH;
    }
    for (v = 0; v < m->vertex_count; ++v) {
        float centre[3], d;
        c = m->component[v];
        for (k = 0; k < 3; ++k)
            centre[k] = (float)(sum[4 * c + 3] > 0.0 ? sum[4 * c + k] / sum[4 * c + 3] : 0.0);
        d = ravac__distance3(centre, m->positions + 3 * (size_t)v);
        if (d > far[c]) {
            far[c] = d;
            seed[c] = v;
        }
    }
    ravac__free(scratch, far);
    ravac__free(scratch, sum);
    return RAVAC_OK;
}

/* >>geodesic =========================================================================== */

#define RAVAC__UNSEEN 0xFFFFFFFFu
#define RAVAC__POPPED 0xFFFFFFFEu

typedef struct ravac__heap_item {
    float key;
    uint32_t vertex;
} ravac__heap_item;

/* Dijkstra workspace: allocated once, reused for any number of runs. After a run, the
   vertices it reached are listed in touched[0..touched_count). */
typedef struct ravac__dijkstra {
    ravac__heap_item *heap; /* 4-ary min-heap */
    uint32_t size;
    uint32_t *slot;         /* per vertex: heap index, RAVAC__UNSEEN or RAVAC__POPPED */
    uint32_t *touched;
    uint32_t touched_count;
} ravac__dijkstra;

static ravac_status ravac__dijkstra_init(ravac__dijkstra *w, uint32_t n, ravac__pool *pool)
{
    uint32_t i;
    w->heap = RAVAC__ALLOC(pool, ravac__heap_item, n);
    w->slot = RAVAC__ALLOC(pool, uint32_t, n);
    w->touched = RAVAC__ALLOC(pool, uint32_t, n);
    if (!w->heap || !w->slot || !w->touched) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < n; ++i) w->slot[i] = RAVAC__UNSEEN;
    w->size = 0;
    w->touched_count = 0;
    return RAVAC_OK;
}

static void ravac__heap_up(ravac__dijkstra *w, uint32_t i, ravac__heap_item item)
{
    while (i > 0) {
        uint32_t parent = (i - 1) >> 2;
        if (w->heap[parent].key <= item.key) break;
        w->heap[i] = w->heap[parent];
        w->slot[w->heap[i].vertex] = i;
        i = parent;
    }
    w->heap[i] = item;
    w->slot[item.vertex] = i;
}

static ravac__heap_item ravac__heap_pop(ravac__dijkstra *w)
{
    ravac__heap_item top = w->heap[0], last = w->heap[--w->size];
    uint32_t i = 0, n = w->size;
    w->slot[top.vertex] = RAVAC__POPPED;
    if (n == 0) return top;
    for (;;) {
        uint32_t c = 4 * i + 1, best, k, end;
        if (c >= n) break;
        best = c;
        end = c + 4 < n ? c + 4 : n;
        for (k = c + 1; k < end; ++k)
            if (w->heap[k].key < w->heap[best].key) best = k;
        if (w->heap[best].key >= last.key) break;
        w->heap[i] = w->heap[best];
        w->slot[w->heap[i].vertex] = i;
        i = best;
    }
    w->heap[i] = last;
    w->slot[last.vertex] = i;
    return top;
}

/* Lowers v's tentative distance to d (which must be below dist[v]). */
static void ravac__relax(ravac__dijkstra *w, float *dist, uint32_t v, float d)
{
    ravac__heap_item item;
    uint32_t s = w->slot[v];
    item.key = d;
    item.vertex = v;
    if (s == RAVAC__UNSEEN) {
        w->touched[w->touched_count++] = v;
        s = w->size++;
    }
    dist[v] = d;
    ravac__heap_up(w, s, item);
}

/* Multi-source Dijkstra into dist (which must hold INFINITY at every vertex the run may
   reach, e.g. after ravac__dijkstra_clear). Vertices farther than radius stay INFINITY and
   are never queued. Edges only, or edges and chords. The run ends early once vertex stop
   (RAVAC_NO_MATCH: none) is settled; dist[stop] is then exact, the rest tentative. */
static void ravac__dijkstra_run(const ravac__graph *g, ravac__dijkstra *w, float *dist,
                                const uint32_t *sources, size_t source_count, float radius,
                                int edges_only, uint32_t stop)
{
    size_t i;
    const uint32_t *offsets = g->offsets, *ends = edges_only ? g->edge_end : g->offsets + 1;
    for (i = 0; i < source_count; ++i)
        if (dist[sources[i]] > 0.0f) ravac__relax(w, dist, sources[i], 0.0f);
    while (w->size) {
        ravac__heap_item top = ravac__heap_pop(w);
        uint32_t j, end = ends[top.vertex];
        if (top.vertex == stop) break;
        for (j = offsets[top.vertex]; j < end; ++j) {
            uint32_t v = g->targets[j];
            float d = top.key + g->weights[j];
            if (d < dist[v] && d <= radius) ravac__relax(w, dist, v, d);
        }
    }
}

/* Forgets the last run: resets the slots, and dist to INFINITY where the run wrote (pass
   dist NULL when the field is kept by the caller). */
static void ravac__dijkstra_clear(ravac__dijkstra *w, float *dist)
{
    uint32_t i;
    for (i = 0; i < w->touched_count; ++i) {
        w->slot[w->touched[i]] = RAVAC__UNSEEN;
        if (dist) dist[w->touched[i]] = INFINITY;
    }
    w->touched_count = 0;
    w->size = 0; /* an early stop leaves entries queued */
}

static void ravac__fill(float *a, size_t n, float value)
{
    size_t i;
    for (i = 0; i < n; ++i) a[i] = value;
}

/* A full field from sources into dist (vertex_count floats, overwritten). */
static void ravac__geodesic_field(const ravac__graph *g, ravac__dijkstra *w, float *dist,
                                  const uint32_t *sources, size_t source_count, int edges_only)
{
    ravac__fill(dist, g->vertex_count, INFINITY);
    ravac__dijkstra_run(g, w, dist, sources, source_count, INFINITY, edges_only, RAVAC_NO_MATCH);
    ravac__dijkstra_clear(w, NULL);
}

/* The farthest reached vertex of a field (lowest index on ties) and its distance. */
static uint32_t ravac__farthest(const float *dist, uint32_t n, float *out_distance)
{
    uint32_t i, best = 0;
    float far = -1.0f;
    for (i = 0; i < n; ++i)
        if (dist[i] != INFINITY && dist[i] > far) {
            far = dist[i];
            best = i;
        }
    *out_distance = far;
    return best;
}

/* g_max: double sweeps (three) from the seed of the largest component. */
static float ravac__diameter(const ravac__mesh *m, ravac__dijkstra *w, float *dist,
                             int edges_only)
{
    uint32_t v = m->seed[m->largest_component];
    float best = 0.0f, far;
    int sweep;
    for (sweep = 0; sweep < 3; ++sweep) {
        ravac__geodesic_field(&m->graph, w, dist, &v, 1, edges_only);
        v = ravac__farthest(dist, m->vertex_count, &far);
        if (far > best) best = far;
    }
    return best;
}

/* >>matrix ============================================================================= */

/* A dense row-major matrix of floats. */
typedef struct ravac__matrix {
    float *data;
    size_t rows, cols;
} ravac__matrix;

static float *ravac__at(const ravac__matrix *a, size_t row, size_t col)
{
    return a->data + row * a->cols + col;
}

/* >>assign ============================================================================= */

/* Rectangular minimum-cost assignment with forbidden entries (cost INFINITY or NaN: the
   pair is never chosen) and forced pairs (always chosen). Returns the largest matching of
   allowed entries, and among those the one of least total cost.

   Method: shortest augmenting paths with potentials (Jonker-Volgenant style, as Crouse,
   "On implementing 2D rectangular assignment algorithms", IEEE TAES 2016), one row at a time
   on the side with fewer elements. Forbidden entries can leave a row without a partner, so
   each row also gets a private "unmatched" column of cost BIG, larger than any difference
   real pairs can make (the problem is shifted to non-negative costs): a matching with one
   more real pair is then always cheaper. The dummy columns are implicit, so a row scan
   costs cols + 1, not cols + rows. O(rows^2 * cols). */
typedef struct ravac__assign_pair {
    uint32_t row, col;
} ravac__assign_pair;

typedef struct ravac__sap {
    size_t rows, cols;      /* the oriented problem: rows <= cols */
    double *c;              /* rows x cols, shifted to >= 0; INFINITY where forbidden */
    int dummies;            /* some entry is forbidden: rows may stay unmatched */
    double big;
    double *u, *v, *shortest; /* v, shortest: cols + rows (real then dummy columns) */
    size_t *path, *col4row, *row4col, *remaining, *dummy_remaining;
    unsigned char *row_seen, *col_done, *row_free, *col_free;
    size_t small, large;    /* capacity */
} ravac__sap;

#define RAVAC__NONE ((size_t)-1)

/* The closest of the columns list[0..n) (free columns win ties) into lowest and best. */
static void ravac__sap_closest(const ravac__sap *s, const size_t *list, size_t n,
                               double *lowest, size_t *best, size_t *best_list)
{
    size_t k;
    for (k = 0; k < n; ++k) {
        size_t j = list[k];
        double d = s->shortest[j];
        if (d < *lowest || (d == *lowest && d != INFINITY && s->row4col[j] == RAVAC__NONE)) {
            *lowest = d;
            *best = k;
            *best_list = (size_t)(list == s->dummy_remaining);
        }
    }
}

/* Relaxes the real columns still remaining from row i. */
static void ravac__sap_scan(ravac__sap *s, size_t i, size_t nrem, double min_value)
{
    const double *row = s->c + i * s->cols;
    double base = min_value - s->u[i];
    size_t k;
    for (k = 0; k < nrem; ++k) {
        size_t j = s->remaining[k];
        double r = base + row[j] - s->v[j];
        if (r < s->shortest[j]) {
            s->path[j] = i;
            s->shortest[j] = r;
        }
    }
}

/* One shortest augmenting path from free row start; returns 0 if none exists. Row i's
   private dummy column (cols + i, cost BIG) joins the candidates when row i is scanned. */
static int ravac__sap_augment(ravac__sap *s, size_t start, const unsigned char *col_free)
{
    size_t nrem = 0, ndum = 0, k, i = start, sink = RAVAC__NONE, j, ncols = s->cols;
    double min_value = 0.0;
    for (j = 0; j < ncols; ++j)
        if (col_free[j]) {
            s->remaining[nrem++] = j;
            s->shortest[j] = INFINITY;
        }
    while (sink == RAVAC__NONE) {
        double lowest = INFINITY;
        size_t best = RAVAC__NONE, in_dummies = 0;
        s->row_seen[i] = 1;
        ravac__sap_scan(s, i, nrem, min_value);
        if (s->dummies) {
            j = ncols + i;
            s->shortest[j] = min_value + s->big - s->u[i] - s->v[j];
            s->path[j] = i;
            s->dummy_remaining[ndum++] = j;
        }
        ravac__sap_closest(s, s->remaining, nrem, &lowest, &best, &in_dummies);
        ravac__sap_closest(s, s->dummy_remaining, ndum, &lowest, &best, &in_dummies);
        if (best == RAVAC__NONE) return 0;
        if (in_dummies) {
            j = s->dummy_remaining[best];
            s->dummy_remaining[best] = s->dummy_remaining[--ndum];
        } else {
            j = s->remaining[best];
            s->remaining[best] = s->remaining[--nrem];
        }
        min_value = s->shortest[j];
        s->col_done[j] = 1;
        if (s->row4col[j] == RAVAC__NONE) sink = j;
        else i = s->row4col[j];
    }
    /* potentials of the rows and columns of the search tree */
    s->u[start] += min_value;
    for (k = 0; k < s->rows; ++k)
        if (s->row_seen[k]) {
            if (k != start) s->u[k] += min_value - s->shortest[s->col4row[k]];
            s->row_seen[k] = 0;
        }
    for (j = 0; j < ncols + s->rows; ++j)
        if (s->col_done[j]) {
            s->v[j] -= min_value - s->shortest[j];
            s->col_done[j] = 0;
        }
    for (j = sink;;) { /* augment */
        size_t r = s->path[j], previous = s->col4row[r];
        s->row4col[j] = r;
        s->col4row[r] = j;
        if (r == start) break;
        j = previous;
    }
    return 1;
}

/* A feasible start: u[i] = the row minimum (so every reduced cost is >= 0), and a row whose
   minimum column is still free takes it (a tight edge). Often most rows, leaving fewer and
   shorter augmenting paths. */
static void ravac__sap_greedy(ravac__sap *s, const unsigned char *row_free,
                              const unsigned char *col_free)
{
    size_t i, j;
    for (i = 0; i < s->rows; ++i) {
        const double *row = s->c + i * s->cols;
        size_t best = RAVAC__NONE;
        if (!row_free[i]) continue;
        for (j = 0; j < s->cols; ++j)
            if (col_free[j] && row[j] != INFINITY && (best == RAVAC__NONE || row[j] < row[best]))
                best = j;
        if (best == RAVAC__NONE) continue;
        s->u[i] = row[best];
        if (s->row4col[best] == RAVAC__NONE) {
            s->row4col[best] = i;
            s->col4row[i] = best;
        }
    }
}

/* The oriented (rows <= cols), shifted cost matrix; INFINITY for forbidden entries and
   for the columns of forced pairs. BIG exceeds any difference real pairs can make. */
static void ravac__sap_costs(ravac__sap *s, const ravac__matrix *cost, int transposed,
                             const unsigned char *col_free)
{
    size_t i, j;
    double lo = INFINITY, hi = -INFINITY;
    s->dummies = 0;
    for (i = 0; i < s->rows; ++i)
        for (j = 0; j < s->cols; ++j) {
            float c = transposed ? *ravac__at(cost, j, i) : *ravac__at(cost, i, j);
            if (!ravac__finite(c)) s->dummies = 1;
            if (!col_free[j] || !ravac__finite(c)) {
                s->c[i * s->cols + j] = INFINITY;
                continue;
            }
            s->c[i * s->cols + j] = c;
            if (c < lo) lo = c;
            if (c > hi) hi = c;
        }
    if (lo == INFINITY) lo = hi = 0.0;
    for (i = 0; i < s->rows * s->cols; ++i) s->c[i] -= lo;
    s->big = ((double)s->rows + 1.0) * (hi - lo) * 2.0 + 1.0;
}

/* cost: rows x cols; forced: forced_count pairs with distinct rows and columns, each an
   allowed entry. row_to_col (rows entries) gets each row's column or RAVAC_NO_MATCH;
   *total the summed cost of the chosen pairs (may be NULL).
   INVALID_ARGUMENT for a bad forced list. */
/* Arrays for problems of up to `small` x `large` (either orientation), allocated once so
   that many problems can be solved without allocating (inside parallel_for bodies). */
static ravac_status ravac__sap_init(ravac__sap *s, size_t small, size_t large, ravac__pool *pool)
{
    size_t all = small + large, cells;
    memset(s, 0, sizeof *s);
    if (!ravac__mul(small, large, &cells)) return RAVAC_ERROR_OUT_OF_MEMORY;
    s->c = RAVAC__ALLOC(pool, double, cells + 1);
    s->u = RAVAC__ALLOC(pool, double, small + 1);
    s->v = RAVAC__ALLOC(pool, double, all + 1);
    s->shortest = RAVAC__ALLOC(pool, double, all + 1);
    s->path = RAVAC__ALLOC(pool, size_t, all + 1);
    s->row4col = RAVAC__ALLOC(pool, size_t, all + 1);
    s->remaining = RAVAC__ALLOC(pool, size_t, all + 1);
    s->dummy_remaining = RAVAC__ALLOC(pool, size_t, small + 1);
    s->col4row = RAVAC__ALLOC(pool, size_t, small + 1);
    s->row_seen = RAVAC__ALLOC(pool, unsigned char, small + 1);
    s->col_done = RAVAC__ALLOC(pool, unsigned char, all + 1);
    s->row_free = RAVAC__ALLOC(pool, unsigned char, small + 1);
    s->col_free = RAVAC__ALLOC(pool, unsigned char, large + 1);
    if (!s->c || !s->u || !s->v || !s->shortest || !s->path || !s->row4col || !s->remaining ||
        !s->dummy_remaining || !s->col4row || !s->row_seen || !s->col_done || !s->row_free ||
        !s->col_free)
        return RAVAC_ERROR_OUT_OF_MEMORY;
    s->small = small;
    s->large = large;
    return RAVAC_OK;
}

/* Marks the rows and columns of the forced pairs (oriented); 0 for a bad list. */
static int ravac__sap_force(ravac__sap *s, const ravac__matrix *cost, int transposed,
                            const ravac__assign_pair *forced, size_t forced_count)
{
    size_t i;
    memset(s->row_free, 1, s->rows + 1);
    memset(s->col_free, 1, s->cols + 1);
    for (i = 0; i < forced_count; ++i) {
        size_t r = forced[i].row, c = forced[i].col, orow, ocol;
        if (r >= cost->rows || c >= cost->cols || !ravac__finite(*ravac__at(cost, r, c))) return 0;
        orow = transposed ? c : r;
        ocol = transposed ? r : c;
        if (!s->row_free[orow] || !s->col_free[ocol]) return 0;
        s->row_free[orow] = 0;
        s->col_free[ocol] = 0;
    }
    return 1;
}

/* Solves cost (which must fit the workspace) without allocating. row_to_col gets each
   row's column or RAVAC_NO_MATCH; *total (may be NULL) the cost of the chosen pairs.
   INVALID_ARGUMENT for a bad forced list. */
static ravac_status ravac__sap_solve(ravac__sap *s, const ravac__matrix *cost,
                                     const ravac__assign_pair *forced, size_t forced_count,
                                     uint32_t *row_to_col, double *total)
{
    size_t i, j, nr = cost->rows, nc = cost->cols, all;
    int transposed = nr > nc;
    double sum = 0.0;
    for (i = 0; i < nr; ++i) row_to_col[i] = RAVAC_NO_MATCH;
    s->rows = transposed ? nc : nr;
    s->cols = transposed ? nr : nc;
    RAVAC_ASSERT(s->rows <= s->small && s->cols <= s->large);
    all = s->cols + s->rows;
    memset(s->row_seen, 0, s->rows + 1);
    memset(s->col_done, 0, all + 1);
    if (!ravac__sap_force(s, cost, transposed, forced, forced_count))
        return RAVAC_ERROR_INVALID_ARGUMENT;
    ravac__sap_costs(s, cost, transposed, s->col_free);
    for (i = 0; i < s->rows; ++i) {
        s->u[i] = 0.0;
        s->col4row[i] = RAVAC__NONE;
    }
    for (j = 0; j < all; ++j) {
        s->v[j] = 0.0;
        s->row4col[j] = RAVAC__NONE;
    }
    ravac__sap_greedy(s, s->row_free, s->col_free);
    for (i = 0; i < s->rows; ++i)
        if (s->row_free[i] && s->col4row[i] == RAVAC__NONE) ravac__sap_augment(s, i, s->col_free);
    for (i = 0; i < forced_count; ++i) {
        row_to_col[forced[i].row] = forced[i].col;
        sum += *ravac__at(cost, forced[i].row, forced[i].col);
    }
    for (i = 0; i < s->rows; ++i) {
        size_t c = s->col4row[i], r = transposed ? c : i, k = transposed ? i : c;
        if (!s->row_free[i] || c == RAVAC__NONE || c >= s->cols) continue;
        row_to_col[r] = (uint32_t)k;
        sum += *ravac__at(cost, r, k);
    }
    if (total) *total = sum;
    return RAVAC_OK;
}

/* One problem with its own workspace. */
static ravac_status ravac__assign(const ravac__matrix *cost, const ravac__assign_pair *forced,
                                  size_t forced_count, uint32_t *row_to_col, double *total,
                                  ravac__pool *pool)
{
    ravac__pool scratch;
    ravac__sap s;
    size_t small = cost->rows < cost->cols ? cost->rows : cost->cols;
    size_t large = cost->rows < cost->cols ? cost->cols : cost->rows;
    ravac_status status;
    ravac__pool_init(&scratch, &pool->allocator);
    status = ravac__sap_init(&s, small, large, &scratch);
    if (status == RAVAC_OK) status = ravac__sap_solve(&s, cost, forced, forced_count, row_to_col, total);
    ravac__pool_release(&scratch);
    return status;
}

RAVAC_API ravac_status ravac_assign(const float *cost, size_t rows, size_t cols,
                                    const uint32_t *forced, size_t forced_count,
                                    const ravac_allocator *allocator, uint32_t *row_to_col,
                                    double *total_cost)
{
    ravac__pool pool;
    ravac__matrix m;
    ravac__assign_pair *pairs = NULL;
    ravac_allocator none;
    size_t i, n;
    ravac_status status;
    memset(&none, 0, sizeof none);
    if (!allocator) allocator = &none;
    if ((!cost && rows && cols) || (!row_to_col && rows) || (!forced && forced_count) ||
        !ravac__valid_allocator(allocator) || !ravac__mul(rows, cols, &n))
        return RAVAC_ERROR_INVALID_ARGUMENT;
    ravac__pool_init(&pool, allocator);
    m.data = (float *)cost; /* read only */
    m.rows = rows;
    m.cols = cols;
    if (forced_count) {
        pairs = RAVAC__ALLOC(&pool, ravac__assign_pair, forced_count);
        if (!pairs) return RAVAC_ERROR_OUT_OF_MEMORY;
        for (i = 0; i < forced_count; ++i) {
            pairs[i].row = forced[2 * i];
            pairs[i].col = forced[2 * i + 1];
        }
    }
    status = ravac__assign(&m, pairs, forced_count, row_to_col, total_cost, &pool);
    ravac__pool_release(&pool);
    return status;
}

/* >>sample ============================================================================= */

/* Section 3 of the paper: extremities are local extrema of the integral geodesic
   mu(v) = sum over base vertices b of g(v, b) * area(b) [Hilaga et al. 2001], computed on a
   smoothed copy, clustered within g_max / h and pruned against the mean of mu.

   Choices where the paper is silent (measured with build/ravac-bench, see README):
   - smoothing: uniform Laplacian, step 1/2, on a copy used only for mu;
   - base vertices: farthest-point sampling on the smoothed graph; area(b) is the area of
     b's Voronoi cell (the vertices nearer to b than to any other base vertex);
   - an extremum must beat every vertex within extremum_radius * g_max (a geodesic ball),
     not only its 1-ring, which keeps shallow bumps out;
   - components: every component with at least a tenth of the largest one's area is
     sampled, with mu normalised to [0,1] per component; smaller pieces get no extremity;
   - "arbitrary" choices are deterministic: ties go to the lowest vertex. */

typedef struct ravac__sampler {
    const ravac__mesh *mesh;
    const ravac__graph *graph;    /* original geometry */
    ravac__graph smooth;          /* same topology, smoothed weights */
    int edges_only;
    float diameter;
    const ravac_shape_options *options;
    unsigned char *sampled;       /* per vertex: its component is sampled */
    uint32_t *bases;
    uint32_t base_count;
    double *base_area;
    double *mu;                   /* per vertex, normalised per component */
    ravac__dijkstra *work;        /* one per task */
    float **fields;               /* one per task */
    double **partial;             /* RAVAC__MU_TASKS partial sums */
    uint32_t round_begin, round_end;
} ravac__sampler;

#define RAVAC__MU_TASKS 8u

/* Uniform Laplacian smoothing of a copy: p += (mean of edge neighbours - p) / 2. */
static ravac_status ravac__smooth(const ravac__mesh *m, int iterations, float *out,
                                  ravac__pool *scratch)
{
    const ravac__graph *g = &m->graph;
    uint32_t n = m->vertex_count, v;
    float *tmp = RAVAC__ALLOC(scratch, float, (size_t)n * 3), *src = out, *dst = tmp;
    int it;
    if (!tmp) return RAVAC_ERROR_OUT_OF_MEMORY;
    memcpy(out, m->positions, (size_t)n * 3 * sizeof(float));
    for (it = 0; it < iterations; ++it) {
        for (v = 0; v < n; ++v) {
            double s[3] = {0.0, 0.0, 0.0};
            uint32_t j, begin = g->offsets[v], end = g->edge_end[v];
            int k;
            for (j = begin; j < end; ++j)
                for (k = 0; k < 3; ++k) s[k] += src[3 * (size_t)g->targets[j] + k];
            for (k = 0; k < 3; ++k) {
                float p = src[3 * (size_t)v + k];
                dst[3 * (size_t)v + k] =
                    end > begin ? (float)(0.5 * p + 0.5 * s[k] / (end - begin)) : p;
            }
        }
        src = dst;
        dst = (dst == tmp) ? out : tmp;
    }
    if (src != out) memcpy(out, src, (size_t)n * 3 * sizeof(float));
    ravac__free(scratch, tmp);
    return RAVAC_OK;
}

/* The graph of m with weights measured on other positions (topology shared). */
static ravac_status ravac__reweighted_graph(const ravac__graph *g, const float *positions,
                                            ravac__graph *out, ravac__pool *scratch)
{
    uint32_t u, j;
    *out = *g;
    out->weights = RAVAC__ALLOC(scratch, float, g->offsets[g->vertex_count] + 1);
    if (!out->weights) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (u = 0; u < g->vertex_count; ++u)
        for (j = g->offsets[u]; j < g->offsets[u + 1]; ++j)
            out->weights[j] = ravac__distance3(positions + 3 * (size_t)u,
                                               positions + 3 * (size_t)g->targets[j]);
    return RAVAC_OK;
}

/* The sampled vertex of largest nearest-base distance (INFINITY first: an unseeded
   component), lowest index on ties; RAVAC_NO_MATCH if there is none. */
static uint32_t ravac__farthest_sampled(const ravac__sampler *s, const float *mind)
{
    uint32_t v, best = RAVAC_NO_MATCH;
    float far = -1.0f;
    for (v = 0; v < s->mesh->vertex_count; ++v)
        if (s->sampled[v] && mind[v] > far) {
            far = mind[v];
            best = v;
        }
    return best;
}

/* Farthest-point base vertices on the smoothed graph, with the areas of their Voronoi
   cells: after each incremental run, the vertices it lowered are nearest to the new base.
   An unseeded component (still at INFINITY) is entered at its seed. */
static ravac_status ravac__base_vertices(ravac__sampler *s, uint32_t wanted,
                                         ravac__pool *scratch)
{
    const ravac__mesh *m = s->mesh;
    uint32_t n = m->vertex_count, v, b;
    float far;
    ravac__dijkstra *w = &s->work[0];
    float *mind = s->fields[0];
    const uint32_t *seed = m->seed;
    uint32_t *label = RAVAC__ALLOC(scratch, uint32_t, n);
    s->bases = RAVAC__ALLOC(scratch, uint32_t, wanted);
    s->base_area = RAVAC__ALLOC(scratch, double, wanted);
    if (!label || !s->bases || !s->base_area) return RAVAC_ERROR_OUT_OF_MEMORY;
    /* the first base: the farthest vertex from the largest component's seed */
    v = seed[m->largest_component];
    ravac__geodesic_field(&s->smooth, w, mind, &v, 1, s->edges_only);
    b = ravac__farthest(mind, n, &far);
    ravac__fill(mind, n, INFINITY);
    for (v = 0; v < n; ++v) label[v] = RAVAC_NO_MATCH;
    s->base_count = 0;
    while (s->base_count < wanted && b != RAVAC_NO_MATCH && (s->base_count == 0 || mind[b] > 0.0f)) {
        uint32_t i;
        s->bases[s->base_count] = b;
        ravac__dijkstra_run(&s->smooth, w, mind, &b, 1, INFINITY, s->edges_only, RAVAC_NO_MATCH);
        for (i = 0; i < w->touched_count; ++i) label[w->touched[i]] = s->base_count;
        ravac__dijkstra_clear(w, NULL);
        ++s->base_count;
        b = ravac__farthest_sampled(s, mind);
        if (b != RAVAC_NO_MATCH && mind[b] == INFINITY) b = seed[m->component[b]];
    }
    for (b = 0; b < s->base_count; ++b) s->base_area[b] = 0.0;
    for (v = 0; v < n; ++v)
        if (label[v] != RAVAC_NO_MATCH) s->base_area[label[v]] += m->vertex_areas[v];
    ravac__free(scratch, label);
    return RAVAC_OK;
}

/* One task of the mu loop: the fields of bases task, task + T, ... within the round. */
static void ravac__mu_task(size_t task, void *context)
{
    ravac__sampler *s = (ravac__sampler *)context;
    size_t slot = s->options->hooks.parallel_for ? task : 0;
    uint32_t b, v, n = s->mesh->vertex_count;
    float *field = s->fields[slot];
    double *acc = s->partial[task];
    for (b = s->round_begin + (uint32_t)task; b < s->round_end; b += RAVAC__MU_TASKS) {
        double area = s->base_area[b];
        ravac__geodesic_field(&s->smooth, &s->work[slot], field, &s->bases[b], 1, s->edges_only);
        for (v = 0; v < n; ++v)
            if (field[v] != INFINITY) acc[v] += area * field[v];
    }
}

/* mu at every vertex of the sampled components, normalised to [0,1] per component. The
   partial sums are per task, added in task order: the same bits with or without threads. */
static ravac_status ravac__integral_geodesic(ravac__sampler *s, ravac__pool *scratch)
{
    const ravac__mesh *m = s->mesh;
    const ravac_hooks *hooks = &s->options->hooks;
    uint32_t n = m->vertex_count, v, t, c, rounds = 4, r;
    double *lo, *hi;
    s->mu = RAVAC__ALLOC(scratch, double, n);
    lo = RAVAC__ALLOC(scratch, double, m->component_count);
    hi = RAVAC__ALLOC(scratch, double, m->component_count);
    if (!s->mu || !lo || !hi) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (t = 0; t < RAVAC__MU_TASKS; ++t)
        for (v = 0; v < n; ++v) s->partial[t][v] = 0.0;
    for (r = 0; r < rounds; ++r) {
        uint32_t per = (s->base_count + rounds - 1) / rounds;
        s->round_begin = r * per < s->base_count ? r * per : s->base_count;
        s->round_end = s->round_begin + per < s->base_count ? s->round_begin + per : s->base_count;
        ravac__parallel_for(hooks, RAVAC__MU_TASKS, ravac__mu_task, s);
        if (ravac__progress(hooks, (float)(r + 1) / (float)rounds, "integral geodesic"))
            return RAVAC_ERROR_CANCELLED;
    }
    for (c = 0; c < m->component_count; ++c) {
        lo[c] = INFINITY;
        hi[c] = -INFINITY;
    }
    for (v = 0; v < n; ++v) {
        double sum = 0.0;
        for (t = 0; t < RAVAC__MU_TASKS; ++t) sum += s->partial[t][v];
        s->mu[v] = sum;
        if (!s->sampled[v]) continue;
        c = m->component[v];
        if (sum < lo[c]) lo[c] = sum;
        if (sum > hi[c]) hi[c] = sum;
    }
    for (v = 0; v < n; ++v) {
        c = m->component[v];
        s->mu[v] = (s->sampled[v] && hi[c] > lo[c]) ? (s->mu[v] - lo[c]) / (hi[c] - lo[c]) : 0.0;
    }
    ravac__free(scratch, hi);
    ravac__free(scratch, lo);
    return RAVAC_OK;
}

/* The total order of extremity tests: a beats b on mu (sign +1 for maxima, -1 for
   minima), ties to the lower vertex. */
static int ravac__beats(const double *mu, int sign, uint32_t a, uint32_t b)
{
    if (mu[a] != mu[b]) return sign > 0 ? mu[a] > mu[b] : mu[a] < mu[b];
    return a < b;
}

/* Is v an extremum of mu (of the given sign) over its 1-ring and over the geodesic ball of
   the given radius on the original geometry? */
static int ravac__is_extremum(ravac__sampler *s, uint32_t v, int sign, float radius,
                              float *field)
{
    const ravac__graph *g = s->graph;
    ravac__dijkstra *w = &s->work[0];
    uint32_t j, i;
    int ok = 1;
    if (g->edge_end[v] == g->offsets[v]) return 0; /* isolated */
    for (j = g->offsets[v]; j < g->edge_end[v]; ++j)
        if (!ravac__beats(s->mu, sign, v, g->targets[j])) return 0;
    if (!(radius > 0.0f)) return 1;
    ravac__dijkstra_run(g, w, field, &v, 1, radius, s->edges_only, RAVAC_NO_MATCH);
    for (i = 0; i < w->touched_count && ok; ++i)
        if (w->touched[i] != v && !ravac__beats(s->mu, sign, v, w->touched[i])) ok = 0;
    ravac__dijkstra_clear(w, field);
    return ok;
}

typedef struct ravac__candidate {
    uint32_t vertex;
    double mu;
    int sign;
} ravac__candidate;

static int ravac__candidate_compare(const void *pa, const void *pb)
{
    const ravac__candidate *a = (const ravac__candidate *)pa, *b = (const ravac__candidate *)pb;
    if (a->sign != b->sign) return a->sign > b->sign ? -1 : 1; /* maxima first */
    if (a->mu != b->mu) return (a->sign > 0 ? a->mu > b->mu : a->mu < b->mu) ? -1 : 1;
    return a->vertex < b->vertex ? -1 : (a->vertex > b->vertex);
}

/* Candidates sorted most extreme first, maxima then minima; clustered greedily: a kept
   candidate removes the later ones of its kind within radius. */
static void ravac__cluster(ravac__sampler *s, ravac__candidate *c, uint32_t *count,
                           float radius, float *field)
{
    ravac__dijkstra *w = &s->work[0];
    uint32_t i, j, kept = 0;
    qsort(c, *count, sizeof *c, ravac__candidate_compare);
    for (i = 0; i < *count; ++i) {
        if (c[i].sign == 0) continue; /* removed */
        c[kept++] = c[i];
        ravac__dijkstra_run(s->graph, w, field, &c[i].vertex, 1, radius, s->edges_only,
                            RAVAC_NO_MATCH);
        for (j = i + 1; j < *count; ++j)
            if (c[j].sign == c[i].sign && field[c[j].vertex] <= radius) c[j].sign = 0;
        ravac__dijkstra_clear(w, field);
    }
    *count = kept;
}

/* Area-weighted mean of mu per component into mean[component]. */
static void ravac__mu_means(const ravac__sampler *s, double *mean, double *area)
{
    const ravac__mesh *m = s->mesh;
    uint32_t v, c;
    for (c = 0; c < m->component_count; ++c) mean[c] = area[c] = 0.0;
    for (v = 0; v < m->vertex_count; ++v) {
        mean[m->component[v]] += s->mu[v] * m->vertex_areas[v];
        area[m->component[v]] += m->vertex_areas[v];
    }
    for (c = 0; c < m->component_count; ++c)
        if (area[c] > 0.0) mean[c] /= area[c];
}

/* Candidates of both kinds, clustered, pruned against the mean, minima per policy. */
static ravac_status ravac__select_extremities(ravac__sampler *s, ravac__candidate **out,
                                              uint32_t *out_count, ravac__pool *scratch)
{
    const ravac__mesh *m = s->mesh;
    const ravac_shape_options *o = s->options;
    uint32_t n = m->vertex_count, v, count = 0, i, kept = 0;
    float ball = o->extremum_radius > 0.0f ? o->extremum_radius * s->diameter : 0.0f;
    float *field = s->fields[0];
    double *mean = RAVAC__ALLOC(scratch, double, m->component_count);
    double *area = RAVAC__ALLOC(scratch, double, m->component_count);
    unsigned char *central = RAVAC__ALLOC(scratch, unsigned char, m->component_count);
    ravac__candidate *c = RAVAC__ALLOC(scratch, ravac__candidate, (size_t)n * 2);
    if (!mean || !area || !central || !c) return RAVAC_ERROR_OUT_OF_MEMORY;
    ravac__fill(field, n, INFINITY);
    for (v = 0; v < n; ++v) {
        int sign;
        if (!s->sampled[v]) continue;
        for (sign = 1; sign >= -1; sign -= 2) {
            if (sign < 0 && o->minima == RAVAC_MINIMA_NONE) continue;
            if (!ravac__is_extremum(s, v, sign, ball, field)) continue;
            c[count].vertex = v;
            c[count].mu = s->mu[v];
            c[count].sign = sign;
            ++count;
        }
    }
    ravac__cluster(s, c, &count, s->diameter / o->sampling_scale, field);
    ravac__mu_means(s, mean, area);
    memset(central, 0, m->component_count);
    for (i = 0; i < count; ++i) {
        uint32_t comp = m->component[c[i].vertex];
        if (c[i].sign > 0 ? c[i].mu < mean[comp] : c[i].mu > mean[comp]) continue;
        if (c[i].sign < 0 && o->minima == RAVAC_MINIMA_CENTRAL) {
            if (central[comp]) continue; /* sorted: the first minimum is the most central */
            central[comp] = 1;
        }
        c[kept++] = c[i];
    }
    *out = c;
    *out_count = kept;
    return RAVAC_OK;
}

/* Work arrays of the sampler: one workspace and field per task (one without threads),
   RAVAC__MU_TASKS partial sums of mu. */
static ravac_status ravac__sampler_init(ravac__sampler *s, ravac__pool *scratch)
{
    const ravac__mesh *m = s->mesh;
    uint32_t n = m->vertex_count, v, t, slots = s->options->hooks.parallel_for ? RAVAC__MU_TASKS : 1;
    double *component_area, largest;
    ravac_status status;
    float *smoothed = RAVAC__ALLOC(scratch, float, (size_t)n * 3);
    s->sampled = RAVAC__ALLOC(scratch, unsigned char, n);
    s->work = RAVAC__ALLOC(scratch, ravac__dijkstra, slots);
    s->fields = RAVAC__ALLOC(scratch, float *, slots);
    s->partial = RAVAC__ALLOC(scratch, double *, RAVAC__MU_TASKS);
    component_area = RAVAC__ALLOC(scratch, double, m->component_count);
    if (!smoothed || !s->sampled || !s->work || !s->fields || !s->partial || !component_area)
        return RAVAC_ERROR_OUT_OF_MEMORY;
    for (t = 0; t < slots; ++t) {
        status = ravac__dijkstra_init(&s->work[t], n, scratch);
        s->fields[t] = RAVAC__ALLOC(scratch, float, n);
        if (status != RAVAC_OK || !s->fields[t]) return RAVAC_ERROR_OUT_OF_MEMORY;
    }
    for (t = 0; t < RAVAC__MU_TASKS; ++t)
        if (!(s->partial[t] = RAVAC__ALLOC(scratch, double, n))) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (t = 0; t < m->component_count; ++t) component_area[t] = 0.0;
    for (v = 0; v < n; ++v) component_area[m->component[v]] += m->vertex_areas[v];
    largest = component_area[m->largest_component];
    for (v = 0; v < n; ++v)
        s->sampled[v] = component_area[m->component[v]] >= 0.1 * largest && largest > 0.0;
    status = ravac__smooth(m, s->options->smoothing_iterations, smoothed, scratch);
    if (status == RAVAC_OK) status = ravac__reweighted_graph(s->graph, smoothed, &s->smooth, scratch);
    return status;
}

/* The extremities of a shape into shape-owned memory (section 3). */
static ravac_status ravac__sample(const ravac__mesh *m, const ravac__graph *g, int edges_only,
                                  float diameter, const ravac_shape_options *o,
                                  ravac_extremity **out, size_t *out_count, ravac__pool *pool)
{
    ravac__pool scratch;
    ravac__sampler s;
    ravac__candidate *c = NULL;
    uint32_t count = 0, i;
    ravac_status status;
    ravac__pool_init(&scratch, &pool->allocator);
    memset(&s, 0, sizeof s);
    s.mesh = m;
    s.graph = g;
    s.edges_only = edges_only;
    s.diameter = diameter;
    s.options = o;
    status = ravac__sampler_init(&s, &scratch);
    if (status == RAVAC_OK && ravac__progress(&o->hooks, 0.0f, "base vertices"))
        status = RAVAC_ERROR_CANCELLED;
    if (status == RAVAC_OK) {
        uint32_t wanted = (uint32_t)o->base_vertex_count, sampled = 0, v;
        for (v = 0; v < m->vertex_count; ++v) sampled += s.sampled[v];
        status = ravac__base_vertices(&s, wanted < sampled ? wanted : sampled, &scratch);
    }
    if (status == RAVAC_OK) status = ravac__integral_geodesic(&s, &scratch);
    if (status == RAVAC_OK) status = ravac__select_extremities(&s, &c, &count, &scratch);
    if (status == RAVAC_OK) {
        *out = RAVAC__ALLOC(pool, ravac_extremity, count ? count : 1);
        if (!*out) status = RAVAC_ERROR_OUT_OF_MEMORY;
    }
    if (status == RAVAC_OK) {
        for (i = 0; i < count; ++i) {
            (*out)[i].vertex = m->representative[c[i].vertex];
            (*out)[i].integral_geodesic = (float)c[i].mu;
            (*out)[i].is_maximum = c[i].sign > 0;
        }
        *out_count = count;
        if (ravac__progress(&o->hooks, 1.0f, "extremities")) status = RAVAC_ERROR_CANCELLED;
    }
    ravac__pool_release(&scratch);
    return status;
}

/* >>shape ============================================================================== */

struct ravac_shape {
    ravac__pool pool;
    ravac__mesh mesh;
    int edges_only;
    float diameter;
    size_t extremity_count;
    ravac_extremity *extremities;
};

RAVAC_API void ravac_shape_options_default(ravac_shape_options *options)
{
    if (!options) return;
    if (options->sampling_scale == 0.0f) options->sampling_scale = RAVAC_DEFAULT_SAMPLING_SCALE;
    if (options->smoothing_iterations == 0)
        options->smoothing_iterations = RAVAC_DEFAULT_SMOOTHING_ITERATIONS;
    if (options->base_vertex_count == 0)
        options->base_vertex_count = RAVAC_DEFAULT_BASE_VERTEX_COUNT;
    if (options->extremum_radius == 0.0f) options->extremum_radius = RAVAC_DEFAULT_EXTREMUM_RADIUS;
    if (options->minima == RAVAC_MINIMA_DEFAULT) options->minima = RAVAC_DEFAULT_MINIMA;
}

static ravac_status ravac__resolve_shape_options(const ravac_shape_options *in,
                                                 ravac_shape_options *out)
{
    if (in) *out = *in;
    else memset(out, 0, sizeof *out);
    ravac_shape_options_default(out);
    if (!ravac__valid_allocator(&out->hooks.allocator)) return RAVAC_ERROR_INVALID_ARGUMENT;
    if (!(out->sampling_scale > 0.0f) || !ravac__finite(out->sampling_scale))
        return RAVAC_ERROR_INVALID_ARGUMENT;
    if (out->base_vertex_count < 0) return RAVAC_ERROR_INVALID_ARGUMENT;
    if (!ravac__finite(out->extremum_radius) || out->extremum_radius >= 1.0f)
        return RAVAC_ERROR_INVALID_ARGUMENT;
    if (out->minima < RAVAC_MINIMA_ALL || out->minima > RAVAC_MINIMA_NONE)
        return RAVAC_ERROR_INVALID_ARGUMENT;
    if (out->smoothing_iterations > 10000) return RAVAC_ERROR_INVALID_ARGUMENT;
    if (out->geodesic_graph != RAVAC_GEODESIC_CHORDS && out->geodesic_graph != RAVAC_GEODESIC_EDGES)
        return RAVAC_ERROR_INVALID_ARGUMENT;
    return RAVAC_OK;
}

static ravac_status ravac__shape_build(ravac_shape *shape, const ravac_mesh_desc *desc,
                                       size_t stride, const ravac_shape_options *o)
{
    ravac__pool scratch;
    ravac__dijkstra w;
    float *dist;
    ravac_status status;
    const ravac_hooks *hooks = &o->hooks;
    ravac__pool_init(&scratch, &hooks->allocator);
    if (ravac__progress(hooks, 0.0f, "mesh")) return RAVAC_ERROR_CANCELLED;
    status = ravac__weld(&shape->mesh, desc, stride, &shape->pool, &scratch);
    if (status == RAVAC_OK) status = ravac__triangles(&shape->mesh, desc, &shape->pool, &scratch);
    if (status == RAVAC_OK)
        status = ravac__build_graph(&shape->mesh, shape->edges_only, &shape->pool, &scratch);
    if (status == RAVAC_OK) status = ravac__components(&shape->mesh, &shape->pool, &scratch);
    if (status == RAVAC_OK) status = ravac__component_seeds(&shape->mesh, &shape->pool, &scratch);
    if (status == RAVAC_OK && ravac__progress(hooks, 0.5f, "mesh")) status = RAVAC_ERROR_CANCELLED;
    if (status == RAVAC_OK) status = ravac__dijkstra_init(&w, shape->mesh.vertex_count, &scratch);
    dist = RAVAC__ALLOC(&scratch, float, shape->mesh.vertex_count);
    if (status == RAVAC_OK && !dist) status = RAVAC_ERROR_OUT_OF_MEMORY;
    if (status == RAVAC_OK) {
        shape->diameter = ravac__diameter(&shape->mesh, &w, dist, shape->edges_only);
        if (ravac__progress(hooks, 1.0f, "mesh")) status = RAVAC_ERROR_CANCELLED;
    }
    ravac__pool_release(&scratch);
    if (status == RAVAC_OK)
        status = ravac__sample(&shape->mesh, &shape->mesh.graph, shape->edges_only,
                               shape->diameter, o, &shape->extremities,
                               &shape->extremity_count, &shape->pool);
    return status;
}

RAVAC_API ravac_status ravac_shape_create(const ravac_mesh_desc *mesh,
                                          const ravac_shape_options *options,
                                          ravac_shape **out_shape)
{
    ravac_shape_options o;
    ravac_shape *shape;
    size_t stride = 0;
    ravac_status status;
    if (!out_shape) return RAVAC_ERROR_INVALID_ARGUMENT;
    *out_shape = NULL;
    status = ravac__resolve_shape_options(options, &o);
    if (status == RAVAC_OK) status = ravac__check_desc(mesh, &stride);
    if (status != RAVAC_OK) return status;
    shape = (ravac_shape *)ravac__raw_alloc(&o.hooks.allocator, sizeof *shape);
    if (!shape) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(shape, 0, sizeof *shape);
    ravac__pool_init(&shape->pool, &o.hooks.allocator);
    shape->edges_only = o.geodesic_graph == RAVAC_GEODESIC_EDGES;
    status = ravac__shape_build(shape, mesh, stride, &o);
    if (status != RAVAC_OK) {
        ravac_shape_destroy(shape);
        return status;
    }
    *out_shape = shape;
    return RAVAC_OK;
}

RAVAC_API void ravac_shape_destroy(ravac_shape *shape)
{
    ravac_allocator a;
    if (!shape) return;
    a = shape->pool.allocator;
    ravac__pool_release(&shape->pool);
    ravac__raw_free(&a, shape);
}

RAVAC_API size_t ravac_shape_vertex_count(const ravac_shape *shape)
{
    return shape ? shape->mesh.input_count : 0;
}

RAVAC_API float ravac_shape_diameter(const ravac_shape *shape)
{
    return shape ? shape->diameter : 0.0f;
}

RAVAC_API float ravac_shape_area(const ravac_shape *shape)
{
    return shape ? (float)shape->mesh.area : 0.0f;
}

RAVAC_API size_t ravac_shape_extremity_count(const ravac_shape *shape)
{
    return shape ? shape->extremity_count : 0;
}

RAVAC_API const ravac_extremity *ravac_shape_extremities(const ravac_shape *shape)
{
    return shape ? shape->extremities : NULL;
}

RAVAC_API ravac_status ravac_shape_geodesics_bounded(const ravac_shape *shape,
                                                     const uint32_t *sources,
                                                     size_t source_count, float radius,
                                                     float *distances)
{
    ravac__pool scratch;
    ravac__dijkstra w;
    const ravac__mesh *m;
    uint32_t *welded_sources;
    float *dist;
    size_t i;
    ravac_status status = RAVAC_ERROR_OUT_OF_MEMORY;
    if (!shape || !sources || !distances || source_count == 0 || !(radius >= 0.0f))
        return RAVAC_ERROR_INVALID_ARGUMENT;
    m = &shape->mesh;
    for (i = 0; i < source_count; ++i)
        if (sources[i] >= m->input_count) return RAVAC_ERROR_INVALID_ARGUMENT;
    ravac__pool_init(&scratch, &shape->pool.allocator);
    welded_sources = RAVAC__ALLOC(&scratch, uint32_t, source_count);
    /* without welding, the caller's array is the field */
    dist = m->vertex_count == m->input_count ? distances
                                             : RAVAC__ALLOC(&scratch, float, m->vertex_count);
    if (welded_sources && dist && ravac__dijkstra_init(&w, m->vertex_count, &scratch) == RAVAC_OK) {
        for (i = 0; i < source_count; ++i) welded_sources[i] = m->weld[sources[i]];
        ravac__fill(dist, m->vertex_count, INFINITY);
        ravac__dijkstra_run(&m->graph, &w, dist, welded_sources, source_count, radius,
                            shape->edges_only, RAVAC_NO_MATCH);
        if (dist != distances)
            for (i = 0; i < m->input_count; ++i) distances[i] = dist[m->weld[i]];
        status = RAVAC_OK;
    }
    ravac__pool_release(&scratch);
    return status;
}

RAVAC_API ravac_status ravac_shape_geodesics(const ravac_shape *shape, const uint32_t *sources,
                                             size_t source_count, float *distances)
{
    return ravac_shape_geodesics_bounded(shape, sources, source_count, INFINITY, distances);
}

/* >>eval =============================================================================== */

RAVAC_API ravac_status ravac_geodesic_errors(const ravac_shape *target, const ravac_pair *pairs,
                                             size_t pair_count, const uint32_t *truth,
                                             float *errors, double *mean_error,
                                             size_t *evaluated)
{
    ravac__pool scratch;
    ravac__dijkstra w;
    const ravac__mesh *m;
    float *dist;
    double sum = 0.0;
    size_t i, used = 0;
    ravac_status status = RAVAC_ERROR_OUT_OF_MEMORY;
    if (!target || (!pairs && pair_count) || !truth || !mean_error)
        return RAVAC_ERROR_INVALID_ARGUMENT;
    m = &target->mesh;
    for (i = 0; i < pair_count; ++i)
        if (pairs[i].target >= m->input_count ||
            (truth[pairs[i].source] != RAVAC_NO_MATCH && truth[pairs[i].source] >= m->input_count))
            return RAVAC_ERROR_INVALID_ARGUMENT;
    ravac__pool_init(&scratch, &target->pool.allocator);
    dist = RAVAC__ALLOC(&scratch, float, m->vertex_count);
    if (dist && ravac__dijkstra_init(&w, m->vertex_count, &scratch) == RAVAC_OK) {
        ravac__fill(dist, m->vertex_count, INFINITY);
        for (i = 0; i < pair_count; ++i) {
            uint32_t t = truth[pairs[i].source], from, to;
            float e;
            if (errors) errors[i] = NAN;
            if (t == RAVAC_NO_MATCH) continue;
            from = m->weld[t];
            to = m->weld[pairs[i].target];
            ravac__dijkstra_run(&m->graph, &w, dist, &from, 1, INFINITY, target->edges_only, to);
            e = dist[to] == INFINITY ? 1.0f
                : (target->diameter > 0.0f ? dist[to] / target->diameter : 0.0f);
            ravac__dijkstra_clear(&w, dist);
            if (errors) errors[i] = e;
            sum += e;
            ++used;
        }
        *mean_error = used ? sum / (double)used : 0.0;
        if (evaluated) *evaluated = used;
        status = RAVAC_OK;
    }
    ravac__pool_release(&scratch);
    return status;
}

RAVAC_API ravac_status ravac_geodesic_error(const ravac_shape *target, const ravac_pair *pairs,
                                            size_t pair_count, const uint32_t *truth,
                                            double *mean_error, size_t *evaluated)
{
    return ravac_geodesic_errors(target, pairs, pair_count, truth, NULL, mean_error, evaluated);
}

#ifdef __cplusplus
}
#endif

#endif /* RAVAC_IMPLEMENTATION */

/*
------------------------------------------------------------------------------
ravac is available under the MIT licence.

Copyright (c) 2026 the ravac authors

Permission is hereby granted, free of charge, to any person obtaining a copy of this
software and associated documentation files (the "Software"), to deal in the Software
without restriction, including without limitation the rights to use, copy, modify, merge,
publish, distribute, sublicense, and/or sell copies of the Software, and to permit persons
to whom the Software is furnished to do so, subject to the following conditions:

The above copyright notice and this permission notice shall be included in all copies or
substantial portions of the Software.

THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED,
INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR
PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE
FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR
OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER
DEALINGS IN THE SOFTWARE.
------------------------------------------------------------------------------
*/
