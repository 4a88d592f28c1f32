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
       The library sorts with its own merge sort (libc's qsort may call malloc).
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
     edge is kept. No chords pass through a vertex of more than 64 mesh neighbours (a fan's
     centre, a cone's apex): its d^2 chords would make the graph quadratic, and they cut
     across the cone. RAVAC_GEODESIC_EDGES selects the plain edge graph.

   MATCHING (ravac_match: sections 4-6 of the paper) AND THE CHOICES MADE WHERE IT IS SILENT
     Each choice was measured with build/ravac-bench on ../shared/data (see README):
     - h = 20 (the paper: 10..20), no minima of mu (their repeatability between poses was
       46%; RAVAC_MINIMA_ALL is the paper's reading), an extremum must beat a geodesic ball
       of 0.01 g_max, not only its 1-ring.
     - votes exp(-d / (0.1 g_lmax)), d the pair's distortion over the dense map, g_lmax
       the source triplet's largest geodesic; vote matrix entries are means (the text)
       with a prior of 5 zero votes (sum / (count + 5)), so that rare pairs do not win on
       a few lucky votes (over 68 pairs of 9 suites: mean D_grd 0.207 against 0.224).
     - of the qualified maps of a source triplet, the 4 with the least summed ranking
       estimates vote (the paper's jump rule qualifies most pairs, and every qualified map
       voting grows as N^6); G(k) levels are capped at 65536 generators, keeping the most
       consistent ones.
     - beyond the paper: intrinsic symmetries give a pair and its mirror twin near-equal
       votes; among near-equal alternatives (within 15% of the chosen vote), the choice
       whose layout fits the source's by a similarity with a proper rotation (relative
       residual plus the mean relative vote given up) wins, over every choice when there
       are at most 20000 (a mirror flip moves several pairs at once), by local search
       otherwise (RAVAC_INTRINSIC_ONLY turns this off). The objective also counts the
       choice's geodesic distortion between all its extremities, so that a pose cannot
       make a partial swap (two hands, nothing else) win; and an unmatched source
       extremity may take a match's target the same way (a full body's left foot had won
       a crop's right foot, its twin: 8 full -> crop pairs, false matches 0.50 -> 0.38),
       also with a new search of all the targets from there, when a wrong twin holds the
       other matches in place (SCAPE mesh010 -> a renumbered mesh012: an elbow and both
       hands), and with a match dropped, when the twin it replaced came with a match of its
       own part (a full body's left hand and elbow had won a crop's right ones: false matches
       0.998 -> 0.167 on that pair, RAVAC__FLIP_DROP); a whole part's matches may move to
       an unmatched twin part (a removed hand's fingertips holding the other hand,
       RAVAC__FLIP_SOURCE_PARTS).
       Between near-isometric shapes the objective also counts an intrinsic orientation
       test, which poses cannot fool: on which side of the geodesic path between two
       matched extremities a third one lies (the surface's handedness at the path's
       midpoint), on both shapes, over every three matches (see RAVAC__FLIP_SIDES_WEIGHT).
       Over 68 pairs of 9 suites the
       mean D_grd went from 0.224 (plain means, no step) to 0.202, and to 0.197 with the
       vote scale 0.1 (0.03: 0.215, 0.05: 0.202, 0.15: 0.206, 0.2: 0.210).
     - dense sampling covers are measured on the edge graph (they only space the samples).

   LIMITS
     RAVAC_MAX_VERTICES and RAVAC_MAX_TRIANGLES; larger meshes are refused with
     RAVAC_ERROR_INVALID_ARGUMENT before anything large is allocated. Matching uses the
     first 32 extremities of each shape.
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
/* The largest coordinate magnitude accepted, so that every length, area and sum of them
   stays finite in single precision (the fuzzer found 1e38 breaking the diameter). Every
   threshold is relative to the shapes' own sizes: a shape scaled by a power of two gives
   the same bits (measured on tosca-lowres wolf0, whose coordinates reach 100, from 2^-66 to
   2^33, i.e. coordinates from about 1e-18 to this limit; below, single-precision vertex
   areas lose digits and the confidences move in the fifth digit). */
#define RAVAC_MAX_COORDINATE 1e12f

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
    RAVAC_GEODESIC_CHORDS = 0, /* edges plus 2-ring chords (default; ~1% error; none
                                  through a vertex of more than 64 neighbours) */
    RAVAC_GEODESIC_EDGES = 1   /* the plain edge graph (5-10% overestimate) */
} ravac_geodesic_graph;

#define RAVAC_DEFAULT_SAMPLING_SCALE 20.0f
#define RAVAC_DEFAULT_SMOOTHING_ITERATIONS 3
#define RAVAC_DEFAULT_BASE_VERTEX_COUNT 128
#define RAVAC_DEFAULT_EXTREMUM_RADIUS 0.01f /* measured against 0.005-0.04: see the README */

/* Which local minima of mu (points near a centre) become extremities. */
typedef enum ravac_minima {
    RAVAC_MINIMA_DEFAULT = 0, /* RAVAC_DEFAULT_MINIMA */
    RAVAC_MINIMA_ALL = 1,     /* every minimum that survives the pruning (the paper) */
    RAVAC_MINIMA_CENTRAL = 2, /* only the most central one of each component */
    RAVAC_MINIMA_NONE = 3     /* tips only */
} ravac_minima;
#define RAVAC_DEFAULT_MINIMA RAVAC_MINIMA_NONE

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
     INVALID_MESH      an index >= vertex_count; a NaN or infinite coordinate, or one of
                       magnitude above RAVAC_MAX_COORDINATE; no triangle with three distinct
                       positions and non-zero area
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
    float integral_geodesic;  /* mu, normalised to [0,1] over the shape (over each connected
                                 component when there are several: their mu scales differ) */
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

/* ---- matching (sections 4-6) ---------------------------------------------------------- */

/* flags of ravac_match_options */
#define RAVAC_NO_DENSE       0x01u /* stop after the extremity map: no dense map, no vertex map */
#define RAVAC_NO_FULL_MAP    0x02u /* compute the dense map but not the vertex map */
#define RAVAC_ABLATE_VOTING  0x04u /* Table 4 v.1: no voting and combining; the extremity map
                                      blends the dense maps of the qualified maps directly */
#define RAVAC_ABLATE_PRUNING 0x08u /* Table 4 v.2: ranking over all maps, no safe generators */
#define RAVAC_ABLATE_RANKING 0x10u /* Table 4 v.4: no ranking; every triplet map votes */
#define RAVAC_VOTE_SUM       0x20u /* vote matrix entries are sums (the paper's pseudo-code)
                                      instead of means (its text, the default) */
#define RAVAC_INTRINSIC_ONLY 0x40u /* no use of handedness (not in the paper): triplet maps
                                      that mirror their region still vote, and near-equal
                                      mirror twins are not chosen between by the layout of
                                      the extremity positions or the sides of the surface,
                                      and the dense map's matching
                                      does not compare handedness and it keeps the pairs of
                                      patches it reflects */
#define RAVAC_DENSE_MEAN     0x80u /* blend a dense sample's candidates as the paper does (the
                                      target vertex nearest their mean position) instead of
                                      taking their medoid */
#define RAVAC_HANDEDNESS     0x100u /* not in the paper: the dense matching of the voting also
                                      compares the surface's handedness (the turn from one
                                      extremity's distance gradient to the next about the
                                      outward normal), so that a map onto the mirror image of
                                      a region costs more. The triangles are wound
                                      consistently first (each patch as most of its
                                      triangles are), each component turned outward.
                                      Helps shapes whose fine parts are not mirror-symmetric
                                      (hands with thumbs); hurts where they are (see README) */
#define RAVAC_NUMBERING_FREE 0x200u /* not in the paper: the voting's dense samples in the
                                      order of their summed distances to the triplet instead
                                      of by index (each next one the lowest-numbered uncovered
                                      region vertex), so that the extremity map does not
                                      depend on the vertex numbering (but through ties). Better
                                      on whole shapes, worse on parts and crops (see README) */
#define RAVAC_KEEP_CUT_TIPS  0x400u /* the paper's: every extremity takes part in the
                                      extremity map, those on the rim of a cut too. Without
                                      it (not in the paper), the extremities on the rim of a
                                      cut (a crop's; the boundary reaching 0.05 of the
                                      diameter from the tip) leave the extremity map when the
                                      rim holds at least 3 of them and reaches 0.15 of the
                                      diameter (fewer, or shorter: a limb's stump), holds
                                      fewer than half of the shape's (else it is the shape's
                                      outline, as a patch's rim is) and at least 8 others
                                      remain (fewer: the map could flip whole). mu is about
                                      level along a rim, so its maxima lie all along it, and
                                      they take the other shape's tips. Leaving them out is
                                      better on crops cut across a broad part, and the same
                                      bits on whole shapes and the corpus's parts (see
                                      README, "Cut tips") */

#define RAVAC_SAMPLE_VOTES   0x800u /* the paper's: a triplet map's votes read its distortion at
                                      the target's dense samples matched. Without it (not in
                                      the paper), at the vertex of each matched target
                                      sample's cell that fits the source sample best, so that
                                      the votes do not move with where the samples fall
                                      (the vertex numbering, the meshing; see README) */
#define RAVAC_DEFAULT_GENERATOR_THRESHOLD 0.15f
#define RAVAC_DEFAULT_MAX_TUPLE 5
#define RAVAC_DEFAULT_REGION_AREA_RATIO 2.0f
#define RAVAC_DEFAULT_DENSE_RADIUS_FACTOR 0.17f
#define RAVAC_DEFAULT_CONFIDENCE_JUMP 1.5f
#define RAVAC_DEFAULT_OUTLIER_JUMP 3.0f
#define RAVAC_DEFAULT_MAX_GENERATORS 65536u
#define RAVAC_DEFAULT_MAX_MAPS_PER_TRIPLET 4u /* 8 costs twice the voting for the same accuracy */
#define RAVAC_DEFAULT_VOTE_SCALE 0.1f
#define RAVAC_DEFAULT_VOTE_PRIOR 5.0f
#define RAVAC_DEFAULT_FLIP_TOLERANCE 0.25f

/* Options of ravac_match; zero-initialise, then set what you need. Every zero field is the
   paper's setting. */
typedef struct ravac_match_options {
    float generator_threshold; /* safe generator test: mean normalised pairwise geodesics of
                                  the two k-tuples differ by less than this (4.2); 0.15 */
    int max_tuple;             /* largest map size of the ranking, 2..5 (eq. 3); 5 */
    float region_area_ratio;   /* a map is discarded when the scaled target region is this
                                  many times larger or smaller than the source's (5.4); 2 */
    float dense_radius_factor; /* dense sampling radius r = factor * sqrt(A / pi) (5.2); 0.17 */
    float confidence_jump;     /* high-confidence votes: before the first jump larger than
                                  this times the mean difference (6); 1.5 */
    float outlier_jump;        /* matches are dropped while their sorted confidences show a
                                  jump larger than this times the mean difference (6), and
                                  than 0.02, with fewer matches below it than above (not in
                                  the paper: a tight spread has no outlier, and outliers
                                  are few); 3 */
    size_t max_generators;     /* cap per G(k): past it the level is rebuilt with a tighter
                                  threshold; 65536 (reached past ~12 extremities) */
    size_t max_maps_per_triplet; /* of the qualified maps of a source triplet, this many with
                                  the least summed ranking estimates plus the distortion of
                                  the map's own triangle vote (not in the paper, where all
                                  vote: SIZE_MAX); RAVAC_DEFAULT_MAX_MAPS_PER_TRIPLET */
    float vote_scale;          /* votes are exp(-d / (vote_scale * g_lmax)), d the pair's
                                  distortion over the dense map, g_lmax the largest geodesic
                                  of the source triplet (the paper is silent);
                                  RAVAC_DEFAULT_VOTE_SCALE */
    float vote_prior;          /* a vote matrix entry is the sum of its votes over their count
                                  plus this many: a pair seen in few maps needs them all to
                                  be good (the paper's plain mean: any negative value);
                                  RAVAC_DEFAULT_VOTE_PRIOR */
    float flip_tolerance;      /* alternatives whose vote is within this fraction of the
                                  chosen pair's compete on handedness (see
                                  RAVAC_INTRINSIC_ONLY); RAVAC_DEFAULT_FLIP_TOLERANCE */
    unsigned flags;            /* RAVAC_ABLATE_*, RAVAC_VOTE_SUM */
    ravac_hooks hooks;
} ravac_match_options;

/* The options with every zero field replaced by its default (flags and hooks untouched). */
RAVAC_API void ravac_match_options_default(ravac_match_options *options);

/* Figures of one match, for benchmarks and curious users. */
typedef struct ravac_match_stats {
    size_t source_extremities, target_extremities; /* taking part (at most 32 each) */
    size_t generators[6];      /* |G(k)| at index k = 3..5 */
    size_t qualified_pairs;    /* pairs qualified by the ranking */
    size_t maps_voted;         /* triplet maps whose dense matching voted */
    size_t maps_discarded;     /* triplet maps discarded by the region area test */
    size_t maps_mirrored;      /* triplet maps discarded as mirror images (orientation) */
    size_t combining_rounds;   /* matchings solved while removing outliers */
    size_t dense_source_samples, dense_target_samples; /* summed over the maps voted */
    size_t dense_triplets;     /* extremity triplets resampled for the dense map (7) */
    size_t dense_pairs;        /* pairs of the dense map */
    size_t mapped_vertices;    /* source vertices (the caller's) with a target in the vertex map */
    size_t peak_bytes;         /* the most bytes the match held at once (its temporaries at
                                  their peak plus the result; the shapes not counted) */
} ravac_match_stats;

/* The result of one match. Immutable; keeps the allocator of the options it was made with. */
typedef struct ravac_correspondence ravac_correspondence;

/* Matches the extremities of source to those of target (RAVAC, sections 4-6): a one-to-one
   partial map with a confidence per pair; parts with no counterpart stay unmatched. Shapes
   may differ in scale. The first 32 extremities of each shape take part (maxima first).
   Then (unless RAVAC_NO_DENSE) the dense map of section 7 and (unless RAVAC_NO_FULL_MAP)
   the full vertex map. On shapes of several components, pairs agree on which extremities
   reach each other (a pair that does not, with a more confident one, is dropped). Progress
   stages: "ranking", "voting" (16 steps), "combining",
   "dense", "vertex map". The voting and dense matching loops run through parallel_for,
   with the same result bit for bit.
     INVALID_ARGUMENT      NULL pointer or an option out of range
     TOO_FEW_EXTREMITIES   a shape has fewer than 3 extremities
     OUT_OF_MEMORY, CANCELLED                                                        */
RAVAC_API ravac_status ravac_match(const ravac_shape *source, const ravac_shape *target,
                                   const ravac_match_options *options,
                                   ravac_correspondence **out);

/* Frees the result through its allocator. NULL is a no-op. */
RAVAC_API void ravac_correspondence_destroy(ravac_correspondence *correspondence);

/* The one-to-one partial map between extremities, most confident first; vertex indices of
   the caller's meshes. Count 0 / NULL for NULL. */
RAVAC_API size_t ravac_correspondence_extremity_count(const ravac_correspondence *c);
RAVAC_API const ravac_pair *ravac_correspondence_extremities(const ravac_correspondence *c);

/* The dense map of section 7: one pair per dense source sample (the matched extremities
   first, then the samples of the regions of the triplets of the extremity map: all of them
   up to 7 pairs, beyond that the first ones until each pair is in 15), its target the
   blend of the sample's candidate targets, its confidence the share of the candidates that
   agree with the blend. Count 0 / NULL for NULL or with RAVAC_NO_DENSE. */
RAVAC_API size_t ravac_correspondence_dense_count(const ravac_correspondence *c);
RAVAC_API const ravac_pair *ravac_correspondence_dense(const ravac_correspondence *c);

/* The full vertex map: entry i is the target vertex of source vertex i (the caller's
   indices), RAVAC_NO_MATCH where i lies outside every region of the extremity map (a part
   with no counterpart). ravac_shape_vertex_count(source) entries; NULL for NULL or with
   RAVAC_NO_FULL_MAP / RAVAC_NO_DENSE. */
RAVAC_API const uint32_t *ravac_correspondence_vertex_map(const ravac_correspondence *c);

/* Copies the figures of the match into *stats. */
RAVAC_API ravac_status ravac_correspondence_stats(const ravac_correspondence *c,
                                                  ravac_match_stats *stats);

/* ---- memory budget ------------------------------------------------------------------------ */

/* Bytes a shape holds (all its allocations, headers included); 0 for NULL. */
RAVAC_API size_t ravac_shape_memory(const ravac_shape *shape);

/* Estimated peak bytes of ravac_shape_create on a mesh of these counts that ends up with
   extremity_count extremities (unknown before: 16 is typical for a body, 32 a lot), with or
   without a parallel_for. An upper estimate calibrated on meshes of 3K to 60K vertices:
     V = vertex_count, T = triangle_count, N = extremity_count (counted up to 32):
     bytes = 420 V + 48 T + 4 N V (+ 8 x 18 V with parallel_for: each of the 8 tasks of mu
             its field and Dijkstra workspace)                                        */
RAVAC_API size_t ravac_estimate_shape_memory(size_t vertex_count, size_t triangle_count,
                                             size_t extremity_count, int parallel);

/* Estimated peak bytes of ravac_match(source, target, options) on top of the two shapes
   (ravac_match_stats.peak_bytes measures it): with S = the parallel tasks (8 with a
   parallel_for, else 1), V = both welded vertex counts added, N = the larger extremity
   count (at most 32),
     bytes = 1 MiB + 2.8 MiB x S + 92 V x S + (1251 + 60 N) V + 80 x max_generators
             + 16 C(N, 5)
   (the fifth term smaller when few extremities bound the generators; 20 V x S + 384 V are
   the voting's cover disks, allocated at their budget, whose memory the dense stage then
   reuses in part; 8 V x S the voting's target cells, without RAVAC_SAMPLE_VOTES; 717 V the
   vertex map's landmark fields), plus with RAVAC_HANDEDNESS 12 V
   + 3 KiB per source extremity triplet, and with RAVAC_NUMBERING_FREE 16 V x S. An upper
   estimate: 1.45 to 3.4 times the measured peak on 4 corpus pairs of 3.4K to 52K vertices,
   with and without a parallel_for (bench-memory; 1.2 to 3.3 times before the disks, 1.45
   to 3.2 before the dense map's fewer triplets lowered the peaks). */
RAVAC_API size_t ravac_estimate_match_memory(const ravac_shape *source, const ravac_shape *target,
                                             const ravac_match_options *options);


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
        size_t bytes;       /* of the whole allocation, this header included */
    } links;
    long double align_ld;
    double align_d;
    void *align_p;
} ravac__block;

typedef struct ravac__pool {
    ravac_allocator allocator;
    ravac__block *first;
    size_t bytes, peak;     /* held now, and the most held at once */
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
    pool->bytes = pool->peak = 0;
}

/* count * size bytes (16-aligned, uninitialised), or NULL on overflow or failure. */
static void *ravac__alloc(ravac__pool *pool, size_t count, size_t size)
{
    size_t bytes;
    ravac__block *b;
    if (!ravac__mul(count, size, &bytes) || bytes > (size_t)-1 - sizeof(ravac__block)) return NULL;
    b = (ravac__block *)ravac__raw_alloc(&pool->allocator, bytes + sizeof(ravac__block));
    if (!b) return NULL;
    b->links.bytes = bytes + sizeof(ravac__block);
    pool->bytes += b->links.bytes;
    if (pool->bytes > pool->peak) pool->peak = pool->bytes;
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
    pool->bytes -= b->links.bytes;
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
    pool->bytes = 0;
}

/* Frees an object that holds its own pool (allocated raw with the pool's allocator). */
static void ravac__release_owner(ravac__pool *pool, void *owner)
{
    ravac_allocator a = pool->allocator;
    ravac__pool_release(pool);
    ravac__raw_free(&a, owner);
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

typedef int (*ravac__compare_fn)(const void *, const void *);

/* Copies one item of size bytes (the sizes sorted here get fixed-size copies). */
static void ravac__copy_item(void *to, const void *from, size_t size)
{
    if (size == 16) memcpy(to, from, 16);
    else if (size == 24) memcpy(to, from, 24);
    else memcpy(to, from, size);
}

/* Sorts n items of size bytes (at most 64) by cmp, stably: insertion sort of runs of 16,
   then merges of runs through buffer (n items; NULL: from pool, or RAVAC_ERROR_OUT_OF_MEMORY).
   Every comparator given is a total order, so the result is the one any sort gives. libc's
   qsort is not used: glibc's takes its buffer from malloc, past the allocator hook. */
static ravac_status ravac__sort_into(void *base, size_t n, size_t size, ravac__compare_fn cmp,
                                     void *buffer, ravac__pool *pool)
{
    unsigned char *a = (unsigned char *)base, *b, *from, *to, x[64];
    size_t i, j, width, run = 16;
    for (i = 0; i < n; i += run) { /* runs of 16, by insertion */
        size_t end = i + run < n ? i + run : n;
        for (j = i + 1; j < end; ++j) {
            size_t k = j;
            ravac__copy_item(x, a + j * size, size);
            for (; k > i && cmp(a + (k - 1) * size, x) > 0; --k)
                ravac__copy_item(a + k * size, a + (k - 1) * size, size);
            if (k != j) ravac__copy_item(a + k * size, x, size);
        }
    }
    if (n <= run) return RAVAC_OK;
    b = buffer ? (unsigned char *)buffer : (unsigned char *)ravac__alloc(pool, n, size);
    if (!b) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (from = a, to = b, width = run; width < n; width *= 2) { /* merges, from -> to */
        unsigned char *t;
        for (i = 0; i < n; i += 2 * width) {
            size_t mid = i + width < n ? i + width : n, end = i + 2 * width < n ? i + 2 * width : n;
            size_t l = i, r = mid, o = i;
            while (l < mid && r < end) {
                if (cmp(from + r * size, from + l * size) < 0)
                    ravac__copy_item(to + o++ * size, from + r++ * size, size);
                else
                    ravac__copy_item(to + o++ * size, from + l++ * size, size);
            }
            if (l < mid) memcpy(to + o * size, from + l * size, (mid - l) * size);
            else if (r < end) memcpy(to + o * size, from + r * size, (end - r) * size);
        }
        t = from, from = to, to = t;
    }
    if (from != a) memcpy(a, from, n * size);
    if (!buffer) ravac__free(pool, b);
    return RAVAC_OK;
}

static ravac_status ravac__sort(void *base, size_t n, size_t size, ravac__compare_fn cmp,
                                ravac__pool *pool)
{
    return ravac__sort_into(base, n, size, cmp, NULL, pool);
}

/* >>mesh =============================================================================== */

/* Neighbours of welded vertex u: targets[offsets[u] .. edge_end[u]) are its mesh edges,
   targets[edge_end[u] .. offsets[u+1]) its 2-ring chords (see RAVAC__CHORD_DEGREE); weights
   are Euclidean lengths. */
typedef struct ravac__graph {
    uint32_t vertex_count;
    uint32_t *offsets;  /* vertex_count + 1 */
    uint32_t *edge_end; /* vertex_count */
    uint32_t *targets;
    float *weights;
    double bucket_width; /* of the bucket queue (ravac__graph_buckets); 0: heap only */
    /* with chords: the edges alone again, packed (rows edge_offsets[u] .. [u + 1], in the
       order of the rows above, the same weights), or NULL */
    uint32_t *edge_offsets, *edge_targets;
    float *edge_weights;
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
    unsigned char *boundary; /* vertex_count: 1 on an edge of one triangle only (a hole, a cut) */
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

/* u x v into n. */
static void ravac__cross(const double *u, const double *v, double *n)
{
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
}

/* (b - a) x (c - a): twice the area, along the normal of the winding a, b, c. */
static void ravac__triangle_cross(const float *a, const float *b, const float *c, double *n)
{
    double u[3], v[3];
    int k;
    for (k = 0; k < 3; ++k) {
        u[k] = (double)b[k] - a[k];
        v[k] = (double)c[k] - a[k];
    }
    ravac__cross(u, v, n);
}

static double ravac__triangle_area(const float *a, const float *b, const float *c)
{
    double n[3];
    ravac__triangle_cross(a, b, c, n);
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* flip[t] = 1 where triangle t's winding is to be reversed so that the mesh is wound
   consistently: two triangles that share an edge (no third one on it) agree when they run
   along it in opposite directions. A patch (triangles connected through such edges) keeps
   the winding of the majority of its triangles, ties that of its lowest one; a
   non-orientable patch gets its breadth-first tree's. Exported meshes often have a few
   reversed triangles (TOSCA low-res michael0: 57 edges run the same way twice), and every
   use of handedness needs the normals of one side of the surface. The half-edges of an edge
   are found by counting them out by their lower end, then by their upper end within it:
   linear in the triangles (a sort of the half-edges took 4% of a SCAPE match: combining
   0.038 -> 0.020 s on mesh000 -> mesh001, 0.072 -> 0.041 s on tosca-hires horse0 -> horse5,
   medians of 5 runs; the same flips). */
static ravac_status ravac__consistent_winding(const ravac__mesh *m, unsigned char *flip,
                                              ravac__pool *scratch)
{
    uint32_t n = m->triangle_count, nv = m->vertex_count, t, u, lo, i, begin, end, flipped;
    size_t count = 3 * (size_t)n, s;
    int k;
    const uint32_t *tri = m->triangles;
    /* the half-edges (slot 3 t + k: tri[k] to tri[k + 1]) by their lower end, counted */
    uint32_t *first = RAVAC__ALLOC(scratch, uint32_t, (size_t)nv + 1);
    uint32_t *by_lo = RAVAC__ALLOC(scratch, uint32_t, count + 1);
    /* per upper end, within the lower end's half-edges: mark (lower end + 1), how many, the
       first of them */
    uint32_t *mark = RAVAC__ALLOC(scratch, uint32_t, (size_t)nv + 1);
    uint32_t *times = RAVAC__ALLOC(scratch, uint32_t, (size_t)nv + 1);
    uint32_t *found = RAVAC__ALLOC(scratch, uint32_t, (size_t)nv + 1);
    uint32_t *across = RAVAC__ALLOC(scratch, uint32_t, count + 1);
    unsigned char *same = RAVAC__ALLOC(scratch, unsigned char, count + 1);
    uint32_t *queue = RAVAC__ALLOC(scratch, uint32_t, (size_t)n + 1);
    unsigned char *seen = RAVAC__ALLOC(scratch, unsigned char, (size_t)n + 1);
    if (!first || !by_lo || !mark || !times || !found || !across || !same || !queue || !seen)
        return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(first, 0, ((size_t)nv + 1) * sizeof *first);
    for (s = 0; s < count; ++s) {
        uint32_t a = tri[s], b = tri[s % 3 == 2 ? s - 2 : s + 1];
        ++first[(a < b ? a : b) + 1];
        across[s] = RAVAC_NO_MATCH;
    }
    for (lo = 0; lo < nv; ++lo) first[lo + 1] += first[lo];
    memcpy(mark, first, (size_t)nv * sizeof *mark); /* fill cursors */
    for (s = 0; s < count; ++s) {
        uint32_t a = tri[s], b = tri[s % 3 == 2 ? s - 2 : s + 1];
        by_lo[mark[a < b ? a : b]++] = (uint32_t)s;
    }
    memset(mark, 0, (size_t)nv * sizeof *mark);
    for (lo = 0; lo < nv; ++lo) { /* an edge of exactly two half-edges joins their triangles */
        for (i = first[lo]; i < first[lo + 1]; ++i) {
            uint32_t x = by_lo[i], a = tri[x], b = tri[x % 3 == 2 ? x - 2 : x + 1];
            uint32_t hi = a < b ? b : a;
            if (mark[hi] != lo + 1) mark[hi] = lo + 1, times[hi] = 0, found[hi] = x;
            ++times[hi];
        }
        for (i = first[lo]; i < first[lo + 1]; ++i) {
            uint32_t x = by_lo[i], a = tri[x], b = tri[x % 3 == 2 ? x - 2 : x + 1];
            uint32_t hi = a < b ? b : a, y = found[hi];
            if (times[hi] != 2 || y == x) continue; /* a boundary or a non-manifold edge */
            across[x] = y / 3;
            across[y] = x / 3;
            same[x] = same[y] = (a < b) == (tri[y] < tri[y % 3 == 2 ? y - 2 : y + 1]);
        }
    }
    memset(seen, 0, n);
    for (t = 0; t < n; ++t) {
        if (seen[t]) continue;
        begin = end = 0;
        flip[t] = 0;
        seen[t] = 1;
        queue[end++] = t;
        for (flipped = 0; begin < end; ++begin) {
            u = queue[begin];
            flipped += flip[u];
            for (k = 0; k < 3; ++k) {
                uint32_t v = across[3 * (size_t)u + k];
                if (v == RAVAC_NO_MATCH || seen[v]) continue;
                flip[v] = (unsigned char)(flip[u] ^ same[3 * (size_t)u + k]);
                seen[v] = 1;
                queue[end++] = v;
            }
        }
        if (2 * flipped > end)
            for (i = 0; i < end; ++i) flip[queue[i]] ^= 1;
    }
    ravac__free(scratch, seen);
    ravac__free(scratch, queue);
    ravac__free(scratch, same);
    ravac__free(scratch, across);
    ravac__free(scratch, found);
    ravac__free(scratch, times);
    ravac__free(scratch, mark);
    ravac__free(scratch, by_lo);
    ravac__free(scratch, first);
    return RAVAC_OK;
}

/* Area-weighted vertex normals (unit, or zero where undefined) of the triangles wound as
   flip says (NULL: as given), each component turned outward: its signed volume about its
   centroid is made positive, so that a mesh wound clockwise throughout gets the same
   normals as one wound counterclockwise. work holds 5 doubles per component. */
static void ravac__vertex_normals(const ravac__mesh *m, const unsigned char *flip, float *normal,
                                  double *work)
{
    uint32_t t, v;
    int k, l;
    memset(normal, 0, (size_t)m->vertex_count * 3 * sizeof *normal);
    memset(work, 0, (size_t)m->component_count * 5 * sizeof *work);
    for (v = 0; v < m->vertex_count; ++v) { /* centroids: sum of positions, count */
        double *w = work + 5 * (size_t)m->component[v];
        for (k = 0; k < 3; ++k) w[k] += m->positions[3 * (size_t)v + k];
        w[3] += 1.0;
    }
    for (t = 0; t < m->triangle_count; ++t) {
        const uint32_t *tri = m->triangles + 3 * (size_t)t;
        const float *a = m->positions + 3 * (size_t)tri[0];
        double n[3], *o = work + 5 * (size_t)m->component[tri[0]];
        ravac__triangle_cross(a, m->positions + 3 * (size_t)tri[1], m->positions + 3 * (size_t)tri[2], n);
        if (flip && flip[t])
            for (k = 0; k < 3; ++k) n[k] = -n[k];
        for (k = 0; k < 3; ++k) o[4] += ((double)a[k] - o[k] / o[3]) * n[k]; /* 6 x volume */
        for (l = 0; l < 3; ++l)
            for (k = 0; k < 3; ++k) normal[3 * (size_t)tri[l] + k] += (float)n[k];
    }
    for (v = 0; v < m->vertex_count; ++v) {
        float *n = normal + 3 * (size_t)v;
        double len = sqrt((double)n[0] * n[0] + (double)n[1] * n[1] + (double)n[2] * n[2]), f;
        if (!(len > 0.0) || len == INFINITY) {
            n[0] = n[1] = n[2] = 0.0f;
            continue;
        }
        f = (work[5 * (size_t)m->component[v] + 4] < 0.0 ? -1.0 : 1.0) / len;
        for (k = 0; k < 3; ++k) n[k] = (float)(n[k] * f);
    }
}

/* ravac__vertex_normals of the consistently wound triangles (ravac__consistent_winding) into
   a new array from pool (3 floats per vertex); NULL when out of memory. */
static float *ravac__outward_normals(const ravac__mesh *m, ravac__pool *pool)
{
    float *normal = RAVAC__ALLOC(pool, float, 3 * (size_t)m->vertex_count);
    double *work = RAVAC__ALLOC(pool, double, 5 * (size_t)m->component_count);
    unsigned char *flip = RAVAC__ALLOC(pool, unsigned char, (size_t)m->triangle_count + 1);
    int ok = normal && work && flip && ravac__consistent_winding(m, flip, pool) == RAVAC_OK;
    if (ok) ravac__vertex_normals(m, flip, normal, work);
    ravac__free(pool, flip);
    ravac__free(pool, work);
    return ok ? normal : NULL;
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
            if (!ravac__finite(p[k]) || p[k] > RAVAC_MAX_COORDINATE || p[k] < -RAVAC_MAX_COORDINATE)
                return RAVAC_ERROR_INVALID_MESH;
            if (p[k] == 0.0f) p[k] = 0.0f; /* -0 -> +0 */
            memcpy(&keys[i].bits[k], &p[k], sizeof(float));
        }
        keys[i].vertex = i;
    }
    if (ravac__sort(keys, n, sizeof *keys, ravac__weld_compare, scratch) != RAVAC_OK)
        return RAVAC_ERROR_OUT_OF_MEMORY;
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
    if (ravac__sort(keys, n, sizeof *keys, ravac__triangle_compare, scratch) != RAVAC_OK)
        return RAVAC_ERROR_OUT_OF_MEMORY;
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
    m->boundary = RAVAC__ALLOC(pool, unsigned char, m->vertex_count);
    if (!m->triangles || !m->vertex_areas || !m->boundary) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(m->boundary, 0, m->vertex_count);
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

static int ravac__u32_compare(const void *pa, const void *pb)
{
    uint32_t a = *(const uint32_t *)pa, b = *(const uint32_t *)pb;
    return a < b ? -1 : (a > b);
}

/* Ascending, in place: insertion sort for the short rows of a mesh graph, ravac__sort for
   the row of a vertex with many triangles (a fan's centre), which insertion sort would take
   quadratic time over. OUT_OF_MEMORY only for such a row. */
static ravac_status ravac__sort_u32(uint32_t *a, size_t n, ravac__pool *scratch)
{
    size_t i, j;
    if (n > 32) return ravac__sort(a, n, sizeof *a, ravac__u32_compare, scratch);
    for (i = 1; i < n; ++i) {
        uint32_t x = a[i];
        for (j = i; j > 0 && a[j - 1] > x; --j) a[j] = a[j - 1];
        a[j] = x;
    }
    return RAVAC_OK;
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
    /* sort and deduplicate each row in place, compacting to the front; a neighbour listed
       once shares a single triangle with i: i is on the boundary */
    for (i = 0; i < n; ++i) {
        uint32_t begin = offsets[i], end = offsets[i + 1], j, row = write;
        if (ravac__sort_u32(targets + begin, end - begin, scratch) != RAVAC_OK)
            return RAVAC_ERROR_OUT_OF_MEMORY;
        for (j = begin; j < end; ++j) {
            if (j == begin || targets[j] != targets[j - 1]) targets[write++] = targets[j];
            if ((j == begin || targets[j] != targets[j - 1]) && (j + 1 == end || targets[j + 1] != targets[j]))
                m->boundary[i] = 1;
        }
        offsets[i] = row;
    }
    offsets[n] = write;
    ravac__free(scratch, fill);
    *out_offsets = offsets;
    *out_targets = targets;
    return RAVAC_OK;
}

/* Slots of the bucket queue's circular window (see ravac__bucket_run); a power of two. */
#define RAVAC__BUCKETS 1024u

/* The bucket width of g's queue: the shortest positive weight, but at least 1/16 of the mean
   (a few tiny edges would otherwise make most buckets empty) and at least 1/(RAVAC__BUCKETS -
   3) of the longest (every tentative distance then lies within the window). 0 (the heap
   only) for a graph without a positive weight, or where that width would exceed the mean
   (a few edges over 1000 times the mean): wide buckets hold many vertices, which may then be
   scanned many times. */
static void ravac__graph_buckets(ravac__graph *g)
{
    size_t j, count = g->offsets[g->vertex_count];
    double lo = INFINITY, hi = 0.0, sum = 0.0, mean, width;
    for (j = 0; j < count; ++j) {
        double x = g->weights[j];
        sum += x;
        if (x > hi) hi = x;
        if (x > 0.0 && x < lo) lo = x;
    }
    g->bucket_width = 0.0;
    if (!(hi > 0.0)) return;
    mean = sum / (double)count;
    width = lo > mean / 16.0 ? lo : mean / 16.0;
    if (width < hi / (double)(RAVAC__BUCKETS - 3)) width = hi / (double)(RAVAC__BUCKETS - 3);
    if (width <= mean) g->bucket_width = width;
}

/* The 2-ring chords through a vertex of more mesh neighbours than this are left out: the
   chords through a vertex of degree d are d^2, and a fan's centre (a cone's apex, a CAD
   disc) would make the graph and every Dijkstra run quadratic in the mesh. Measured (a
   double cone of N ring vertices, ravac_shape_create, one thread): N = 2000 / 8000 / 32000
   took 0.71 / 11.7 / 211 s before, almost all of it Dijkstra. The meshes of the corpus have
   at most 22 neighbours per vertex, so nothing changes for them. */
#ifndef RAVAC__CHORD_DEGREE
#define RAVAC__CHORD_DEGREE 64u
#endif

/* Edges plus (unless edges_only) chords to the 2-ring, weighted by Euclidean length: u's
   chords are the neighbours of its neighbours v, through every v of at most
   RAVAC__CHORD_DEGREE neighbours. With chords, the edge rows are packed again on their own
   (see ravac__edge_rows). */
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
                if (eoff[v + 1] - eoff[v] > RAVAC__CHORD_DEGREE) continue; /* a hub */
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
    ravac__graph_buckets(g);
    g->edge_offsets = g->edge_targets = NULL;
    g->edge_weights = NULL;
    if (!edges_only) {
        size_t edges = eoff[n];
        g->edge_offsets = RAVAC__ALLOC(pool, uint32_t, (size_t)n + 1);
        g->edge_targets = RAVAC__ALLOC(pool, uint32_t, edges + 1);
        g->edge_weights = RAVAC__ALLOC(pool, float, edges + 1);
        if (!g->edge_offsets || !g->edge_targets || !g->edge_weights)
            return RAVAC_ERROR_OUT_OF_MEMORY;
        for (u = 0, write = 0; u < n; ++u) {
            uint32_t j;
            g->edge_offsets[u] = (uint32_t)write;
            for (j = g->offsets[u]; j < g->edge_end[u]; ++j, ++write) {
                g->edge_targets[write] = g->targets[j];
                g->edge_weights[write] = g->weights[j];
            }
        }
        g->edge_offsets[n] = (uint32_t)write;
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
    float *farthest_d = RAVAC__ALLOC(scratch, float, m->component_count);
    if (!seed || !sum || !farthest_d) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (c = 0; c < m->component_count * 4; ++c) sum[c] = 0.0;
    for (v = 0; v < m->vertex_count; ++v) {
        double a = m->vertex_areas[v];
        c = m->component[v];
        for (k = 0; k < 3; ++k) sum[4 * c + k] += a * m->positions[3 * (size_t)v + k];
        sum[4 * c + 3] += a;
    }
    for (c = 0; c < m->component_count; ++c) {
        farthest_d[c] = -1.0f;
        seed[c] = RAVAC_NO_MATCH;
    }
    for (v = 0; v < m->vertex_count; ++v) {
        float centre[3], d;
        c = m->component[v];
        for (k = 0; k < 3; ++k)
            centre[k] = (float)(sum[4 * c + 3] > 0.0 ? sum[4 * c + k] / sum[4 * c + 3] : 0.0);
        d = ravac__distance3(centre, m->positions + 3 * (size_t)v);
        if (d > farthest_d[c] || seed[c] == RAVAC_NO_MATCH) { /* a NaN distance still gives a seed */
            farthest_d[c] = d > farthest_d[c] ? d : farthest_d[c];
            seed[c] = v;
        }
    }
    ravac__free(scratch, farthest_d);
    ravac__free(scratch, sum);
    return RAVAC_OK;
}

/* >>geodesic =========================================================================== */

/* SSE2 (every x86-64 compiler; 32-bit x86 when enabled): the bucket queue tests four
   neighbours at a time, with the same float sums and comparisons as plain C, so the same
   bits (tests/check_sse.c compares the two builds); so does the assignment solver's scan
   (RAVAC__SSE2_SAP, below). Measured (build/bench-geodesic, SCAPE
   mesh000, medians): a full field on the chord graph 0.652 -> 0.557 ms, on the edges alone
   unchanged (rows of about six); creating a SCAPE shape 0.12 -> 0.10 s. Define RAVAC__SSE2 0
   to keep to plain C. */
#ifndef RAVAC__SSE2
#if defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2)
#define RAVAC__SSE2 1
#else
#define RAVAC__SSE2 0
#endif
#endif
#if RAVAC__SSE2
#include <emmintrin.h>
#endif
/* The assignment solver's scan with SSE2 as well, where a size_t is 64 bits (its path
   selects work on 64-bit lanes); see ravac__sap_scan. */
#if RAVAC__SSE2 && defined(SIZE_MAX) && SIZE_MAX == 0xFFFFFFFFFFFFFFFFu
#define RAVAC__SSE2_SAP 1
#else
#define RAVAC__SSE2_SAP 0
#endif

/* A hint to fetch the cache line at p (GCC and Clang; elsewhere nothing). */
#if defined(__GNUC__) || defined(__clang__)
#define RAVAC__PREFETCH(p) __builtin_prefetch(p)
#else
#define RAVAC__PREFETCH(p) ((void)0)
#endif

#define RAVAC__UNSEEN 0xFFFFFFFFu
#define RAVAC__POPPED 0xFFFFFFFEu
#define RAVAC__QUEUED 0xFFFFFFFDu /* in a bucket (the bucket queue) */

typedef struct ravac__heap_item {
    float key;
    uint32_t vertex;
} ravac__heap_item;

/* A cell of a workspace's queue: an entry of the heap, or in the bucket queue the links of a
   vertex (cells 0 .. n) or of a bucket's sentinel (cells n ..). A run uses one kind only,
   and writes every cell it reads. */
typedef union ravac__queue_cell {
    ravac__heap_item item;
    struct {
        uint32_t next, prev;
    } link;
} ravac__queue_cell;

/* Dijkstra workspace: allocated once, reused for any number of runs. After a run, the
   vertices it reached are listed in touched[0..touched_count). Between runs every bucket
   is empty (its sentinel links to itself). */
typedef struct ravac__dijkstra {
    ravac__queue_cell *heap; /* 4-ary min-heap (n cells), or the bucket queue's links */
    uint32_t size;           /* the heap's */
    uint32_t vertex_count;
    uint32_t *slot;          /* per vertex: heap index, RAVAC__UNSEEN, RAVAC__POPPED, or
                                RAVAC__QUEUED */
    uint32_t *touched;
    uint32_t touched_count;
} ravac__dijkstra;

static ravac_status ravac__dijkstra_init(ravac__dijkstra *w, uint32_t n, ravac__pool *pool)
{
    uint32_t i;
    w->heap = RAVAC__ALLOC(pool, ravac__queue_cell, (size_t)n + RAVAC__BUCKETS);
    w->slot = RAVAC__ALLOC(pool, uint32_t, n);
    w->touched = RAVAC__ALLOC(pool, uint32_t, n);
    if (!w->heap || !w->slot || !w->touched) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < n; ++i) w->slot[i] = RAVAC__UNSEEN;
    for (i = 0; i < RAVAC__BUCKETS; ++i) w->heap[n + i].link.next = w->heap[n + i].link.prev = n + i;
    w->size = 0;
    w->vertex_count = n;
    w->touched_count = 0;
    return RAVAC_OK;
}

static void ravac__heap_up(ravac__dijkstra *w, uint32_t i, ravac__heap_item item)
{
    while (i > 0) {
        uint32_t parent = (i - 1) >> 2;
        if (w->heap[parent].item.key <= item.key) break;
        w->heap[i].item = w->heap[parent].item;
        w->slot[w->heap[i].item.vertex] = i;
        i = parent;
    }
    w->heap[i].item = item;
    w->slot[item.vertex] = i;
}

static ravac__heap_item ravac__heap_pop(ravac__dijkstra *w)
{
    ravac__heap_item top = w->heap[0].item, last = w->heap[--w->size].item;
    uint32_t i = 0, n = w->size;
    w->slot[top.vertex] = RAVAC__POPPED;
    if (n == 0) return top;
    for (;;) {
        uint32_t c = 4 * i + 1, best, k;
        if (c >= n) break;
        if (c + 4 <= n) {
            /* four children: a tournament, the earliest least winning as in the loop below,
               in integer arithmetic (compilers branch on ?:, and these branches mispredict;
               measured with the prefetch of ravac__dijkstra_run, medians of 7 runs on SCAPE
               mesh000 -> mesh001: sampling 0.66 -> 0.61 s, voting 0.38 -> 0.35 s) */
            const ravac__queue_cell *h = w->heap;
            uint32_t b01 = c + (uint32_t)(h[c + 1].item.key < h[c].item.key);
            uint32_t b23 = c + 2 + (uint32_t)(h[c + 3].item.key < h[c + 2].item.key);
            best = b01 ^ ((b01 ^ b23) & (0u - (uint32_t)(h[b23].item.key < h[b01].item.key)));
        } else {
            best = c;
            for (k = c + 1; k < n; ++k)
                if (w->heap[k].item.key < w->heap[best].item.key) best = k;
        }
        if (w->heap[best].item.key >= last.key) break;
        w->heap[i].item = w->heap[best].item;
        w->slot[w->heap[i].item.vertex] = i;
        i = best;
    }
    w->heap[i].item = last;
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

/* Prefetches vertex v's row (ends: the graph's row ends, edges or chords): the row of the
   next vertex to settle is fetched while the current one is scanned. */
static void ravac__prefetch_row(const ravac__graph *g, const uint32_t *ends, uint32_t v)
{
    uint32_t first = g->offsets[v], last = ends[v];
    RAVAC__PREFETCH(g->targets + first);
    RAVAC__PREFETCH(g->weights + first);
    if (last > first + 8) { /* a long row (chords) may span two lines */
        RAVAC__PREFETCH(g->targets + last - 1);
        RAVAC__PREFETCH(g->weights + last - 1);
    }
}

/* The heap's run of ravac__dijkstra_run: exact Dijkstra, with an early stop. */
static void ravac__heap_run(const ravac__graph *g, ravac__dijkstra *w, float *dist,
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
        if (w->size) ravac__prefetch_row(g, ends, w->heap[0].item.vertex);
        for (j = offsets[top.vertex]; j < end; ++j) {
            uint32_t v = g->targets[j];
            float d = top.key + g->weights[j];
            if (d < dist[v] && d <= radius) ravac__relax(w, dist, v, d);
        }
    }
}

/* The index of the lowest set bit of x (not 0). */
static uint32_t ravac__lowest_bit(uint32_t x)
{
#if defined(__GNUC__) || defined(__clang__)
    return (uint32_t)__builtin_ctz(x);
#else
    uint32_t i = 0;
    while (!(x & 1u)) x >>= 1, ++i;
    return i;
#endif
}

/* Puts v (not in a bucket) last in the bucket of distance d. */
static void ravac__bucket_push(ravac__dijkstra *w, double inverse_width, uint32_t v, float d)
{
    ravac__queue_cell *q = w->heap;
    uint32_t head = w->vertex_count + (uint32_t)((uint64_t)((double)d * inverse_width) &
                                                 (RAVAC__BUCKETS - 1u));
    uint32_t tail = q[head].link.prev;
    q[v].link.next = head;
    q[v].link.prev = tail;
    q[tail].link.next = v;
    q[head].link.prev = v;
    w->slot[v] = RAVAC__QUEUED;
}

static void ravac__bucket_remove(ravac__queue_cell *q, uint32_t v)
{
    uint32_t before = q[v].link.prev, after = q[v].link.next;
    q[before].link.next = after;
    q[after].link.prev = before;
}

/* The bucket queue's run of ravac__dijkstra_run. Buckets of g->bucket_width, emptied in
   order of distance, first in first out; a circular window of RAVAC__BUCKETS holds every
   tentative distance (the width is at least the longest weight / (RAVAC__BUCKETS - 3)). A
   vertex whose distance falls after it was scanned (only by a weight shorter than a bucket)
   is queued and scanned again, so every distance ends as the least over the paths of their
   summed weights, added from the source in float as the heap adds them: the same bits as
   the heap's run, in another order. */
static void ravac__bucket_run(const ravac__graph *g, ravac__dijkstra *w, float *dist,
                              const uint32_t *sources, size_t source_count, float radius,
                              int edges_only)
{
    size_t i, queued = 0;
    const uint32_t *offsets = g->offsets, *ends = edges_only ? g->edge_end : g->offsets + 1;
    const uint32_t n = w->vertex_count; /* the sentinels follow the workspace's vertices */
    const double inverse = 1.0 / g->bucket_width;
    ravac__queue_cell *q = w->heap;
    uint64_t bucket = 0; /* the one being emptied, counted from distance 0 */
    for (i = 0; i < source_count; ++i) {
        uint32_t v = sources[i];
        if (!(dist[v] > 0.0f)) continue;
        if (w->slot[v] == RAVAC__UNSEEN) w->touched[w->touched_count++] = v;
        dist[v] = 0.0f;
        ravac__bucket_push(w, inverse, v, 0.0f);
        ++queued;
    }
    while (queued) {
        uint32_t head = n + (uint32_t)(bucket & (RAVAC__BUCKETS - 1u)), u = q[head].link.next, j,
                 end, next;
        float du;
        if (u == head) {
            ++bucket;
            continue;
        }
        ravac__bucket_remove(q, u);
        --queued;
        w->slot[u] = RAVAC__POPPED;
        next = q[head].link.next;
        if (next != head) ravac__prefetch_row(g, ends, next);
        du = dist[u];
        for (j = offsets[u], end = ends[u]; j < end; j += 32) {
            /* which of (up to) 32 neighbours get nearer, without a branch per neighbour
               (they mispredict); a row lists each neighbour once */
            uint32_t k = 0, chunk = end - j < 32 ? end - j : 32, lower = 0;
#if RAVAC__SSE2
            { /* four at a time: the same float sums and comparisons */
                const __m128 vdu = _mm_set1_ps(du), vradius = _mm_set1_ps(radius);
                const uint32_t *t = g->targets + j;
                for (; k + 4 <= chunk; k += 4) {
                    __m128 d = _mm_add_ps(vdu, _mm_loadu_ps(g->weights + j + k));
                    __m128 now = _mm_set_ps(dist[t[k + 3]], dist[t[k + 2]], dist[t[k + 1]], dist[t[k]]);
                    __m128 m = _mm_and_ps(_mm_cmplt_ps(d, now), _mm_cmple_ps(d, vradius));
                    lower |= (uint32_t)_mm_movemask_ps(m) << k;
                }
            }
#endif
            for (; k < chunk; ++k) {
                float d = du + g->weights[j + k];
                lower |= ((uint32_t)(d < dist[g->targets[j + k]]) & (uint32_t)(d <= radius)) << k;
            }
            while (lower) {
                uint32_t bit = ravac__lowest_bit(lower), v = g->targets[j + bit], state;
                lower &= lower - 1u;
                state = w->slot[v];
                if (state == RAVAC__UNSEEN) w->touched[w->touched_count++] = v;
                if (state == RAVAC__QUEUED) ravac__bucket_remove(q, v);
                else ++queued;
                dist[v] = du + g->weights[j + bit];
                ravac__bucket_push(w, inverse, v, dist[v]);
            }
        }
    }
}

/* g's edges alone: g, or with chords a view of g whose rows offsets[v] .. edge_end[v] are
   its packed edge rows (in view). The same neighbours in the same order at the same
   weights, in a third of the memory: a run or a descent along the edges reads fewer cache
   lines. Measured (ravac-bench --limit 1, medians of 9 and 5 runs alternating with the build
   before): SCAPE mesh000 -> mesh001 voting 0.120 -> 0.106 s, dense + vertex map 0.118 ->
   0.112 s; tosca-hires horse0 -> horse5 voting 0.62 -> 0.56 s, dense + vertex map 0.59 ->
   0.55 s; the same bits. */
static const ravac__graph *ravac__edge_rows(const ravac__graph *g, ravac__graph *view)
{
    if (!g->edge_offsets) return g;
    *view = *g;
    view->offsets = g->edge_offsets, view->edge_end = g->edge_offsets + 1;
    view->targets = g->edge_targets, view->weights = g->edge_weights;
    view->edge_offsets = NULL;
    return view;
}

/* Multi-source Dijkstra into dist (which must hold INFINITY at every vertex the run may
   reach, e.g. after ravac__dijkstra_clear). Vertices farther than radius stay INFINITY and
   are never queued. Edges only, or edges and chords. The run ends early once vertex stop
   (RAVAC_NO_MATCH: none) is settled; dist[stop] is then exact, the rest tentative.
   Without a stop, the bucket queue (ravac__bucket_run); with one, or on a graph without a
   positive weight, the heap. Both give the same distances and reach the same vertices;
   only the order of touched differs, which no caller reads.
   The row of the next vertex to settle is prefetched while this one is scanned: the 2-ring
   graph of a 12.5K-vertex mesh (about 2 MB) does not fit in L2, and the first load of a
   row was the hottest instruction of a run (perf). Measured with the heap (medians of 7
   alternating runs of ravac-match, SCAPE mesh000 -> mesh001, with the machine busy):
   sampling 1.21 -> 0.69 s, voting 0.59 -> 0.44 s; with the branchless heap
   (ravac__heap_pop) too, see the README's "Limits and complexity". */
static void ravac__dijkstra_run(const ravac__graph *g, ravac__dijkstra *w, float *dist,
                                const uint32_t *sources, size_t source_count, float radius,
                                int edges_only, uint32_t stop)
{
    ravac__graph view;
    if (edges_only) g = ravac__edge_rows(g, &view);
    if (stop == RAVAC_NO_MATCH && g->bucket_width > 0.0)
        ravac__bucket_run(g, w, dist, sources, source_count, radius, edges_only);
    else
        ravac__heap_run(g, w, dist, sources, source_count, radius, edges_only, stop);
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

/* The distances from m's boundary vertices (holes, cuts) up to reach into out, INFINITY
   beyond, along the mesh edges; list: room for vertex_count entries. Returns how many
   boundary vertices there are (0: out is all INFINITY). */
static uint32_t ravac__boundary_field(const ravac__mesh *m, ravac__dijkstra *w, uint32_t *list,
                                      float *out, float reach)
{
    uint32_t v, count = 0;
    for (v = 0; v < m->vertex_count; ++v)
        if (m->boundary[v]) list[count++] = v;
    ravac__fill(out, m->vertex_count, INFINITY);
    if (count) {
        ravac__dijkstra_run(&m->graph, w, out, list, count, reach, 1, RAVAC_NO_MATCH);
        ravac__dijkstra_clear(w, NULL);
    }
    return count;
}

/* The farthest reached vertex of a field (lowest index on ties) and its distance. */
static uint32_t ravac__farthest(const float *dist, uint32_t n, float *out_distance)
{
    uint32_t i, best = 0;
    float farthest_d = -1.0f;
    for (i = 0; i < n; ++i)
        if (dist[i] != INFINITY && dist[i] > farthest_d) {
            farthest_d = dist[i];
            best = i;
        }
    *out_distance = farthest_d;
    return best;
}

/* g_max: double sweeps (three) from the seed of the largest component. */
static float ravac__diameter(const ravac__mesh *m, ravac__dijkstra *w, float *dist,
                             int edges_only)
{
    uint32_t v = m->seed[m->largest_component];
    float best = 0.0f, farthest_d;
    int sweep;
    for (sweep = 0; sweep < 3; ++sweep) {
        ravac__geodesic_field(&m->graph, w, dist, &v, 1, edges_only);
        v = ravac__farthest(dist, m->vertex_count, &farthest_d);
        if (farthest_d > best) best = farthest_d;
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

/* Eigenvalues of a symmetric 3x3 matrix (Jacobi rotations), any order. The rotations
   depend on ratios of entries only and the sweeps end only at an exact zero off-diagonal
   (or after 32), so that scaling a by a power of two scales the result exactly: an
   absolute tolerance (it was 1e-30 on the squared off-diagonal) stopped at once on shapes
   of coordinates below about 1e-11 and changed their matches. */
static void ravac__eigen3(double a[3][3], double *out)
{
    int sweep, p, q, k;
    for (sweep = 0; sweep < 32; ++sweep) {
        if (a[0][1] == 0.0 && a[0][2] == 0.0 && a[1][2] == 0.0) break;
        for (p = 0; p < 2; ++p)
            for (q = p + 1; q < 3; ++q) {
                double theta, t, c, s;
                if (a[p][q] == 0.0) continue;
                theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                s = t * c;
                for (k = 0; k < 3; ++k) { /* A <- J^T A J */
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (k = 0; k < 3; ++k) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
    }
    for (k = 0; k < 3; ++k) out[k] = a[k][k];
}

/* Relative residual of the best y ~ s R x + t with R a proper rotation, in [0, 1]: the
   singular values of the cross-covariance H give it without a full SVD (Kabsch, Umeyama).
   *mirrored (may be NULL) gets the residual of the best fit with a reflection instead. */
static double ravac__fits(const double *x, const double *y, uint32_t n, double *mirrored)
{
    double cx[3] = {0, 0, 0}, cy[3] = {0, 0, 0}, H[3][3], A[3][3], ev[3], sx = 0, sy = 0, det, fit;
    double sv[3], t;
    uint32_t i;
    int r, c, k;
    if (mirrored) *mirrored = 1.0;
    for (i = 0; i < n; ++i)
        for (k = 0; k < 3; ++k) {
            cx[k] += x[3 * i + k] / n;
            cy[k] += y[3 * i + k] / n;
        }
    memset(H, 0, sizeof H);
    for (i = 0; i < n; ++i)
        for (r = 0; r < 3; ++r) {
            double xr = x[3 * i + r] - cx[r];
            sx += xr * xr;
            sy += (y[3 * i + r] - cy[r]) * (y[3 * i + r] - cy[r]);
            for (c = 0; c < 3; ++c) H[r][c] += xr * (y[3 * i + c] - cy[c]);
        }
    if (!(sx > 0.0) || !(sy > 0.0)) return 1.0;
    for (r = 0; r < 3; ++r)
        for (c = 0; c < 3; ++c) A[r][c] = H[0][r] * H[0][c] + H[1][r] * H[1][c] + H[2][r] * H[2][c];
    ravac__eigen3(A, ev);
    for (k = 0; k < 3; ++k) sv[k] = ev[k] > 0.0 ? sqrt(ev[k]) : 0.0;
    for (r = 0; r < 3; ++r) /* descending */
        for (c = r + 1; c < 3; ++c)
            if (sv[c] > sv[r]) { t = sv[r]; sv[r] = sv[c]; sv[c] = t; }
    det = H[0][0] * (H[1][1] * H[2][2] - H[1][2] * H[2][1]) -
          H[0][1] * (H[1][0] * H[2][2] - H[1][2] * H[2][0]) +
          H[0][2] * (H[1][0] * H[2][1] - H[1][1] * H[2][0]);
    fit = sv[0] + sv[1] + (det < 0.0 ? -sv[2] : sv[2]);
    t = 1.0 - fit * fit / (sx * sy);
    if (mirrored) { /* the best fit with a reflection */
        double m = sv[0] + sv[1] + (det < 0.0 ? sv[2] : -sv[2]), u = 1.0 - m * m / (sx * sy);
        *mirrored = u < 0.0 ? 0.0 : u;
    }
    return t < 0.0 ? 0.0 : t;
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
    float *c;               /* rows x cols as given; INFINITY where forbidden */
    double lo;              /* the least allowed cost: c - lo >= 0 is the cost solved */
    int dummies;            /* some entry is forbidden: rows may stay unmatched */
    double big;
    double *u, *v, *shortest; /* v, shortest: cols + rows (real then dummy columns) */
    size_t *path, *col4row, *row4col, *remaining, *dummy_remaining;
    double *rem_v, *rem_shortest; /* v and shortest of remaining[k] at k, during a search */
    size_t *rem_path;
    unsigned char *row_seen, *col_done, *row_free, *col_free;
    size_t n_small, large;    /* capacity */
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

/* Relaxes the real columns still remaining from row i, and finds the closest of them as
   ravac__sap_closest does: *lowest, *best, *best_list = 0 (the caller starts a scan from
   lowest INFINITY, best none). The remaining columns' v, shortest and path are kept in
   their list's order (rem_*), so that only the costs are gathered. Two passes, the same
   choice as one sequential pass: the relaxation and a minimum over two interleaved lanes,
   with selects instead of branches (which column improves is unpredictable); then the
   winner among the columns at that minimum: the last free one, else the first. With
   RAVAC__SSE2_SAP the first pass takes two columns at a time, the two lanes of the minimum
   in SSE2's two doubles, and the second tests two at a time for the minimum: the same
   sums, comparisons and choices (tests/check_sse.c). Measured (medians of 7 runs
   alternating with the build before): build/bench-assign's uniform 500 x 500 problems 6.5
   -> 4.8 ms with the first pass, 4.05 ms with both; ravac-match tosca-lowres centaur0 ->
   horse0, where the assignments were half of the time, voting 0.86 -> 0.69 s and dense map
   0.64 -> 0.43 s with the first, the whole match 1.46 -> 1.42 s with the second; the same
   bits on every corpus set measured. */
static void ravac__sap_scan(ravac__sap *s, size_t i, size_t nrem, double min_value,
                            double *lowest, size_t *best, size_t *best_list)
{
    /* local copies: the stores below cannot then make the compiler reload s's members */
    const float *row = s->c + i * s->cols;
    const double *v = s->rem_v, lo = s->lo;
    const size_t *remaining = s->remaining, *row4col = s->row4col;
    double *shortest = s->rem_shortest;
    size_t *path = s->rem_path;
    double base = min_value - s->u[i], low = INFINITY, low1 = INFINITY;
    size_t k = 0, first = RAVAC__NONE, last_free = RAVAC__NONE;
#if RAVAC__SSE2_SAP
    { /* two columns at a time, lane 0 the even ones and lane 1 the odd: the same double
         sums, comparisons and minima (_mm_min_pd(a, b) is a < b ? a : b) */
        const __m128d vbase = _mm_set1_pd(base), vlo = _mm_set1_pd(lo);
        const __m128i vi = _mm_set1_epi64x((long long)i);
        __m128d vlow = _mm_set1_pd(INFINITY);
        for (; k + 2 <= nrem; k += 2) {
            __m128d c = _mm_set_pd((double)row[remaining[k + 1]], (double)row[remaining[k]]);
            __m128d r = _mm_sub_pd(_mm_add_pd(vbase, _mm_sub_pd(c, vlo)), _mm_loadu_pd(v + k));
            __m128d d = _mm_loadu_pd(shortest + k);
            __m128i keep = _mm_castpd_si128(_mm_cmple_pd(d, r));
            __m128i p = _mm_loadu_si128((const __m128i *)(const void *)(path + k));
            p = _mm_or_si128(_mm_and_si128(p, keep), _mm_andnot_si128(keep, vi));
            _mm_storeu_si128((__m128i *)(void *)(path + k), p);
            d = _mm_min_pd(r, d);
            _mm_storeu_pd(shortest + k, d);
            vlow = _mm_min_pd(d, vlow);
        }
        low = _mm_cvtsd_f64(vlow);
        low1 = _mm_cvtsd_f64(_mm_unpackhi_pd(vlow, vlow));
    }
#endif
    for (; k < nrem; ++k) {
        size_t keep;
        double r = base + ((double)row[remaining[k]] - lo) - v[k], d = shortest[k];
        keep = (size_t)0 - (size_t)(d <= r); /* all ones: no improvement */
        path[k] = (path[k] & keep) | (i & ~keep);
        d = r < d ? r : d;
        shortest[k] = d;
        if (k & 1) low1 = d < low1 ? d : low1;
        else low = d < low ? d : low;
    }
    if (low1 < low) low = low1;
    if (low == INFINITY) return;
    k = 0;
#if RAVAC__SSE2_SAP
    { /* the columns at the minimum, two tested at a time */
        const __m128d vlow = _mm_set1_pd(low);
        for (; k + 2 <= nrem; k += 2) {
            int at = _mm_movemask_pd(_mm_cmpeq_pd(_mm_loadu_pd(shortest + k), vlow));
            if (at & 1) {
                if (first == RAVAC__NONE) first = k;
                if (row4col[remaining[k]] == RAVAC__NONE) last_free = k;
            }
            if (at & 2) {
                if (first == RAVAC__NONE) first = k + 1;
                if (row4col[remaining[k + 1]] == RAVAC__NONE) last_free = k + 1;
            }
        }
    }
#endif
    for (; k < nrem; ++k) {
        if (shortest[k] != low) continue;
        if (first == RAVAC__NONE) first = k;
        if (row4col[remaining[k]] == RAVAC__NONE) last_free = k;
    }
    *lowest = low;
    *best = last_free != RAVAC__NONE ? last_free : first;
    *best_list = 0;
}

/* One shortest augmenting path from free row start; returns 0 if none exists. Row i's
   private dummy column (cols + i, cost BIG) joins the candidates when row i is scanned. */
static int ravac__sap_augment(ravac__sap *s, size_t start)
{
    size_t nrem = 0, ndum = 0, k, i = start, sink = RAVAC__NONE, j, ncols = s->cols;
    double min_value = 0.0;
    for (j = 0; j < ncols; ++j)
        if (s->col_free[j]) {
            s->remaining[nrem] = j;
            s->rem_v[nrem] = s->v[j];
            s->rem_shortest[nrem] = INFINITY;
            s->rem_path[nrem++] = RAVAC__NONE;
        }
    while (sink == RAVAC__NONE) {
        double lowest = INFINITY;
        size_t best = RAVAC__NONE, in_dummies = 0;
        s->row_seen[i] = 1;
        ravac__sap_scan(s, i, nrem, min_value, &lowest, &best, &in_dummies);
        if (s->dummies) {
            j = ncols + i;
            s->shortest[j] = min_value + s->big - s->u[i] - s->v[j];
            s->path[j] = i;
            s->dummy_remaining[ndum++] = j;
        }
        ravac__sap_closest(s, s->dummy_remaining, ndum, &lowest, &best, &in_dummies);
        if (best == RAVAC__NONE) return 0;
        if (in_dummies) {
            j = s->dummy_remaining[best];
            s->dummy_remaining[best] = s->dummy_remaining[--ndum];
        } else { /* the column leaves the search: its values go back to its own slots */
            j = s->remaining[best];
            s->shortest[j] = s->rem_shortest[best];
            s->path[j] = s->rem_path[best];
            --nrem;
            s->remaining[best] = s->remaining[nrem];
            s->rem_v[best] = s->rem_v[nrem];
            s->rem_shortest[best] = s->rem_shortest[nrem];
            s->rem_path[best] = s->rem_path[nrem];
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
static void ravac__sap_greedy(ravac__sap *s)
{
    size_t i, j;
    for (i = 0; i < s->rows; ++i) {
        const float *row = s->c + i * s->cols;
        size_t best = RAVAC__NONE;
        if (!s->row_free[i]) continue;
        for (j = 0; j < s->cols; ++j) /* taken columns cost INFINITY */
            if (row[j] != INFINITY && (best == RAVAC__NONE || row[j] < row[best]))
                best = j;
        if (best == RAVAC__NONE) continue;
        s->u[i] = (double)row[best] - s->lo;
        if (s->row4col[best] == RAVAC__NONE) {
            s->row4col[best] = i;
            s->col4row[i] = best;
        }
    }
}

/* The oriented (rows <= cols) cost matrix, INFINITY for forbidden entries and for the
   columns of forced pairs, and its least allowed entry lo: the solver works on c - lo >= 0,
   formed where it is read (floats halve the memory the row scans stream through). BIG
   exceeds any difference real pairs can make, in units of the costs' spread, so that a
   problem scaled by a power of two is solved alike. */
static void ravac__sap_costs(ravac__sap *s, const ravac__matrix *cost, int transposed)
{
    const unsigned char *col_free = s->col_free;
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
    s->lo = lo;
    /* in units of the costs' own spread (an absolute 1.0 swamped costs below about 1e-17) */
    s->big = hi > lo ? ((double)s->rows + 1.0) * (hi - lo) * 2.0 + (hi - lo) : 1.0;
}

/* cost: rows x cols; forced: forced_count pairs with distinct rows and columns, each an
   allowed entry. row_to_col (rows entries) gets each row's column or RAVAC_NO_MATCH;
   *total the summed cost of the chosen pairs (may be NULL).
   INVALID_ARGUMENT for a bad forced list. */
/* Arrays for problems of up to `small` x `large` (either orientation), allocated once so
   that many problems can be solved without allocating (inside parallel_for bodies). */
static ravac_status ravac__sap_init(ravac__sap *s, size_t n_small, size_t large, ravac__pool *pool)
{
    size_t all = n_small + large, cells;
    memset(s, 0, sizeof *s);
    if (!ravac__mul(n_small, large, &cells)) return RAVAC_ERROR_OUT_OF_MEMORY;
    s->c = RAVAC__ALLOC(pool, float, cells + 1);
    s->u = RAVAC__ALLOC(pool, double, n_small + 1);
    s->v = RAVAC__ALLOC(pool, double, all + 1);
    s->shortest = RAVAC__ALLOC(pool, double, all + 1);
    s->path = RAVAC__ALLOC(pool, size_t, all + 1);
    s->row4col = RAVAC__ALLOC(pool, size_t, all + 1);
    s->remaining = RAVAC__ALLOC(pool, size_t, all + 1);
    s->dummy_remaining = RAVAC__ALLOC(pool, size_t, n_small + 1);
    s->rem_v = RAVAC__ALLOC(pool, double, large + 1);
    s->rem_shortest = RAVAC__ALLOC(pool, double, large + 1);
    s->rem_path = RAVAC__ALLOC(pool, size_t, large + 1);
    s->col4row = RAVAC__ALLOC(pool, size_t, n_small + 1);
    s->row_seen = RAVAC__ALLOC(pool, unsigned char, n_small + 1);
    s->col_done = RAVAC__ALLOC(pool, unsigned char, all + 1);
    s->row_free = RAVAC__ALLOC(pool, unsigned char, n_small + 1);
    s->col_free = RAVAC__ALLOC(pool, unsigned char, large + 1);
    if (!s->c || !s->u || !s->v || !s->shortest || !s->path || !s->row4col || !s->remaining ||
        !s->dummy_remaining || !s->rem_v || !s->rem_shortest || !s->rem_path || !s->col4row ||
        !s->row_seen || !s->col_done || !s->row_free || !s->col_free)
        return RAVAC_ERROR_OUT_OF_MEMORY;
    s->n_small = n_small;
    s->large = large;
    return RAVAC_OK;
}

static void ravac__sap_free(ravac__sap *s, ravac__pool *pool)
{
    void *arrays[16];
    size_t i;
    arrays[0] = s->c, arrays[1] = s->u, arrays[2] = s->v, arrays[3] = s->shortest;
    arrays[4] = s->path, arrays[5] = s->row4col, arrays[6] = s->remaining;
    arrays[7] = s->dummy_remaining, arrays[8] = s->rem_v, arrays[9] = s->rem_shortest;
    arrays[10] = s->rem_path, arrays[11] = s->col4row, arrays[12] = s->row_seen;
    arrays[13] = s->col_done, arrays[14] = s->row_free, arrays[15] = s->col_free;
    for (i = 0; i < 16; ++i) ravac__free(pool, arrays[i]);
    memset(s, 0, sizeof *s);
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
    RAVAC_ASSERT(s->rows <= s->n_small && s->cols <= s->large);
    all = s->cols + s->rows;
    memset(s->row_seen, 0, s->rows + 1);
    memset(s->col_done, 0, all + 1);
    if (!ravac__sap_force(s, cost, transposed, forced, forced_count))
        return RAVAC_ERROR_INVALID_ARGUMENT;
    ravac__sap_costs(s, cost, transposed);
    for (i = 0; i < s->rows; ++i) {
        s->u[i] = 0.0;
        s->col4row[i] = RAVAC__NONE;
    }
    for (j = 0; j < all; ++j) {
        s->v[j] = 0.0;
        s->row4col[j] = RAVAC__NONE;
    }
    ravac__sap_greedy(s);
    for (i = 0; i < s->rows; ++i)
        if (s->row_free[i] && s->col4row[i] == RAVAC__NONE) ravac__sap_augment(s, i);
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
    size_t n_small = cost->rows < cost->cols ? cost->rows : cost->cols;
    size_t large = cost->rows < cost->cols ? cost->cols : cost->rows;
    ravac_status status;
    ravac__pool_init(&scratch, &pool->allocator);
    status = ravac__sap_init(&s, n_small, large, &scratch);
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
    out->edge_offsets = out->edge_targets = NULL; /* their weights are g's */
    out->edge_weights = NULL;
    out->weights = RAVAC__ALLOC(scratch, float, g->offsets[g->vertex_count] + 1);
    if (!out->weights) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (u = 0; u < g->vertex_count; ++u)
        for (j = g->offsets[u]; j < g->offsets[u + 1]; ++j)
            out->weights[j] = ravac__distance3(positions + 3 * (size_t)u,
                                               positions + 3 * (size_t)g->targets[j]);
    ravac__graph_buckets(out);
    return RAVAC_OK;
}

/* The sampled vertex of largest nearest-base distance (INFINITY first: an unseeded
   component), lowest index on ties; RAVAC_NO_MATCH if there is none. */
static uint32_t ravac__farthest_sampled(const ravac__sampler *s, const float *mind)
{
    uint32_t v, best = RAVAC_NO_MATCH;
    float farthest_d = -1.0f;
    for (v = 0; v < s->mesh->vertex_count; ++v)
        if (s->sampled[v] && mind[v] > farthest_d) {
            farthest_d = mind[v];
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
    float farthest_d;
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
    b = ravac__farthest(mind, n, &farthest_d);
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
   candidate removes the later ones of its kind within radius. OUT_OF_MEMORY when the sort's
   buffer cannot be had. */
static ravac_status ravac__cluster(ravac__sampler *s, ravac__candidate *c, uint32_t *count,
                                   float radius, float *field, ravac__pool *scratch)
{
    ravac__dijkstra *w = &s->work[0];
    uint32_t i, j, kept = 0;
    if (ravac__sort(c, *count, sizeof *c, ravac__candidate_compare, scratch) != RAVAC_OK)
        return RAVAC_ERROR_OUT_OF_MEMORY;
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
    return RAVAC_OK;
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
    if (ravac__cluster(s, c, &count, s->diameter / o->sampling_scale, field, scratch) != RAVAC_OK)
        return RAVAC_ERROR_OUT_OF_MEMORY;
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

/* The first RAVAC__MAX_MATCH extremities of a shape take part in a match (maxima first), and
   only theirs are the distance fields a shape keeps: a shape of many components (20000
   separate triangles: 20000 extremities) kept one field per extremity, 4.8 GB and 14 s. */
#define RAVAC__MAX_MATCH 32u

struct ravac_shape {
    ravac__pool pool;
    ravac__mesh mesh;
    int edges_only;
    float diameter;
    size_t extremity_count;
    ravac_extremity *extremities;
    uint32_t *extremity_welded; /* extremity_count welded vertices */
    float *fields; /* min(extremity_count, RAVAC__MAX_MATCH) x welded vertex_count: g(e, v) */
};

typedef struct ravac__field_job {
    ravac_shape *shape;
    ravac__dijkstra *work;   /* one per task */
    size_t fields;           /* the extremities with a field (the first RAVAC__MAX_MATCH) */
    size_t tasks;
    int threaded;
} ravac__field_job;

static void ravac__field_task(size_t task, void *context)
{
    ravac__field_job *job = (ravac__field_job *)context;
    ravac_shape *s = job->shape;
    size_t e, n = s->mesh.vertex_count;
    ravac__dijkstra *w = &job->work[job->threaded ? task : 0];
    for (e = task; e < job->fields; e += job->tasks)
        ravac__geodesic_field(&s->mesh.graph, w, s->fields + e * n, &s->extremity_welded[e], 1,
                              s->edges_only);
}

/* The distance field of every extremity, kept in the shape: every match reads them. */
static ravac_status ravac__extremity_fields(ravac_shape *s, const ravac_hooks *hooks)
{
    ravac__pool scratch;
    ravac__field_job job;
    size_t e, t, n = s->mesh.vertex_count, cells;
    ravac_status status = RAVAC_OK;
    ravac__pool_init(&scratch, &s->pool.allocator);
    job.shape = s;
    job.threaded = hooks->parallel_for != NULL;
    job.fields = s->extremity_count < RAVAC__MAX_MATCH ? s->extremity_count : RAVAC__MAX_MATCH;
    job.tasks = job.fields < RAVAC__MU_TASKS ? job.fields : RAVAC__MU_TASKS;
    if (job.tasks == 0) return RAVAC_OK;
    s->extremity_welded = RAVAC__ALLOC(&s->pool, uint32_t, s->extremity_count);
    s->fields = ravac__mul(job.fields, n, &cells) ? RAVAC__ALLOC(&s->pool, float, cells) : NULL;
    job.work = RAVAC__ALLOC(&scratch, ravac__dijkstra, job.threaded ? job.tasks : 1);
    if (!s->extremity_welded || !s->fields || !job.work) status = RAVAC_ERROR_OUT_OF_MEMORY;
    for (t = 0; status == RAVAC_OK && t < (job.threaded ? job.tasks : 1); ++t)
        status = ravac__dijkstra_init(&job.work[t], (uint32_t)n, &scratch);
    if (status == RAVAC_OK) {
        for (e = 0; e < s->extremity_count; ++e)
            s->extremity_welded[e] = s->mesh.weld[s->extremities[e].vertex];
        ravac__parallel_for(hooks, job.tasks, ravac__field_task, &job);
    }
    ravac__pool_release(&scratch);
    return status;
}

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
    if (status == RAVAC_OK) status = ravac__extremity_fields(shape, hooks);
    if (status == RAVAC_OK && ravac__progress(hooks, 1.0f, "extremity fields"))
        status = RAVAC_ERROR_CANCELLED;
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
    if (shape) ravac__release_owner(&shape->pool, shape);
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

/* >>rank =============================================================================== */

/* Section 4: for every candidate pair (s_i, t_j), a distortion estimate over small maps
   that avoid both, then per source extremity the pairs before the first jump qualify.

   Notation: an extremity set is a bit mask (at most RAVAC__MAX_MATCH extremities per shape
   take part), a generator a pair of masks (source, target) of k members each, stored as
   one 64-bit key. */

#define RAVAC__MAX_K 5

/* One shape as a match sees it. */
typedef struct ravac__side {
    const ravac_shape *shape;
    uint32_t n;                                  /* extremities taking part */
    uint32_t all;                                /* with those left out (see
                                                    ravac__leave_cut_tips),
                                                    which follow them: the dense stage's */
    uint32_t index[RAVAC__MAX_MATCH];            /* the shape's extremity of each */
    uint32_t vertex[RAVAC__MAX_MATCH];           /* welded */
    int is_max[RAVAC__MAX_MATCH];
    const float *field[RAVAC__MAX_MATCH];        /* g(extremity, welded vertex) */
    double g[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH];
    float *normal;                               /* outward normals: from the start with
                                                    RAVAC_HANDEDNESS, else from the flip
                                                    resolution when it needs them; or NULL */
} ravac__side;

/* The side of shape s, its extremities in the order of order[0 .. count) (shape extremity
   indices; NULL: the shape's own order, count ignored), all of them taking part. */
static void ravac__side_init(ravac__side *side, const ravac_shape *s, const uint32_t *order,
                             uint32_t count)
{
    uint32_t i, j, n = s->extremity_count < RAVAC__MAX_MATCH ? (uint32_t)s->extremity_count
                                                             : RAVAC__MAX_MATCH;
    size_t v = s->mesh.vertex_count;
    if (order) n = count;
    side->shape = s;
    side->n = side->all = n;
    side->normal = NULL;
    for (i = 0; i < n; ++i) {
        uint32_t e = order ? order[i] : i;
        side->index[i] = e;
        side->vertex[i] = s->extremity_welded[e];
        side->is_max[i] = s->extremities[e].is_maximum;
        side->field[i] = s->fields + (size_t)e * v;
    }
    for (i = 0; i < n; ++i)
        for (j = 0; j < n; ++j) side->g[i * RAVAC__MAX_MATCH + j] = side->field[i][side->vertex[j]];
}

#ifndef RAVAC__CUT_RIM
#define RAVAC__CUT_RIM 0.05 /* a rim reaching this share of the diameter from its tip: a cut */
#endif
#ifndef RAVAC__CUT_TIPS_MIN
#define RAVAC__CUT_TIPS_MIN 3 /* a cut's rim with fewer extremities: a limb's stump, kept */
#endif
#ifndef RAVAC__CUT_TIPS_REACH
#define RAVAC__CUT_TIPS_REACH 0.15 /* a cut's rim reaching less of the diameter: a stump, kept */
#endif
#ifndef RAVAC__CUT_TIPS_LEFT
#define RAVAC__CUT_TIPS_LEFT 8 /* fewer extremities off the cuts' rims: they all stay */
#endif

/* The rim through vertex v: the boundary vertices linked to it through graph links between
   boundary vertices (v first), into rim; returns their count, 0 when v is not on the
   boundary. seen: the mesh's vertex count, all 0, and left so. */
static uint32_t ravac__rim_of(const ravac__mesh *m, uint32_t v, uint32_t *rim, unsigned char *seen)
{
    const ravac__graph *g = &m->graph;
    uint32_t count = 0, i, j;
    if (!m->boundary[v]) return 0;
    seen[v] = 1;
    rim[count++] = v;
    for (i = 0; i < count; ++i) /* breadth first: rim is the queue */
        for (j = g->offsets[rim[i]]; j < g->edge_end[rim[i]]; ++j) {
            uint32_t u = g->targets[j];
            if (!m->boundary[u] || seen[u]) continue;
            seen[u] = 1;
            rim[count++] = u;
        }
    for (i = 0; i < count; ++i) seen[rim[i]] = 0;
    return count;
}

/* How far a rim (count vertices, ravac__rim_of) reaches from extremity e: its largest
   geodesic from e (0 for no rim). */
static float ravac__rim_reach(const ravac__side *side, uint32_t e, const uint32_t *rim, uint32_t count)
{
    float most = 0.0f;
    uint32_t i;
    for (i = 0; i < count; ++i)
        if (side->field[e][rim[i]] > most) most = side->field[e][rim[i]];
    return most;
}

/* Not in the paper (off with RAVAC_KEEP_CUT_TIPS): the extremities of a cut leave the match. An
   extremity on the mesh boundary whose rim (the boundary vertices linked to it through
   graph links between boundary vertices) reaches RAVAC__CUT_RIM times the diameter from it
   (a cut, not one of the small holes of the corpus meshes) starts a rim; the later
   extremities of its kind within that distance of the rim are its mates. When the rim and
   its mates are at least RAVAC__CUT_TIPS_MIN and fewer than half of the side's extremities,
   and the rim reaches RAVAC__CUT_TIPS_REACH times the diameter from its starter, they all
   leave the ranking, the voting and the combining. Fewer, or a shorter rim: the rim is a
   limb's stump, whose extremity the removed tip of the other shape wins (the cut filter then
   drops that pair; without the stump the tip took its mirror twin, or another tip: on two
   tosca-lowres centaur crops of ravac-bench --crop 1 and 2, 138 and 99 vertices cut away,
   rims of 3 extremities reaching 0.128 and 0.115, the vertex maps' false matches went from
   0 to 0.81 and 1.0 without them). Half or more: the rim is the shape's outline (a
   patch's), and they stay. And all stay when fewer than RAVAC__CUT_TIPS_LEFT would remain:
   a tosca-lowres horse without its face keeps 6 of 11, and their votes flipped its map
   whole, front for back (vertex map D_grd 0.07 -> 0.49), where the rim's tips had taken the
   removed head's and left the legs to the legs.
   The side's extremities are reordered, those taking part first (side->n of side->all),
   each part in the shape's order; the dense stage, whose tests of the cut read every tip on
   the boundary, takes them all. rim and seen: scratch of the shape's vertex count, seen all
   0 and left so. Measured: see the README ("Cut tips"). */
static void ravac__leave_cut_tips(ravac__side *side, uint32_t *rim, unsigned char *seen)
{
    const float reach = (float)RAVAC__CUT_RIM * side->shape->diameter;
    float extent;
    uint32_t n = side->n, e, f, i, count, kept = 0, mates, order[RAVAC__MAX_MATCH];
    unsigned char out[RAVAC__MAX_MATCH], done[RAVAC__MAX_MATCH];
    memset(out, 0, sizeof out);
    memset(done, 0, sizeof done);
    for (e = 0; e < n; ++e) {
        if (done[e]) continue;
        count = ravac__rim_of(&side->shape->mesh, side->vertex[e], rim, seen);
        extent = ravac__rim_reach(side, e, rim, count);
        if (!(extent >= reach)) continue; /* off the boundary, or a hole (ravac__on_cut) */
        for (f = e + 1, mates = 0; f < n; ++f) {
            if (done[f] || side->is_max[f] != side->is_max[e]) continue;
            for (i = 0; i < count && !done[f]; ++i) done[f] = side->field[f][rim[i]] <= reach;
            mates += done[f];
        }
        if (mates + 1 >= RAVAC__CUT_TIPS_MIN && 2 * (mates + 1) < n &&
            extent >= (float)RAVAC__CUT_TIPS_REACH * side->shape->diameter) { /* see above */
            out[e] = 1;
            for (f = e + 1; f < n; ++f) out[f] |= done[f] == 1;
        }
        for (f = e + 1; f < n; ++f) done[f] += done[f] == 1; /* 2: of an earlier rim */
    }
    for (e = 0; e < n; ++e)
        if (!out[e]) order[kept++] = side->index[e];
    if (kept == n || kept < 3 || kept < RAVAC__CUT_TIPS_LEFT) return; /* see above */
    for (e = 0, i = kept; e < n; ++e)
        if (out[e]) order[i++] = side->index[e];
    ravac__side_init(side, side->shape, order, n);
    side->n = kept;
}

static double ravac__g(const ravac__side *s, uint32_t a, uint32_t b)
{
    return s->g[a * RAVAC__MAX_MATCH + b];
}

static int ravac__members(uint32_t mask, uint32_t *out)
{
    int k = 0;
    uint32_t i;
    for (i = 0; mask; ++i, mask >>= 1)
        if (mask & 1u) out[k++] = i;
    return k;
}

/* The largest pairwise geodesic of a tuple and the mean of the pairwise geodesics
   divided by it (its "consistency" value); 0 if the tuple is degenerate (a pair at
   distance 0 or unreachable). */
static int ravac__tuple_shape(const ravac__side *s, const uint32_t *m, int k, double *largest,
                              double *consistency)
{
    int a, b, pairs = 0;
    double big = 0.0, sum = 0.0;
    for (a = 0; a < k; ++a)
        for (b = a + 1; b < k; ++b) {
            double g = ravac__g(s, m[a], m[b]);
            if (!(g > 0.0) || g == INFINITY) return 0;
            if (g > big) big = g;
            sum += g;
            ++pairs;
        }
    *largest = big;
    *consistency = sum / (pairs * big);
    return 1;
}

static double ravac__mask_consistency(const ravac__side *s, uint32_t mask)
{
    uint32_t m[RAVAC__MAX_K];
    int k = ravac__members(mask, m);
    double big, c;
    return ravac__tuple_shape(s, m, k, &big, &c) ? c : -1.0;
}

/* An insert-only hash set of 64-bit keys (0 is never a key) that keeps insertion order. */
typedef struct ravac__keyset {
    uint64_t *slots;   /* capacity, 0 = empty */
    uint64_t *list;    /* count keys in insertion order */
    size_t capacity, count, list_capacity;
} ravac__keyset;

static size_t ravac__hash(uint64_t key, size_t mask)
{
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdull;
    key ^= key >> 33;
    return (size_t)key & mask;
}

/* Puts key, which is not in the table, into its first empty slot. */
static void ravac__keyset_place(uint64_t *slots, size_t capacity, uint64_t key)
{
    size_t h = ravac__hash(key, capacity - 1);
    while (slots[h]) h = (h + 1) & (capacity - 1);
    slots[h] = key;
}

static ravac_status ravac__keyset_grow(ravac__keyset *set, ravac__pool *pool)
{
    size_t capacity = set->capacity ? set->capacity * 2 : 1024, i;
    uint64_t *slots = RAVAC__ALLOC(pool, uint64_t, capacity);
    uint64_t *list = RAVAC__ALLOC(pool, uint64_t, capacity / 2);
    if (!slots || !list) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(slots, 0, capacity * sizeof *slots);
    for (i = 0; i < set->count; ++i) {
        list[i] = set->list[i];
        ravac__keyset_place(slots, capacity, list[i]);
    }
    ravac__free(pool, set->slots);
    ravac__free(pool, set->list);
    set->slots = slots;
    set->list = list;
    set->capacity = capacity;
    set->list_capacity = capacity / 2;
    return RAVAC_OK;
}

/* Adds key; *added says whether it was new. */
static ravac_status ravac__keyset_add(ravac__keyset *set, uint64_t key, int *added,
                                      ravac__pool *pool)
{
    size_t h;
    *added = 0;
    if (set->count + 1 > set->list_capacity) {
        ravac_status status = ravac__keyset_grow(set, pool);
        if (status != RAVAC_OK) return status;
    }
    h = ravac__hash(key, set->capacity - 1);
    while (set->slots[h]) {
        if (set->slots[h] == key) return RAVAC_OK;
        h = (h + 1) & (set->capacity - 1);
    }
    set->slots[h] = key;
    set->list[set->count++] = key;
    *added = 1;
    return RAVAC_OK;
}

/* Keeps the keys whose value (value[i] for list[i]) is below limit, in their order, and
   their values beside them. */
static void ravac__keyset_retain(ravac__keyset *set, double *value, double limit)
{
    size_t i, kept = 0;
    if (!set->capacity) return;
    memset(set->slots, 0, set->capacity * sizeof *set->slots);
    for (i = 0; i < set->count; ++i) {
        if (!(value[i] < limit)) continue;
        value[kept] = value[i];
        set->list[kept++] = set->list[i];
        ravac__keyset_place(set->slots, set->capacity, set->list[i]);
    }
    set->count = kept;
}

#define RAVAC__KEY(source_mask, target_mask) (((uint64_t)(target_mask) << 32) | (uint64_t)(source_mask))
#define RAVAC__SOURCE_MASK(key) ((uint32_t)((key) & 0xFFFFFFFFu))
#define RAVAC__TARGET_MASK(key) ((uint32_t)((key) >> 32))

/* All k-subsets of n elements as masks, in lexicographic order of their members. */
static ravac_status ravac__subsets(uint32_t n, int k, uint32_t **out, size_t *count,
                                   ravac__pool *pool)
{
    uint32_t idx[RAVAC__MAX_K];
    size_t total = 1, i;
    int j;
    for (j = 0; j < k; ++j) total = total * (n - (uint32_t)j) / (uint32_t)(j + 1);
    *count = 0;
    *out = RAVAC__ALLOC(pool, uint32_t, total + 1);
    if (!*out) return RAVAC_ERROR_OUT_OF_MEMORY;
    if ((uint32_t)k > n) return RAVAC_OK;
    for (j = 0; j < k; ++j) idx[j] = (uint32_t)j;
    for (i = 0; i < total; ++i) {
        uint32_t mask = 0;
        for (j = 0; j < k; ++j) mask |= 1u << idx[j];
        (*out)[(*count)++] = mask;
        for (j = k - 1; j >= 0 && idx[j] == n - (uint32_t)(k - j); --j) {}
        if (j < 0) break;
        ++idx[j];
        for (++j; j < k; ++j) idx[j] = idx[j - 1] + 1;
    }
    return RAVAC_OK;
}

/* Resolved options of a match. */
typedef struct ravac__match_config {
    double generator_threshold, region_area_ratio, dense_radius_factor;
    double confidence_jump, outlier_jump, vote_scale, flip_tolerance, vote_prior;
    int max_tuple;
    size_t max_generators, max_maps_per_triplet;
    unsigned flags;
} ravac__match_config;

typedef struct ravac__ranking {
    ravac__keyset generators[RAVAC__MAX_K + 1]; /* G(k) for k = 3..max_tuple */
    double estimate[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH];  /* d~(s_i, t_j), INFINITY: none */
    unsigned char qualified[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH];
} ravac__ranking;

/* Consistency values of the k-subsets of one side (-1: degenerate tuple). */
static ravac_status ravac__consistencies(const ravac__side *s, const uint32_t *masks,
                                         size_t count, double **out, ravac__pool *pool)
{
    size_t i;
    *out = RAVAC__ALLOC(pool, double, count + 1);
    if (!*out) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < count; ++i) (*out)[i] = ravac__mask_consistency(s, masks[i]);
    return RAVAC_OK;
}

/* Binomial coefficients C(m, j) for the colex rank of a subset: the sum over its members
   m_0 < m_1 < ... of C(m_i, i + 1), a bijection from the k-subsets of n onto 0..C(n, k)-1. */
typedef struct ravac__binomials {
    size_t c[RAVAC__MAX_MATCH + 1][RAVAC__MAX_K + 2];
} ravac__binomials;

static void ravac__binomials_init(ravac__binomials *b)
{
    uint32_t m, j;
    for (m = 0; m <= RAVAC__MAX_MATCH; ++m)
        for (j = 0; j < RAVAC__MAX_K + 2; ++j)
            b->c[m][j] = j == 0 ? 1 : m == 0 ? 0 : b->c[m - 1][j - 1] + b->c[m - 1][j];
}

/* The consistency of every k-subset of one side at its colex rank (-1: degenerate), so that
   growing a generator looks the values up instead of recomputing them on every rebuild. */
static ravac_status ravac__consistency_table(const ravac__side *s, int k, const ravac__binomials *b,
                                             double **out, ravac__pool *pool)
{
    uint32_t *masks = NULL, m[RAVAC__MAX_K];
    size_t count = 0, i, rank;
    int l, n;
    ravac_status status = ravac__subsets(s->n, k, &masks, &count, pool);
    if (status != RAVAC_OK) return status;
    *out = RAVAC__ALLOC(pool, double, count + 1);
    if (!*out) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < count; ++i) {
        n = ravac__members(masks[i], m);
        for (l = 0, rank = 0; l < n; ++l) rank += b->c[m[l]][l + 1];
        (*out)[rank] = ravac__mask_consistency(s, masks[i]);
    }
    ravac__free(pool, masks);
    return RAVAC_OK;
}

/* rank[t]: the colex rank of mask | 1 << t, for every t < n outside mask. */
static void ravac__grown_ranks(uint32_t mask, uint32_t n, const ravac__binomials *b, size_t *rank)
{
    uint32_t m[RAVAC__MAX_K], t;
    int k = ravac__members(mask, m), j;
    size_t low = 0, high = 0; /* members below t keep their places, those above move up one */
    for (j = 0; j < k; ++j) high += b->c[m[j]][j + 2];
    for (t = 0, j = 0; t < n; ++t) {
        if (j < k && m[j] == t) {
            high -= b->c[t][j + 2];
            low += b->c[t][j + 1];
            ++j;
            continue;
        }
        rank[t] = low + b->c[t][j + 1] + high;
    }
}

/* Where a build of a level stopped: the candidate (outer, middle, inner loop position)
   that found the set full. A build with a smaller tau resumes there (ravac__generators). */
typedef struct ravac__build_cursor {
    size_t g;
    uint32_t s, t;
} ravac__build_cursor;

/* The consistency difference of each key of a level, in the keys' order. */
typedef struct ravac__gaps {
    double *value;
    size_t capacity;
} ravac__gaps;

static ravac_status ravac__gaps_set(ravac__gaps *gaps, size_t i, double d, ravac__pool *pool)
{
    if (i >= gaps->capacity) {
        size_t capacity = gaps->capacity ? gaps->capacity * 2 : 1024;
        double *grown = RAVAC__ALLOC(pool, double, capacity);
        if (!grown) return RAVAC_ERROR_OUT_OF_MEMORY;
        if (gaps->capacity) memcpy(grown, gaps->value, gaps->capacity * sizeof *grown);
        ravac__free(pool, gaps->value);
        gaps->value = grown;
        gaps->capacity = capacity;
    }
    gaps->value[i] = d;
    return RAVAC_OK;
}

/* G(3): every pair of triplets whose consistency values differ by less than tau, from the
   cursor on; gaps gets the difference of each new key. Sets *full, and the cursor, when
   a candidate finds cap keys (the caller then retries with a smaller tau). */
static ravac_status ravac__generators3(const ravac__side *S, const ravac__side *T, double tau,
                                       size_t cap, ravac__build_cursor *cursor, ravac__gaps *gaps,
                                       ravac__keyset *out, int *full, ravac__pool *pool)
{
    uint32_t *sm = NULL, *tm = NULL;
    double *sc = NULL, *tc = NULL;
    size_t ns, nt, a, b;
    int added;
    ravac_status status = ravac__subsets(S->n, 3, &sm, &ns, pool);
    if (status == RAVAC_OK) status = ravac__subsets(T->n, 3, &tm, &nt, pool);
    if (status == RAVAC_OK) status = ravac__consistencies(S, sm, ns, &sc, pool);
    if (status == RAVAC_OK) status = ravac__consistencies(T, tm, nt, &tc, pool);
    for (a = cursor->g; status == RAVAC_OK && a < ns && !*full; ++a) {
        if (sc[a] < 0.0) continue;
        for (b = a == cursor->g ? cursor->s : 0; b < nt && status == RAVAC_OK; ++b) {
            double d;
            if (tc[b] < 0.0 || (d = fabs(sc[a] - tc[b])) >= tau) continue;
            if (out->count >= cap) {
                *full = 1;
                cursor->g = a;
                cursor->s = (uint32_t)b;
                break;
            }
            status = ravac__keyset_add(out, RAVAC__KEY(sm[a], tm[b]), &added, pool);
            if (status == RAVAC_OK && added) status = ravac__gaps_set(gaps, out->count - 1, d, pool);
        }
    }
    ravac__free(pool, tc);
    ravac__free(pool, sc);
    ravac__free(pool, tm);
    ravac__free(pool, sm);
    return status;
}

/* G(k+1) from G(k): a generator grows by one source and one target extremity and is kept
   when the grown tuples are consistent; the set removes the many ways to reach one.
   cons_s, cons_t: the consistency tables of the (k+1)-subsets (ravac__consistency_table).
   From the cursor on, with gaps and *full as in ravac__generators3. */
static ravac_status ravac__generators_grow(const ravac__side *S, const ravac__side *T,
                                           const ravac__keyset *prev, double tau, size_t cap,
                                           const ravac__binomials *bin, const double *cons_s,
                                           const double *cons_t, ravac__build_cursor *cursor,
                                           ravac__gaps *gaps, ravac__keyset *out, int *full,
                                           ravac__pool *pool)
{
    size_t g, rs[RAVAC__MAX_MATCH], rt[RAVAC__MAX_MATCH];
    ravac_status status = RAVAC_OK;
    for (g = cursor->g; g < prev->count && status == RAVAC_OK && !*full; ++g) {
        uint32_t A = RAVAC__SOURCE_MASK(prev->list[g]), B = RAVAC__TARGET_MASK(prev->list[g]);
        double ct[RAVAC__MAX_MATCH];
        uint32_t s, t;
        int added;
        ravac__grown_ranks(A, S->n, bin, rs);
        ravac__grown_ranks(B, T->n, bin, rt);
        for (t = 0; t < T->n; ++t) ct[t] = (B >> t & 1u) ? -1.0 : cons_t[rt[t]];
        for (s = g == cursor->g ? cursor->s : 0; s < S->n && status == RAVAC_OK && !*full; ++s) {
            double cs;
            if (A >> s & 1u) continue;
            cs = cons_s[rs[s]];
            if (cs < 0.0) continue;
            for (t = g == cursor->g && s == cursor->s ? cursor->t : 0; t < T->n; ++t) {
                double d;
                if (ct[t] < 0.0 || (d = fabs(cs - ct[t])) >= tau) continue;
                if (out->count >= cap) {
                    *full = 1;
                    cursor->g = g;
                    cursor->s = s;
                    cursor->t = t;
                    break;
                }
                status = ravac__keyset_add(out, RAVAC__KEY(A | 1u << s, B | 1u << t), &added, pool);
                if (status == RAVAC_OK && added) status = ravac__gaps_set(gaps, out->count - 1, d, pool);
                if (status != RAVAC_OK) break;
            }
        }
    }
    return status;
}

/* G(3..max_tuple). Without pruning (ablation v.2 and v.4) the threshold admits every
   pair. When a level would exceed max_generators, it is rebuilt with a threshold 0.7
   times smaller, so that the most consistent generators are the ones kept; after
   RAVAC__MAX_REBUILDS rebuilds (many exactly equal tuples, such as congruent copies: the
   fuzzer found tau shrinking to 1e-155) the level keeps the first max_generators found.
   A rebuild does not start over: a key's difference depends on the key alone, so the
   candidates of a smaller tau are those of the larger one that pass it, in the same order.
   The keys found before the build stopped are filtered (ravac__keyset_retain), and the
   scan resumes at the candidate that stopped it: the same set, in the same order, as a
   build from scratch (centaur0 -> horse0: G(4) and G(5) took 6 and 10 builds). */
#ifndef RAVAC__MAX_REBUILDS
#define RAVAC__MAX_REBUILDS 12
#endif
static ravac_status ravac__generators(const ravac__side *S, const ravac__side *T,
                                      const ravac__match_config *cfg, ravac__ranking *r,
                                      ravac__pool *pool)
{
    int k;
    int unpruned = (cfg->flags & (RAVAC_ABLATE_PRUNING | RAVAC_ABLATE_RANKING)) != 0;
    int top = cfg->flags & RAVAC_ABLATE_RANKING ? 3 : cfg->max_tuple;
    ravac__binomials bin;
    ravac__binomials_init(&bin);
    for (k = 3; k <= top; ++k) {
        double tau = unpruned ? 2.0 : cfg->generator_threshold, *cons_s = NULL, *cons_t = NULL;
        ravac__gaps gaps;
        ravac__build_cursor cursor;
        int rebuilds;
        ravac_status status = RAVAC_OK;
        if (k > 3) {
            if ((uint32_t)k > S->n || (uint32_t)k > T->n) break; /* no k-tuple */
            status = ravac__consistency_table(S, k, &bin, &cons_s, pool);
            if (status == RAVAC_OK) status = ravac__consistency_table(T, k, &bin, &cons_t, pool);
        }
        memset(&cursor, 0, sizeof cursor);
        memset(&gaps, 0, sizeof gaps);
        for (rebuilds = 0; status == RAVAC_OK; ++rebuilds) {
            int full = 0;
            status = k == 3 ? ravac__generators3(S, T, tau, cfg->max_generators, &cursor, &gaps,
                                                 &r->generators[3], &full, pool)
                            : ravac__generators_grow(S, T, &r->generators[k - 1], tau, cfg->max_generators,
                                                     &bin, cons_s, cons_t, &cursor, &gaps,
                                                     &r->generators[k], &full, pool);
            if (status != RAVAC_OK || !full || rebuilds == RAVAC__MAX_REBUILDS) break;
            tau *= 0.7;
            ravac__keyset_retain(&r->generators[k], gaps.value, tau);
        }
        ravac__free(pool, gaps.value);
        ravac__free(pool, cons_t);
        ravac__free(pool, cons_s);
        if (status != RAVAC_OK) return status;
    }
    return RAVAC_OK;
}

/* Sorted normalised distances from query q to the members m[0..k) (x[l] = g(q, m_l) / M);
   0 if one is unreachable. */
static int ravac__profile(const ravac__side *s, uint32_t q, const uint32_t *m, int k, double M,
                          double *x)
{
    int a, b;
    for (a = 0; a < k; ++a) {
        double v = ravac__g(s, q, m[a]);
        if (v == INFINITY) return 0;
        v /= M;
        for (b = a; b > 0 && x[b - 1] > v; --b) x[b] = x[b - 1];
        x[b] = v;
    }
    return 1;
}

/* For one generator (A, B) of size k: the least distortion of every query (s_i, t_j) with
   s_i outside A and t_j outside B over the k! maps of the generator, which is reached by
   pairing the sorted profiles (no permutation loop). */
static void ravac__estimate_generator(const ravac__side *S, const ravac__side *T, uint32_t A,
                                      uint32_t B, double *best)
{
    uint32_t ma[RAVAC__MAX_K], mb[RAVAC__MAX_K], i, j;
    double xs[RAVAC__MAX_MATCH][RAVAC__MAX_K], yt[RAVAC__MAX_MATCH][RAVAC__MAX_K], MA, MB, c;
    unsigned char okx[RAVAC__MAX_MATCH], oky[RAVAC__MAX_MATCH];
    int k = ravac__members(A, ma), l;
    ravac__members(B, mb);
    if (!ravac__tuple_shape(S, ma, k, &MA, &c) || !ravac__tuple_shape(T, mb, k, &MB, &c)) return;
    for (i = 0; i < S->n; ++i) okx[i] = !(A >> i & 1u) && ravac__profile(S, i, ma, k, MA, xs[i]);
    for (j = 0; j < T->n; ++j) oky[j] = !(B >> j & 1u) && ravac__profile(T, j, mb, k, MB, yt[j]);
    for (i = 0; i < S->n; ++i) {
        if (!okx[i]) continue;
        for (j = 0; j < T->n; ++j) {
            double d = 0.0;
            if (!oky[j]) continue;
            for (l = 0; l < k; ++l) d += fabs(xs[i][l] - yt[j][l]);
            d /= k;
            if (d < best[i * RAVAC__MAX_MATCH + j]) best[i * RAVAC__MAX_MATCH + j] = d;
        }
    }
}

/* Eq. 3: d~(s_i, t_j) = mean over k = 2..K of the least distortion over the maps of size k
   (k = 2: all maps; k >= 3: the maps of G(k)); sizes with no map are left out. */
static ravac_status ravac__estimates(const ravac__side *S, const ravac__side *T,
                                     const ravac__match_config *cfg, ravac__ranking *r,
                                     ravac__pool *pool)
{
    double best[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH], sum[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH];
    int used[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH], k;
    size_t x, g;
    uint32_t *s2 = NULL, *t2 = NULL;
    size_t n2s, n2t;
    ravac_status status = ravac__subsets(S->n, 2, &s2, &n2s, pool);
    if (status == RAVAC_OK) status = ravac__subsets(T->n, 2, &t2, &n2t, pool);
    if (status != RAVAC_OK) return status;
    for (x = 0; x < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++x) {
        sum[x] = 0.0;
        used[x] = 0;
    }
    for (k = 2; k <= cfg->max_tuple; ++k) {
        for (x = 0; x < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++x) best[x] = INFINITY;
        if (k == 2) {
            size_t a, b;
            for (a = 0; a < n2s; ++a)
                for (b = 0; b < n2t; ++b) ravac__estimate_generator(S, T, s2[a], t2[b], best);
        } else {
            const ravac__keyset *G = &r->generators[k];
            for (g = 0; g < G->count; ++g)
                ravac__estimate_generator(S, T, RAVAC__SOURCE_MASK(G->list[g]),
                                          RAVAC__TARGET_MASK(G->list[g]), best);
        }
        for (x = 0; x < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++x)
            if (best[x] != INFINITY) {
                sum[x] += best[x];
                ++used[x];
            }
    }
    for (x = 0; x < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++x)
        r->estimate[x] = used[x] ? sum[x] / used[x] : INFINITY;
    ravac__free(pool, t2);
    ravac__free(pool, s2);
    return RAVAC_OK;
}

/* Section 4.2: per source extremity, sort its estimates; the first significant jump is the
   first consecutive difference larger than (d2 - d1) + (d3 - d2); the pairs before it
   qualify. Rows with fewer than three finite estimates qualify them all.
   Beyond the paper: a jump must also exceed RAVAC__QUALIFY_FLOOR (estimates are relative
   distortions). Left and right limbs give a row near-equal first estimates, so that
   (d2 - d1) + (d3 - d2) is noise, and a gap of 0.006 could cut the true pair off behind its
   mirror twins (SCAPE mesh001 -> mesh012: the right heel's estimates 0.006, 0.006, 0.008
   for the twins, 0.014 for the truth, which then never voted). Measured (extremity D_grd,
   ravac-bench --threads 1 --limit 8 --flags 3): 88 pairs of sets 1 and 2 0.0773 -> 0.0719
   with 0.01 (0.005: 0.0718; 0.02: 0.0719); 32 hi-res pairs 0.1118 -> 0.0985; the 47 pairs
   of the partial suites unchanged. */
#ifndef RAVAC__QUALIFY_FLOOR
#define RAVAC__QUALIFY_FLOOR 0.01
#endif
static void ravac__qualify(const ravac__side *S, const ravac__side *T, ravac__ranking *r,
                           int everything)
{
    uint32_t i, j;
    for (i = 0; i < S->n; ++i) {
        double d[RAVAC__MAX_MATCH], noise;
        uint32_t idx[RAVAC__MAX_MATCH], n = 0, a, b, keep;
        for (j = 0; j < T->n; ++j) {
            double e = r->estimate[i * RAVAC__MAX_MATCH + j];
            r->qualified[i * RAVAC__MAX_MATCH + j] = (unsigned char)everything;
            if (e == INFINITY) continue;
            for (b = n; b > 0 && d[b - 1] > e; --b) { /* stable: lower j first on ties */
                d[b] = d[b - 1];
                idx[b] = idx[b - 1];
            }
            d[b] = e;
            idx[b] = j;
            ++n;
        }
        if (everything) continue;
        keep = n;
        noise = n >= 3 && d[2] - d[0] > RAVAC__QUALIFY_FLOOR ? d[2] - d[0] : RAVAC__QUALIFY_FLOOR;
        if (n >= 3)
            for (a = 2; a + 1 < n; ++a)
                if (d[a + 1] - d[a] > noise) {
                    keep = a + 1;
                    break;
                }
        for (a = 0; a < keep; ++a) r->qualified[i * RAVAC__MAX_MATCH + idx[a]] = 1;
    }
}

/* >>vote =============================================================================== */

/* Section 5: every qualified triplet map votes for its three pairs with the distortion of
   a dense matching of the regions the triplets define.

   What is shared instead of recomputed: the regions and dense samples of a source triplet
   (they depend on it alone), the region of a target triplet (it does not depend on the
   scale kappa either: the region test compares geodesics on one shape), and every
   distance the dense cost and the votes need (distances to the map's extremities, read
   from the shapes' extremity fields). The bounded Dijkstra runs only inside the dense
   sampling. */

#define RAVAC__MAX_DENSE 384u  /* dense samples per region at most */

/* One entry of a run from a source (a landmark's field, a sample's disk): the vertex
   reached, at dist. In the lists of landmark fields (ravac__local_fields), a landmark that
   reaches the list's vertex. */
typedef struct ravac__reach {
    uint32_t id;
    float dist;
} ravac__reach;

/* Runs are stored in chunks, a list of them (the newest first), that are never moved or
   copied: a grown array copies what it holds and takes fresh memory for all of it, whose
   page faults cost more than the copy. A stage that is done with its chunks can leave them,
   emptied, in a spare list for a later one (ravac__run_chunks_give): memory already written,
   without page faults. */
typedef struct ravac__run_chunk {
    struct ravac__run_chunk *next;
    size_t used, capacity;   /* ravac__reach entries, stored after the header */
} ravac__run_chunk;
#define RAVAC__CHUNK_ITEMS(c) ((ravac__reach *)((c) + 1))

/* Room for count more entries in the list *chunks: the newest chunk, else the smallest
   chunk of the list *spare (may be NULL: none) that holds count, else a new one of capacity
   entries (at least count). NULL when out of memory. */
static ravac__reach *ravac__run_room(ravac__run_chunk **chunks, ravac__run_chunk **spare,
                                     size_t count, size_t capacity, ravac__pool *pool)
{
    ravac__run_chunk *c = *chunks, **at, **fit = NULL;
    if (c && c->capacity - c->used >= count) return RAVAC__CHUNK_ITEMS(c) + c->used;
    for (at = spare; at && *at; at = &(*at)->next) /* memory written before: no page faults */
        if ((*at)->capacity >= count && (!fit || (*at)->capacity < (*fit)->capacity)) fit = at;
    if (fit) { /* the smallest that holds count: the large stay for large requests */
        c = *fit;
        *fit = c->next;
        c->next = *chunks, c->used = 0;
        *chunks = c;
        return RAVAC__CHUNK_ITEMS(c);
    }
    if (capacity < count) capacity = count;
    if (capacity > ((size_t)-1 - sizeof *c) / sizeof(ravac__reach)) return NULL;
    c = (ravac__run_chunk *)ravac__alloc(pool, 1, sizeof *c + capacity * sizeof(ravac__reach));
    if (!c) return NULL;
    c->next = *chunks, c->used = 0, c->capacity = capacity;
    *chunks = c;
    return RAVAC__CHUNK_ITEMS(c);
}

/* The run of the Dijkstra workspace d (its touched vertices, at their distances in dist)
   into r. */
static void ravac__copy_run(ravac__reach *r, const ravac__dijkstra *d, const float *dist)
{
    uint32_t i;
    for (i = 0; i < d->touched_count; ++i) {
        r[i].id = d->touched[i];
        r[i].dist = dist[d->touched[i]];
    }
}

static void ravac__run_chunks_free(ravac__run_chunk **chunks, ravac__pool *pool)
{
    while (*chunks) {
        ravac__run_chunk *next = (*chunks)->next;
        ravac__free(pool, *chunks);
        *chunks = next;
    }
}

/* The chunks *chunks, emptied, into the list *spare for a later stage; freed when spare is
   NULL. *chunks is left empty. */
static void ravac__run_chunks_give(ravac__run_chunk **chunks, ravac__run_chunk **spare,
                                   ravac__pool *pool)
{
    if (!spare) {
        ravac__run_chunks_free(chunks, pool);
        return;
    }
    while (*chunks) {
        ravac__run_chunk *c = *chunks;
        *chunks = c->next;
        c->used = 0;
        c->next = *spare, *spare = c;
    }
}

/* Cached covers (the dense stage: a sample is covered again in every region it lies in).
   Vertex v's disk is at[v][0 .. length[v]): the vertices within radius[v] of v alone, with
   their distances. */
typedef struct ravac__disks {
    const ravac__reach **at; /* per vertex, or NULL */
    uint32_t *length;
    float *radius, *dist;   /* dist: INFINITY between runs */
    ravac__run_chunk *chunks; /* the disks' storage */
    ravac__run_chunk **spare; /* emptied chunks to take first (see ravac__run_room), or NULL */
    size_t count;           /* the entries of every disk computed */
    ravac__pool *pool;
    int failed;             /* an allocation failed (the cover then ran without the cache) */
    uint32_t late;          /* a vertex gets its disk at its late-th cover (the covers
                               before are plain runs, counted in length[v]); 0 and 1: the first */
    int fixed;              /* the chunks were given (a task of a parallel_for must not
                               allocate): a disk that does not fit in them is not kept,
                               and full is set */
    int full;               /* no new disk */
} ravac__disks;
#define RAVAC__DISK_SLACK 1.25f /* a disk reaches this much farther, for larger radii later */
/* The voting's covers are cached too (each task its own disks, source and target): the
   dense samples of the maps' regions fall on the same vertices again and again (the lowest
   uncovered vertex in index order), in regions of different radii. A vertex gets its disk at
   its RAVAC__VOTING_DISK_LATE-th cover, the covers before are plain runs: a disk reaches
   RAVAC__DISK_SLACK farther than a cover, and on a pair with few maps most vertices are
   covered once or twice (SCAPE mesh000 -> mesh001: 14902 target covers on 5176 vertices,
   against 72046 on 4446 on tosca-hires horse0 -> horse5). The emptied chunks go on to the
   dense stage's disks and fields (fewer page faults there). A disk and a plain run give the
   same nearest distances (both are the least float path sums, and a vertex nearer to an
   earlier sample is never entered), so which covers are cached does not change the result:
   the same bits with and without threads, and as without the cache. Measured
   (ravac-bench --threads 1 --limit 1, medians of 5-7 alternating runs; voting / whole match
   seconds): SCAPE mesh000 -> mesh001 0.100 / 0.221 -> 0.107 / 0.219 (disks at the first
   cover: voting 0.15); tosca-hires horse0 -> horse5 0.508 / 1.120 -> 0.351 / 0.937;
   ravac-match tosca-hires michael0 -> michael1 voting 4.6 -> 1.9 s. Same bits on the 88
   pairs (--flags 3, also with --threads 2), the 32 hi-res pairs, the 51 dense-suite pairs,
   the 17 full -> crop pairs and 24 generated crops.
   The disks of all tasks together hold at most RAVAC__VOTING_DISK_BUDGET entries per
   vertex of each shape: each cache gets its share as one chunk before the tasks run (a task
   must not allocate: the pool is not shared between threads), and a disk that does not fit
   is not kept. With a parallel_for, eight unbounded caches of michael0 -> michael1 raised
   its peak from 169 to 281 MB; one thread there reaches about 34 and 55 entries per vertex
   on source and target, so 48 costs it little (voting 1.91 -> 1.94 s; 24: 2.64 s). */
#ifndef RAVAC__VOTING_DISK_LATE
#define RAVAC__VOTING_DISK_LATE 4u
#endif
#ifndef RAVAC__VOTING_DISK_BUDGET
#define RAVAC__VOTING_DISK_BUDGET 48u
#endif

/* Per-task buffers for one shape: a Dijkstra workspace and the arrays of sampling. */
typedef struct ravac__sampling_work {
    ravac__disks *disks;    /* NULL: no cache */
    ravac__dijkstra dijkstra;
    float *nearest;         /* distance to the nearest sample within the radius, else INFINITY */
    uint32_t *dirty, dirty_count; /* vertices whose nearest is finite */
    unsigned char *mask;    /* region */
    uint32_t *region, region_count; /* the region's vertices, in index order (or see keys) */
    uint64_t *keys;         /* 2 n, or NULL: the region's vertices stay in index order (see
                               ravac__region_order) */
    /* The cells of the last dense sampling, or all NULL (not wanted): sample i's cell is
       the region vertices whose nearest sample it is, cell_list[cell_start[i] ..
       cell_start[i + 1]) (see ravac__cells) */
    uint32_t *owner;        /* n: per covered vertex, the index of its nearest sample */
    uint32_t *cell_start;   /* RAVAC__MAX_DENSE + 1 */
    uint32_t *cell_list;    /* n */
    uint32_t cover_index;   /* the index of the sample being covered */
} ravac__sampling_work;

static ravac_status ravac__sampling_work_init(ravac__sampling_work *w, uint32_t n,
                                              ravac__pool *pool)
{
    ravac_status status = ravac__dijkstra_init(&w->dijkstra, n, pool);
    w->nearest = RAVAC__ALLOC(pool, float, n);
    w->dirty = RAVAC__ALLOC(pool, uint32_t, (size_t)n * 2); /* one run adds at most n */
    w->mask = RAVAC__ALLOC(pool, unsigned char, n);
    w->region = RAVAC__ALLOC(pool, uint32_t, n);
    w->disks = NULL;
    w->keys = NULL;
    w->owner = w->cell_start = w->cell_list = NULL;
    w->cover_index = 0;
    if (status != RAVAC_OK || !w->nearest || !w->dirty || !w->mask || !w->region)
        return RAVAC_ERROR_OUT_OF_MEMORY;
    w->region_count = 0;
    ravac__fill(w->nearest, n, INFINITY);
    w->dirty_count = 0;
    return RAVAC_OK;
}

static void ravac__sampling_work_free(ravac__sampling_work *w, ravac__pool *pool)
{
    ravac__free(pool, w->cell_list);
    ravac__free(pool, w->cell_start);
    ravac__free(pool, w->owner);
    ravac__free(pool, w->keys);
    ravac__free(pool, w->region);
    ravac__free(pool, w->mask);
    ravac__free(pool, w->dirty);
    ravac__free(pool, w->nearest);
    ravac__free(pool, w->dijkstra.touched);
    ravac__free(pool, w->dijkstra.slot);
    ravac__free(pool, w->dijkstra.heap);
}

static ravac_status ravac__disks_init(ravac__disks *k, uint32_t n, ravac__pool *pool)
{
    uint32_t v;
    k->pool = pool;
    k->failed = 0;
    k->count = 0;
    k->chunks = NULL;
    k->at = RAVAC__ALLOC(pool, const ravac__reach *, n);
    k->length = RAVAC__ALLOC(pool, uint32_t, n);
    k->radius = RAVAC__ALLOC(pool, float, n);
    k->dist = RAVAC__ALLOC(pool, float, n);
    if (!k->at || !k->length || !k->radius || !k->dist) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (v = 0; v < n; ++v) k->at[v] = NULL, k->length[v] = 0;
    k->late = 0;
    k->fixed = k->full = 0;
    k->spare = NULL;
    ravac__fill(k->dist, n, INFINITY);
    return RAVAC_OK;
}

/* Frees k; its chunks go to spare (see ravac__run_chunks_give). */
static void ravac__disks_free(ravac__disks *k, ravac__run_chunk **spare)
{
    ravac__run_chunks_give(&k->chunks, spare, k->pool);
    ravac__free(k->pool, k->dist);
    ravac__free(k->pool, k->radius);
    ravac__free(k->pool, k->length);
    ravac__free(k->pool, k->at);
}

/* The region of interest of a triplet (members m[0..3)) as a per-vertex byte mask in
   w->mask, and its vertices in w->region (index order): closer than g_lmax to all three,
   and not within g(s, s') / 2 of a tip s' outside the triplet (s: the member closest to
   s'). The tips are the maximal extremities, or with only non-NULL those e among them with
   only[e] set. Also not within extra_radius[k] on extra_field[k], k < extra_count (the
   dense stage: see RAVAC__REGION_IMAGES). Returns the area; *g_lmax the triplet's largest
   geodesic. */
/* Drops from list[0..kept) (and from mask) the vertices within near on field f, keeping the
   order of the rest; returns how many are left. */
static uint32_t ravac__region_cut(uint32_t *list, uint32_t kept, unsigned char *mask,
                                  const float *f, double nearest_d)
{
    uint32_t i, left = 0;
    for (i = 0; i < kept; ++i) {
        uint32_t v = list[i];
        if (f[v] <= nearest_d) mask[v] = 0;
        else list[left++] = v;
    }
    return left;
}

static int ravac__key_compare(const void *pa, const void *pb)
{
    uint64_t a = *(const uint64_t *)pa, b = *(const uint64_t *)pb;
    return a < b ? -1 : a > b;
}

/* With RAVAC_NUMBERING_FREE, the region's vertices by (f0 + f1 + f2, index): the voting's
   dense sampling then starts at the region's middle and goes outwards, in an order that
   does not depend on the vertex numbering but through ties. The paper takes the next dense
   sample "arbitrarily" among the uncovered region vertices; in index order (the default),
   two meshes of one template in file order get their samples at corresponding vertices,
   any other numbering other samples, and a pair's votes, at times its whole map, move with
   the numbering. Measured in the README ("Vertex order"); not the default, being worse on
   the partial suites and the generated crops. Keys: a distance's float bits order as
   unsigned integers (non-negative), above the index; sorted through the second half of
   w->keys (a voting task must not allocate). */
static void ravac__region_order(ravac__sampling_work *w, const float *f0, const float *f1,
                                const float *f2)
{
    size_t i, n = w->region_count;
    uint64_t *h = w->keys;
    for (i = 0; i < n; ++i) {
        uint32_t v = w->region[i], bits;
        float key = f0[v] + f1[v] + f2[v];
        memcpy(&bits, &key, sizeof bits);
        h[i] = (uint64_t)bits << 32 | v;
    }
    ravac__sort_into(h, n, sizeof *h, ravac__key_compare, h + n, NULL); /* cannot fail */
    for (i = 0; i < n; ++i) w->region[i] = (uint32_t)h[i];
}

static double ravac__region(const ravac__side *side, const uint32_t *m,
                            const unsigned char *only, const float *const *extra_field,
                            const double *extra_radius, uint32_t extra_count,
                            ravac__sampling_work *w, double *g_lmax)
{
    const ravac__mesh *mesh = &side->shape->mesh;
    const float *f0 = side->field[m[0]], *f1 = side->field[m[1]], *f2 = side->field[m[2]];
    unsigned char *mask = w->mask;
    uint32_t v, e, i, kept, n = mesh->vertex_count, *list = w->region;
    double area = 0.0, big = 0.0;
    int a, b;
    for (a = 0; a < 3; ++a)
        for (b = a + 1; b < 3; ++b)
            if (ravac__g(side, m[a], m[b]) > big) big = ravac__g(side, m[a], m[b]);
    *g_lmax = big;
    for (v = 0, kept = 0; v < n; ++v) {
        mask[v] = f0[v] < big && f1[v] < big && f2[v] < big;
        if (mask[v]) list[kept++] = v;
    }
    for (e = 0; e < side->n; ++e) {
        double nearest_d = INFINITY;
        const float *f = side->field[e];
        if (!side->is_max[e] || e == m[0] || e == m[1] || e == m[2] || (only && !only[e]))
            continue;
        for (a = 0; a < 3; ++a)
            if (ravac__g(side, m[a], e) < nearest_d) nearest_d = ravac__g(side, m[a], e);
        if (nearest_d == INFINITY) continue;
        kept = ravac__region_cut(list, kept, mask, f, 0.5 * nearest_d);
    }
    for (e = 0; e < extra_count; ++e)
        if (extra_radius[e] > 0.0)
            kept = ravac__region_cut(list, kept, mask, extra_field[e], extra_radius[e]);
    w->region_count = kept;
    for (i = 0; i < kept; ++i) area += mesh->vertex_areas[list[i]];
    if (w->keys) ravac__region_order(w, f0, f1, f2);
    return area;
}

/* Adds sample v: an incremental multi-source Dijkstra that only enters vertices closer to
   v than to every earlier sample, and within radius. A vertex is covered when its nearest
   sample is within radius: the same cover as a ball around every sample, for a fraction
   of the work (each vertex is settled again only when a nearer sample arrives). With a
   cache (w->disks), v's disk (the vertices within RAVAC__DISK_SLACK radius of v alone) is
   computed once and read at every later cover, without a heap. It gives the same nearest
   distances as the plain run: both are the least float path sums from v (sums rounded in
   one direction only grow along a path), and a vertex nearer to an earlier sample is
   entered by neither, nor is any vertex beyond it (tests/test_internal.cpp compares them).
   (When the dense stage's cache came, one pair of 37 changed, see below, for a reason not
   found then; the voting's cache changed none of 212.) The dense stage covers each sample
   again in every region it lies in; measured (medians of 7 and 3 runs), its time went 0.23
   -> 0.10 s on SCAPE mesh000 -> mesh001 and 1.34 -> 0.57 s on tosca-hires horse0 ->
   horse5. Of 37 pairs of 13 suites (set D of the notes) 36 gave the same bits;
   tosca-lowres gorilla1 -> gorilla5 got 5 more dense samples (dense D_grd 0.039 -> 0.032,
   full map 0.0238 -> 0.0240, coverage 0.80 -> 0.89). A cache with a late count (the
   voting's) gives a vertex its disk only at its late-th cover, the ones before plain runs;
   one with fixed chunks makes no disk once one does not fit in them. With w->owner, every
   vertex v makes nearer is marked as sample w->cover_index's. */
static void ravac__cover(const ravac_shape *shape, ravac__sampling_work *w, uint32_t v, float radius)
{
    uint32_t i;
    ravac__dijkstra *d = &w->dijkstra;
    ravac__disks *k = w->disks;
    if (k && !k->at[v] && k->length[v] + 1 < k->late) {
        ++k->length[v]; /* a cover before the late-th: the plain run below */
        k = NULL;
    }
    if (k && k->full && (!k->at[v] || k->radius[v] < radius)) k = NULL; /* no new disk */
    if (k && (!k->at[v] || k->radius[v] < radius)) { /* v's disk, once */
        float reach = radius * RAVAC__DISK_SLACK;
        /* a new chunk: as much as all disks so far, at least an eighth of the mesh */
        ravac__reach *r;
        ravac__dijkstra_run(&shape->mesh.graph, d, k->dist, &v, 1, reach, 1, RAVAC_NO_MATCH);
        if (k->fixed) /* no allocation here: the given chunk or nothing */
            r = k->chunks && k->chunks->capacity - k->chunks->used >= d->touched_count
                    ? RAVAC__CHUNK_ITEMS(k->chunks) + k->chunks->used : NULL;
        else
            r = ravac__run_room(&k->chunks, k->spare, d->touched_count,
                                k->count + shape->mesh.vertex_count / 8, k->pool);
        if (r) {
            k->at[v] = r;
            k->length[v] = d->touched_count;
            k->radius[v] = reach;
            ravac__copy_run(r, d, k->dist);
            k->chunks->used += d->touched_count;
            k->count += d->touched_count;
        } else if (k->fixed) { /* full: the plain run below, and no disk from now on */
            k->full = 1;
        } else { /* out of memory: the plain run below (the caller reports it) */
            k->failed = 1;
            k->at[v] = NULL;
        }
        ravac__dijkstra_clear(d, k->dist);
    }
    if (k && k->at[v] && k->radius[v] >= radius) {
        const ravac__reach *r = k->at[v];
        for (i = 0; i < k->length[v]; ++i)
            if (r[i].dist <= radius && r[i].dist < w->nearest[r[i].id]) {
                w->nearest[r[i].id] = r[i].dist;
                w->dirty[w->dirty_count++] = r[i].id;
                if (w->owner) w->owner[r[i].id] = w->cover_index;
            }
    } else {
        ravac__dijkstra_run(&shape->mesh.graph, d, w->nearest, &v, 1, radius, 1,
                            RAVAC_NO_MATCH);
        for (i = 0; i < d->touched_count; ++i) w->dirty[w->dirty_count++] = d->touched[i];
        if (w->owner)
            for (i = 0; i < d->touched_count; ++i) w->owner[d->touched[i]] = w->cover_index;
        ravac__dijkstra_clear(d, NULL);
    }
    if (w->dirty_count > shape->mesh.vertex_count) {
        /* compact: keep each vertex once (a vertex is listed once per improvement) */
        uint32_t keep = 0;
        for (i = 0; i < w->dirty_count; ++i) {
            uint32_t x = w->dirty[i];
            if (d->slot[x] == RAVAC__POPPED) continue;
            d->slot[x] = RAVAC__POPPED;
            w->dirty[keep++] = x;
        }
        for (i = 0; i < keep; ++i) d->slot[w->dirty[i]] = RAVAC__UNSEEN;
        w->dirty_count = keep;
    }
}

/* The cells of count samples just covered (w->owner set): the covered region vertices
   (w->mask) by their nearest sample, in the order of w->dirty within a cell. Resets
   w->nearest and w->dirty as ravac__dense_samples does. A vertex is listed in dirty once
   per improvement; -1 in nearest marks it as counted. */
static void ravac__cells(ravac__sampling_work *w, uint32_t count)
{
    uint32_t i, *start = w->cell_start;
    for (i = 0; i <= count; ++i) start[i] = 0;
    for (i = 0; i < w->dirty_count; ++i) {
        uint32_t x = w->dirty[i];
        if (w->nearest[x] < 0.0f) continue; /* counted (a covered vertex's is finite) */
        w->nearest[x] = -1.0f;
        if (w->mask[x]) ++start[w->owner[x] + 1];
    }
    for (i = 0; i < count; ++i) start[i + 1] += start[i];
    for (i = 0; i < w->dirty_count; ++i) {
        uint32_t x = w->dirty[i];
        if (w->nearest[x] != -1.0f) continue;
        w->nearest[x] = INFINITY;
        if (w->mask[x]) w->cell_list[start[w->owner[x]]++] = x;
    }
    for (i = count; i > 0; --i) start[i] = start[i - 1]; /* each start had moved to the next */
    start[0] = 0;
    w->dirty_count = 0;
}

/* Section 5.2: the first samples (the map's extremities), then repeatedly the lowest
   uncovered region vertex, each covering the region within radius. At most
   RAVAC__MAX_DENSE samples. Returns the count. With w->cell_start (and w->owner), the
   samples' cells too (ravac__cells). */
static uint32_t ravac__dense_samples(const ravac_shape *shape, ravac__sampling_work *w,
                                     const uint32_t *first, uint32_t first_count, float radius,
                                     uint32_t *samples)
{
    uint32_t v, i, count = 0;
    for (count = 0; count < first_count; ++count) {
        samples[count] = first[count];
        w->cover_index = count;
        ravac__cover(shape, w, first[count], radius);
    }
    for (i = 0; i < w->region_count && count < RAVAC__MAX_DENSE; ++i) {
        v = w->region[i];
        if (w->nearest[v] <= radius) continue;
        w->cover_index = count;
        samples[count++] = v;
        ravac__cover(shape, w, v, radius);
    }
    if (w->cell_start) {
        ravac__cells(w, count);
        return count;
    }
    for (i = 0; i < w->dirty_count; ++i) w->nearest[w->dirty[i]] = INFINITY;
    w->dirty_count = 0;
    return count;
}

typedef struct ravac__tangent_fit {
    double u[3], w[3];     /* tangent basis at the vertex, u x w = the normal */
    double xx, xy, yy, det; /* normal equations of the neighbour offsets in that basis */
    uint32_t end;          /* the neighbours: the vertex's graph row up to end */
} ravac__tangent_fit;

/* The least-squares frame of vertex v (its mesh edges, or with chords its whole graph row:
   edges and chords to the 2-ring, in the tangent plane of normal); 0 where it is undefined
   (no normal, or neighbours that span no plane). */
static int ravac__tangent_fit_init(const ravac__mesh *m, const float *normal, uint32_t v,
                                   int chords, ravac__tangent_fit *t)
{
    const ravac__graph *g = &m->graph;
    const float *n = normal + 3 * (size_t)v, *p = m->positions + 3 * (size_t)v;
    double len;
    uint32_t j;
    int l;
    if (fabs(n[0]) < 0.9f) { /* a tangent basis (u, w) with u x w = n */
        t->u[0] = 0.0, t->u[1] = -n[2], t->u[2] = n[1];
    } else {
        t->u[0] = n[2], t->u[1] = 0.0, t->u[2] = -n[0];
    }
    len = sqrt(t->u[0] * t->u[0] + t->u[1] * t->u[1] + t->u[2] * t->u[2]);
    if (!(len > 0.0)) return 0;
    for (l = 0; l < 3; ++l) t->u[l] /= len;
    t->w[0] = n[1] * t->u[2] - n[2] * t->u[1];
    t->w[1] = n[2] * t->u[0] - n[0] * t->u[2];
    t->w[2] = n[0] * t->u[1] - n[1] * t->u[0];
    t->xx = t->xy = t->yy = 0.0;
    t->end = chords ? g->offsets[v + 1] : g->edge_end[v];
    for (j = g->offsets[v]; j < t->end; ++j) {
        const float *q = m->positions + 3 * (size_t)g->targets[j];
        double d[3], x, y;
        for (l = 0; l < 3; ++l) d[l] = (double)q[l] - p[l];
        x = d[0] * t->u[0] + d[1] * t->u[1] + d[2] * t->u[2];
        y = d[0] * t->w[0] + d[1] * t->w[1] + d[2] * t->w[2];
        t->xx += x * x, t->xy += x * y, t->yy += y * y;
    }
    t->det = t->xx * t->yy - t->xy * t->xy;
    return fabs(t->det) > 0.0;
}

/* The tangent gradient of field f at v in t's basis (a least-squares fit over t's
   neighbours of v); 0 where f is INFINITY at v or at a neighbour. */
static int ravac__tangent_gradient(const ravac__mesh *m, const ravac__tangent_fit *t, uint32_t v,
                                   const float *f, double *grad)
{
    const ravac__graph *g = &m->graph;
    const float *p = m->positions + 3 * (size_t)v;
    double r0 = 0.0, r1 = 0.0;
    uint32_t j;
    int l;
    if (f[v] == INFINITY) return 0;
    for (j = g->offsets[v]; j < t->end; ++j) {
        const float *q = m->positions + 3 * (size_t)g->targets[j];
        double d[3], x, y, dv = (double)f[g->targets[j]] - f[v];
        if (f[g->targets[j]] == INFINITY) return 0;
        for (l = 0; l < 3; ++l) d[l] = (double)q[l] - p[l];
        x = d[0] * t->u[0] + d[1] * t->u[1] + d[2] * t->u[2];
        y = d[0] * t->w[0] + d[1] * t->w[1] + d[2] * t->w[2];
        r0 += x * dv, r1 += y * dv;
    }
    grad[0] = (t->yy * r0 - t->xy * r1) / t->det;
    grad[1] = (t->xx * r1 - t->xy * r0) / t->det;
    return 1;
}

/* The summed sines of the turns from gradient l to gradient l + 1 (cyclically), in [-3, 3]. */
static double ravac__turns(double grad[3][2])
{
    double out = 0.0;
    int l;
    for (l = 0; l < 3; ++l) {
        const double *a = grad[l], *b = grad[(l + 1) % 3];
        double la = sqrt(a[0] * a[0] + a[1] * a[1]), lb = sqrt(b[0] * b[0] + b[1] * b[1]);
        if (la > 0.0 && lb > 0.0) out += (a[0] * b[1] - a[1] * b[0]) / (la * lb);
    }
    return out;
}

/* The handedness of mesh m at vertex v for three distance fields f (RAVAC_HANDEDNESS, and
   the dense map's matching): the summed sines of the turns from the tangent gradient of
   field f[l] to that of f[l + 1] (cyclically) about the outward normal (normal: 3 floats
   per vertex). The gradients are least-squares fits over the mesh edges at v. The value,
   in [-3, 3], keeps its sign under any bending and changes it under a reflection; 0 where
   undefined. */
static double ravac__handedness(const ravac__mesh *m, const float *normal, uint32_t v,
                                const float *const *f)
{
    ravac__tangent_fit t;
    double grad[3][2];
    int l;
    if (!ravac__tangent_fit_init(m, normal, v, 0, &t)) return 0.0;
    for (l = 0; l < 3; ++l)
        if (!ravac__tangent_gradient(m, &t, v, f[l], grad[l])) return 0.0;
    return ravac__turns(grad);
}

/* Adds weight |hs[p] - ht[q]| to the ns x nt costs c (row-major): a pair of samples whose
   handedness differs costs more. */
static void ravac__add_handedness(float *c, const double *hs, uint32_t ns, const double *ht,
                                  uint32_t nt, double weight)
{
    uint32_t p, q;
    for (p = 0; p < ns; ++p)
        for (q = 0; q < nt; ++q) c[(size_t)p * nt + q] += (float)(weight * fabs(hs[p] - ht[q]));
}

/* The weight of the handedness term: a cost of RAVAC__HANDEDNESS_WEIGHT g_lmax for the
   largest difference (6). Measured on 7 suites at 0.05 and 0.15 (see the README). */
#ifndef RAVAC__HANDEDNESS_WEIGHT
#define RAVAC__HANDEDNESS_WEIGHT 0.05
#endif

/* A source triplet's region, shared by every map that uses it. */
typedef struct ravac__source_region {
    uint32_t mask;          /* the triplet */
    double area, g_lmax;
    uint32_t *samples, count;
    double *handedness;     /* per sample, with RAVAC_HANDEDNESS (else NULL) */
} ravac__source_region;

/* A vote of one triplet map for its three pairs. */
typedef struct ravac__map_vote {
    uint8_t source[3], target[3];
    float gamma[3];
    int state;              /* 0 not a map, 1 voted, 2 discarded by the area ratio, 3 as a
                               mirror image */
    uint32_t source_samples, target_samples;
} ravac__map_vote;

typedef struct ravac__voting {
    const ravac__side *S, *T;
    const ravac__match_config *cfg;
    const ravac__ranking *ranking;
    int all_maps;                       /* v.4: every map votes, no qualification */
    const uint64_t *generators;
    unsigned char *permutations;        /* per generator: bit p set = permutation p votes */
    size_t generator_count, begin, end; /* the current round */
    ravac__source_region *regions;      /* by the rank of the source triplet */
    uint32_t *region_list;              /* ranks of the source triplets in use */
    size_t region_count;
    ravac__map_vote *votes;             /* 6 per generator */
    size_t *order;                      /* the generators by target triplet (stable) */
    uint32_t *region_target;            /* per task: the target triplet whose region its
                                           target work holds (0: none) */
    double *region_area;                /* per task: that region's area */
    size_t tasks;
    int threaded;
    ravac__sampling_work *source_work, *target_work; /* per task */
    ravac__disks *disks;                /* per task: the source's and the target's covers */
    uint32_t **target_samples;          /* per task */
    float **costs;                      /* per task: RAVAC__MAX_DENSE^2 */
    ravac__sap *sap;                    /* per task */
    uint32_t **row_to_col;              /* per task */
    double **xyz;                       /* per task: 2 * 3 * RAVAC__MAX_DENSE */
    uint32_t **image;                   /* per task: per source sample, its target vertex
                                           (see ravac__dense_images) */
} ravac__voting;

/* The rank of a 3-subset in the combinatorial number system: C(a,1) + C(b,2) + C(c,3). */
static size_t ravac__triplet_rank(uint32_t mask)
{
    uint32_t m[3];
    ravac__members(mask, m);
    return m[0] + (size_t)m[1] * (m[1] - 1) / 2 + (size_t)m[2] * (m[2] - 1) * (m[2] - 2) / 6;
}

static const int ravac__permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                              {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

/* Does map p of generator (A, B) (B permuted by permutation p) vote? Its three pairs must
   be qualified (all maps vote in ablation v.4). */
static int ravac__map_allowed(const ravac__voting *V, uint32_t A, uint32_t B, int p)
{
    uint32_t a[3], b[3];
    int l;
    ravac__members(A, a);
    ravac__members(B, b);
    if (V->all_maps) return 1;
    for (l = 0; l < 3; ++l)
        if (!V->ranking->qualified[a[l] * RAVAC__MAX_MATCH + b[ravac__permutations[p][l]]]) return 0;
    return 1;
}

static void ravac__source_region_task(size_t task, void *context)
{
    ravac__voting *V = (ravac__voting *)context;
    ravac__sampling_work *w = &V->source_work[V->threaded ? task : 0];
    size_t r;
    for (r = task; r < V->region_count; r += V->tasks) {
        ravac__source_region *R = &V->regions[V->region_list[r]];
        uint32_t m[3], first[3];
        int l;
        float radius;
        ravac__members(R->mask, m);
        R->area = ravac__region(V->S, m, NULL, NULL, NULL, 0, w, &R->g_lmax);
        radius = (float)(V->cfg->dense_radius_factor * sqrt(R->area / 3.14159265358979323846));
        for (l = 0; l < 3; ++l) first[l] = V->S->vertex[m[l]];
        R->count = ravac__dense_samples(V->S->shape, w, first, 3, radius, R->samples);
        if (R->handedness) { /* the map's source fields are the triplet's, in member order */
            const float *fs[3];
            uint32_t p;
            for (l = 0; l < 3; ++l) fs[l] = V->S->field[m[l]];
            for (p = 0; p < R->count; ++p)
                R->handedness[p] = ravac__handedness(&V->S->shape->mesh, V->S->normal, R->samples[p], fs);
        }
    }
}

/* The summed differences between a source point's distances x to a map's three source
   extremities and kappa times target vertex v's to its three target extremities (fields
   ft): the dense matching's cost of a pair, times 3. */
static double ravac__triplet_gap(const double *x, const float *const *ft, double kappa, uint32_t v)
{
    return fabs(x[0] - kappa * ft[0][v]) + fabs(x[1] - kappa * ft[1][v]) + fabs(x[2] - kappa * ft[2][v]);
}

/* The images of a map's matched source samples (samples[p] matched to target sample
   r2c[p], RAVAC_NO_MATCH: none) into image[p]. Beyond the paper (off with
   RAVAC_SAMPLE_VOTES, which keeps the target sample): the vertex of the target sample's
   cell (tw's, see ravac__cells) whose distances to the map's three target extremities,
   scaled by kappa, differ least from the source sample's (summed), the target sample
   itself unless another is strictly nearer. The forced pairs (p < 3, extremity to
   extremity) keep theirs. A vote then reads the distortion of the map at the target
   surface, not at the target's samples: the samples of two meshes fall at corresponding
   places only where their numberings correspond (the next sample is the lowest-numbered
   uncovered vertex), so a sample's image lay up to a sampling radius from the nearest
   target sample, by an amount that moved with the vertex numbering and the meshing.
   Measured in the README ("Votes at the surface"). */
static void ravac__dense_images(const ravac__sampling_work *tw, const uint32_t *samples, uint32_t ns,
                                const uint32_t *ts, const uint32_t *r2c, const float *const *fs,
                                const float *const *ft, double kappa, uint32_t *image)
{
    uint32_t p, j;
    for (p = 0; p < ns; ++p) {
        uint32_t q = r2c[p], best;
        double x[3], best_d;
        if (q == RAVAC_NO_MATCH) continue;
        best = image[p] = ts[q];
        if (!tw->cell_start || p < 3) continue;
        for (j = 0; j < 3; ++j) x[j] = fs[j][samples[p]];
        best_d = ravac__triplet_gap(x, ft, kappa, best);
        for (j = tw->cell_start[q]; j < tw->cell_start[q + 1]; ++j) {
            double d = ravac__triplet_gap(x, ft, kappa, tw->cell_list[j]);
            if (d < best_d) best_d = d, best = tw->cell_list[j];
        }
        image[p] = best;
    }
}

/* The dense matching of one map and its three votes (sections 5.3, 5.4). The cost of a
   pair of samples is the distortion over the map's three pairs, target distances scaled
   by kappa; the three extremity pairs are forced. Votes are exp(-distortion of the pair
   over the dense map, at the sample's image (ravac__dense_images)), distances divided by
   the source triplet's g_lmax.
   Beyond the paper (off with RAVAC_INTRINSIC_ONLY): a map whose dense pairs fit better by
   a similarity with a reflection than by one with a proper rotation maps the region onto
   its mirror image (a left limb onto a right one) and does not vote. Measured over 12
   suites (at most 6 pairs each): mean extremity D_grd 0.149 with the test, 0.196 without;
   requiring a margin either way (0.05, -0.03) did worse. */
static void ravac__vote_map(ravac__voting *V, size_t task, const ravac__source_region *R,
                            const uint32_t *a, const uint32_t *b, double kappa, uint32_t nt,
                            ravac__map_vote *out)
{
    const uint32_t *ts = V->target_samples[task];
    uint32_t p, q, l, ns = R->count, *r2c = V->row_to_col[task], *image = V->image[task];
    float *c = V->costs[task];
    const float *fs[3], *ft[3];
    ravac__matrix cost;
    ravac__assign_pair forced[3];
    for (l = 0; l < 3; ++l) {
        fs[l] = V->S->field[a[l]];
        ft[l] = V->T->field[b[l]];
        forced[l].row = forced[l].col = l;
    }
    for (p = 0; p < ns; ++p) {
        double x[3];
        for (l = 0; l < 3; ++l) x[l] = fs[l][R->samples[p]];
        for (q = 0; q < nt; ++q) c[(size_t)p * nt + q] = (float)(ravac__triplet_gap(x, ft, kappa, ts[q]) / 3.0);
    }
    if (R->handedness) { /* RAVAC_HANDEDNESS */
        const double *hs = R->handedness;
        double *ht = V->xyz[task], weight = RAVAC__HANDEDNESS_WEIGHT * R->g_lmax / 6.0;
        for (q = 0; q < nt; ++q)
            ht[q] = ravac__handedness(&V->T->shape->mesh, V->T->normal, ts[q], ft);
        ravac__add_handedness(c, hs, ns, ht, nt, weight);
    }
    cost.data = c;
    cost.rows = ns;
    cost.cols = nt;
    if (ravac__sap_solve(&V->sap[task], &cost, forced, 3, r2c, NULL) != RAVAC_OK) return;
    out->source_samples = ns;
    out->target_samples = nt;
    for (l = 0; l < 3; ++l) {
        out->source[l] = (uint8_t)a[l];
        out->target[l] = (uint8_t)b[l];
    }
    if (!(V->cfg->flags & RAVAC_INTRINSIC_ONLY)) { /* orientation (see above) */
        double *x = V->xyz[task], *y = x + 3 * RAVAC__MAX_DENSE, proper, mirrored;
        const float *ps = V->S->shape->mesh.positions, *pt = V->T->shape->mesh.positions;
        uint32_t used = 0, k;
        for (p = 0; p < ns; ++p) {
            if (r2c[p] == RAVAC_NO_MATCH) continue;
            for (k = 0; k < 3; ++k) {
                x[3 * used + k] = ps[(size_t)R->samples[p] * 3 + k];
                y[3 * used + k] = pt[(size_t)ts[r2c[p]] * 3 + k];
            }
            ++used;
        }
        proper = ravac__fits(x, y, used, &mirrored);
        if (proper > mirrored) {
            out->state = 3;
            return;
        }
    }
    ravac__dense_images(&V->target_work[task], R->samples, ns, ts, r2c, fs, ft, kappa, image);
    for (l = 0; l < 3; ++l) {
        double sum = 0.0;
        uint32_t used = 0;
        for (p = 0; p < ns; ++p) {
            if (r2c[p] == RAVAC_NO_MATCH || p == l) continue;
            sum += fabs(fs[l][R->samples[p]] - kappa * ft[l][image[p]]);
            ++used;
        }
        out->gamma[l] = (float)exp(-(used ? sum / used : 0.0) / (V->cfg->vote_scale * R->g_lmax));
    }
    out->state = 1;
}

/* All maps of one generator: the target region once, then per allowed permutation the
   scale, the area test, the target samples and the vote. */
static void ravac__vote_generator(ravac__voting *V, size_t task, size_t g)
{
    size_t slot = V->threaded ? task : 0;
    ravac__sampling_work *w = &V->target_work[slot];
    uint32_t A = RAVAC__SOURCE_MASK(V->generators[g]), B = RAVAC__TARGET_MASK(V->generators[g]);
    uint32_t a[3], b[3];
    const ravac__source_region *R = &V->regions[ravac__triplet_rank(A)];
    double t_area = -1.0, t_lmax; /* t_lmax: the region's g_lmax, not used here */
    int p;
    ravac__members(A, a);
    ravac__members(B, b);
    for (p = 0; p < 6; ++p) {
        const int *perm = ravac__permutations[p];
        ravac__map_vote *out = &V->votes[g * 6 + (size_t)p];
        uint32_t bp[3], first[3], nt, l;
        double kappa = 0.0, ratio;
        out->state = 0;
        if (!(V->permutations[g] >> p & 1u)) continue;
        for (l = 0; l < 3; ++l) bp[l] = b[perm[l]];
        for (l = 0; l < 3; ++l) {
            uint32_t m = (l + 1) % 3;
            kappa += ravac__g(V->S, a[l], a[m]) / ravac__g(V->T, bp[l], bp[m]);
        }
        kappa /= 3.0;
        if (!(kappa > 0.0) || kappa == INFINITY || !(R->area > 0.0)) continue;
        if (t_area < 0.0) { /* the region of B: the last one of this task's work, mostly */
            if (V->region_target[slot] != B) {
                V->region_area[slot] = ravac__region(V->T, b, NULL, NULL, NULL, 0, w, &t_lmax);
                V->region_target[slot] = B;
            }
            t_area = V->region_area[slot];
        }
        ratio = t_area * kappa * kappa / R->area;
        if (ratio > V->cfg->region_area_ratio || ratio * V->cfg->region_area_ratio < 1.0) {
            out->state = 2;
            continue;
        }
        for (l = 0; l < 3; ++l) first[l] = V->T->vertex[bp[l]];
        nt = ravac__dense_samples(V->T->shape, w, first, 3,
                                  (float)(V->cfg->dense_radius_factor * sqrt(R->area / 3.14159265358979323846) / kappa),
                                  V->target_samples[slot]);
        ravac__vote_map(V, slot, R, a, bp, kappa, nt, out);
    }
}

/* A task's share of the round: a contiguous run of the generators in target order, so
   that consecutive generators mostly share their target triplet, whose region is then
   computed once (tosca-hires michael0 -> michael1: 602 regions instead of 3324). Each
   generator's votes go to its own slots, merged later in generator order: the order of
   the work does not change the result. */
static void ravac__vote_task(size_t task, void *context)
{
    ravac__voting *V = (ravac__voting *)context;
    size_t k, span = V->end - V->begin;
    for (k = V->begin + span * task / V->tasks; k < V->begin + span * (task + 1) / V->tasks; ++k)
        ravac__vote_generator(V, task, V->order[k]);
}

/* Per-task buffers of the voting loop (one set without threads). */
static ravac_status ravac__voting_buffers(ravac__voting *V, ravac__pool *pool)
{
    size_t t, slots = V->threaded ? V->tasks : 1;
    uint32_t ns = V->S->shape->mesh.vertex_count, nt = V->T->shape->mesh.vertex_count, k;
    V->source_work = RAVAC__ALLOC(pool, ravac__sampling_work, slots);
    V->target_work = RAVAC__ALLOC(pool, ravac__sampling_work, slots);
    V->target_samples = RAVAC__ALLOC(pool, uint32_t *, slots);
    V->costs = RAVAC__ALLOC(pool, float *, slots);
    V->sap = RAVAC__ALLOC(pool, ravac__sap, slots);
    V->row_to_col = RAVAC__ALLOC(pool, uint32_t *, slots);
    V->xyz = RAVAC__ALLOC(pool, double *, slots);
    V->image = RAVAC__ALLOC(pool, uint32_t *, slots);
    V->region_target = RAVAC__ALLOC(pool, uint32_t, slots);
    V->region_area = RAVAC__ALLOC(pool, double, slots);
    V->disks = RAVAC__ALLOC(pool, ravac__disks, 2 * slots);
    if (!V->disks || !V->source_work || !V->target_work || !V->target_samples || !V->costs || !V->sap ||
        !V->row_to_col || !V->xyz || !V->image || !V->region_target || !V->region_area)
        return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(V->region_target, 0, slots * sizeof *V->region_target);
    for (t = 0; t < slots; ++t) {
        if (ravac__sampling_work_init(&V->source_work[t], ns, pool) != RAVAC_OK ||
            ravac__sampling_work_init(&V->target_work[t], nt, pool) != RAVAC_OK ||
            ravac__sap_init(&V->sap[t], RAVAC__MAX_DENSE, RAVAC__MAX_DENSE, pool) != RAVAC_OK ||
            ravac__disks_init(&V->disks[2 * t], ns, pool) != RAVAC_OK ||
            ravac__disks_init(&V->disks[2 * t + 1], nt, pool) != RAVAC_OK)
            return RAVAC_ERROR_OUT_OF_MEMORY;
        V->disks[2 * t].late = V->disks[2 * t + 1].late = RAVAC__VOTING_DISK_LATE;
        if (V->cfg->flags & RAVAC_NUMBERING_FREE) { /* see ravac__region_order */
            V->source_work[t].keys = RAVAC__ALLOC(pool, uint64_t, 2 * (size_t)ns);
            V->target_work[t].keys = RAVAC__ALLOC(pool, uint64_t, 2 * (size_t)nt);
            if (!V->source_work[t].keys || !V->target_work[t].keys) return RAVAC_ERROR_OUT_OF_MEMORY;
        }
        for (k = 0; k < 2; ++k) { /* each cache's chunk, given before the tasks run */
            ravac__disks *d = &V->disks[2 * t + k];
            size_t room = RAVAC__VOTING_DISK_BUDGET * (size_t)(k ? nt : ns) / slots;
            if (!ravac__run_room(&d->chunks, NULL, room, room, pool)) return RAVAC_ERROR_OUT_OF_MEMORY;
            d->fixed = 1;
        }
        V->source_work[t].disks = &V->disks[2 * t];
        V->target_work[t].disks = &V->disks[2 * t + 1];
        if (!(V->cfg->flags & RAVAC_SAMPLE_VOTES)) { /* the target samples' cells */
            ravac__sampling_work *w = &V->target_work[t];
            w->owner = RAVAC__ALLOC(pool, uint32_t, nt);
            w->cell_list = RAVAC__ALLOC(pool, uint32_t, nt);
            w->cell_start = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE + 1);
            if (!w->owner || !w->cell_list || !w->cell_start) return RAVAC_ERROR_OUT_OF_MEMORY;
        }
        V->target_samples[t] = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE);
        V->costs[t] = RAVAC__ALLOC(pool, float, (size_t)RAVAC__MAX_DENSE * RAVAC__MAX_DENSE);
        V->row_to_col[t] = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE);
        V->xyz[t] = RAVAC__ALLOC(pool, double, 6 * (size_t)RAVAC__MAX_DENSE);
        V->image[t] = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE);
        if (!V->target_samples[t] || !V->costs[t] || !V->row_to_col[t] || !V->xyz[t] || !V->image[t])
            return RAVAC_ERROR_OUT_OF_MEMORY;
    }
    return RAVAC_OK;
}

/* A candidate triplet map of the plan. */
typedef struct ravac__planned_map {
    double score;          /* summed ranking estimates of its three pairs, plus the
                              triangle's own distortion (ravac__triplet_distortion) */
    uint32_t generator, rank;
    int permutation;
} ravac__planned_map;

static int ravac__planned_compare(const void *pa, const void *pb)
{
    const ravac__planned_map *a = (const ravac__planned_map *)pa, *b = (const ravac__planned_map *)pb;
    if (a->rank != b->rank) return a->rank < b->rank ? -1 : 1;
    if (a->score != b->score) return a->score < b->score ? -1 : 1;
    if (a->generator != b->generator) return a->generator < b->generator ? -1 : 1;
    return a->permutation - b->permutation;
}

/* The weight of a triplet map's own distortion in the plan's score (0: the summed ranking
   estimates alone, as before). See the README's "The triangle's shape". */
#ifndef RAVAC__PLAN_SHAPE_WEIGHT
#define RAVAC__PLAN_SHAPE_WEIGHT 1.0
#endif

/* How far the map a -> b (b permuted by permutation p) bends its own triangle: the mean
   over its three sides of |g_S / m_S - g_T / m_T|, each shape's side divided by that
   shape's longest side (m_S, m_T), as the ranking's estimates are normalised. The
   estimates judge each pair by the best maps of 2 to 5 pairs anywhere, so alike parts
   (four hooves, two hands) get alike estimates, and the least summed estimates can prefer
   a map that crosses the triangle (a front hoof for a hind one); the triangle's own sides
   tell those maps apart (not a mirror image, which the voting's fits decide). 0 when a
   shape's longest side is 0 or infinite (extremities of separate components). */
static double ravac__triplet_distortion(const ravac__voting *V, const uint32_t *a,
                                        const uint32_t *b, int p)
{
    double gs[3], gt[3], ms = 0.0, mt = 0.0, d = 0.0;
    int l;
    for (l = 0; l < 3; ++l) {
        int k = (l + 1) % 3;
        gs[l] = ravac__g(V->S, a[l], a[k]);
        gt[l] = ravac__g(V->T, b[ravac__permutations[p][l]], b[ravac__permutations[p][k]]);
        if (gs[l] > ms) ms = gs[l];
        if (gt[l] > mt) mt = gt[l];
    }
    if (!(ms > 0.0 && mt > 0.0) || ms == INFINITY || mt == INFINITY) return 0.0;
    for (l = 0; l < 3; ++l) d += fabs(gs[l] / ms - gt[l] / mt);
    return d / 3.0;
}

/* Every allowed map, then (unless every map votes, v.4) the max_maps_per_triplet of each
   source triplet with the least score: the summed ranking estimates of its three pairs
   plus RAVAC__PLAN_SHAPE_WEIGHT times the triangle's own distortion (not in the paper,
   where every qualified map votes). */
static ravac_status ravac__plan_maps(ravac__voting *V, const ravac__keyset *G3,
                                     ravac__planned_map **out, size_t *count, ravac__pool *pool)
{
    size_t g, n = 0, kept = 0, i, run;
    ravac__planned_map *m = *out = RAVAC__ALLOC(pool, ravac__planned_map, G3->count * 6 + 1);
    if (!m) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (g = 0; g < G3->count; ++g) {
        uint32_t A = RAVAC__SOURCE_MASK(G3->list[g]), B = RAVAC__TARGET_MASK(G3->list[g]), a[3], b[3];
        int p, l;
        ravac__members(A, a);
        ravac__members(B, b);
        for (p = 0; p < 6; ++p) {
            if (!ravac__map_allowed(V, A, B, p)) continue;
            m[n].score = 0.0;
            if (!V->all_maps) {
                for (l = 0; l < 3; ++l)
                    m[n].score += V->ranking->estimate[a[l] * RAVAC__MAX_MATCH + b[ravac__permutations[p][l]]];
                m[n].score += RAVAC__PLAN_SHAPE_WEIGHT * ravac__triplet_distortion(V, a, b, p);
            }
            m[n].generator = (uint32_t)g;
            m[n].rank = (uint32_t)ravac__triplet_rank(A);
            m[n].permutation = p;
            ++n;
        }
    }
    if (V->all_maps) {
        *count = n;
        return RAVAC_OK;
    }
    if (ravac__sort(m, n, sizeof *m, ravac__planned_compare, pool) != RAVAC_OK)
        return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0, run = 0; i < n; ++i) {
        run = (i > 0 && m[i - 1].rank == m[i].rank) ? run + 1 : 0; /* maps before, same triplet */
        if (run < V->cfg->max_maps_per_triplet) m[kept++] = m[i];
    }
    *count = kept;
    return RAVAC_OK;
}

/* The generators with at least one planned map (each with a mask of its permutations to
   vote), and the source triplets they use. */
static ravac_status ravac__voting_plan(ravac__voting *V, const ravac__keyset *G3,
                                       uint64_t **list, ravac__pool *pool)
{
    size_t g, i, n = 0, ranks = (size_t)V->S->n * V->S->n * V->S->n / 6 + V->S->n * V->S->n + 1;
    ravac__planned_map *maps = NULL;
    uint32_t *slot;
    ravac_status status = ravac__plan_maps(V, G3, &maps, &n, pool);
    if (status != RAVAC_OK) return status;
    *list = RAVAC__ALLOC(pool, uint64_t, G3->count + 1);
    V->permutations = RAVAC__ALLOC(pool, unsigned char, G3->count + 1);
    slot = RAVAC__ALLOC(pool, uint32_t, G3->count + 1);
    V->regions = RAVAC__ALLOC(pool, ravac__source_region, ranks);
    V->region_list = RAVAC__ALLOC(pool, uint32_t, ranks);
    if (!*list || !V->permutations || !slot || !V->regions || !V->region_list)
        return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(V->regions, 0, ranks * sizeof *V->regions);
    for (g = 0; g < G3->count; ++g) slot[g] = RAVAC_NO_MATCH;
    for (i = 0; i < n; ++i) slot[maps[i].generator] = 0; /* marks the generators in use */
    V->generator_count = V->region_count = 0;
    for (g = 0; g < G3->count; ++g) { /* generator order, so the merge order is fixed */
        uint32_t A = RAVAC__SOURCE_MASK(G3->list[g]);
        size_t rank;
        if (slot[g] == RAVAC_NO_MATCH) continue;
        slot[g] = (uint32_t)V->generator_count;
        V->permutations[V->generator_count] = 0;
        (*list)[V->generator_count++] = G3->list[g];
        rank = ravac__triplet_rank(A);
        if (V->regions[rank].mask) continue;
        V->regions[rank].mask = A;
        V->regions[rank].samples = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE);
        if (!V->regions[rank].samples) return RAVAC_ERROR_OUT_OF_MEMORY;
        if (V->S->normal && V->T->normal) {
            V->regions[rank].handedness = RAVAC__ALLOC(pool, double, RAVAC__MAX_DENSE);
            if (!V->regions[rank].handedness) return RAVAC_ERROR_OUT_OF_MEMORY;
        }
        V->region_list[V->region_count++] = (uint32_t)rank;
    }
    for (i = 0; i < n; ++i) V->permutations[slot[maps[i].generator]] |= (unsigned char)(1u << maps[i].permutation);
    V->generators = *list;
    ravac__free(pool, slot);
    ravac__free(pool, maps);
    return RAVAC_OK;
}

/* Runs the voting and accumulates the vote matrix: gamma_ij = the mean (or, with
   RAVAC_VOTE_SUM, the sum) of the votes of pair (i, j). Votes are merged in generator
   order, so the result does not depend on threads. */
static ravac_status ravac__vote(ravac__voting *V, const ravac__keyset *G3, const ravac_hooks *hooks,
                                double *gamma, ravac_match_stats *stats, ravac__run_chunk **spare,
                                ravac__pool *pool)
{
    uint64_t *list = NULL;
    double count[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH];
    size_t g, x, rounds = 16, r;
    size_t *start, ranks = (size_t)RAVAC__MAX_MATCH * (RAVAC__MAX_MATCH - 1) * (RAVAC__MAX_MATCH - 2) / 6;
    ravac_status status = ravac__voting_plan(V, G3, &list, pool);
    if (status != RAVAC_OK) return status;
    V->order = RAVAC__ALLOC(pool, size_t, V->generator_count + 1);
    start = RAVAC__ALLOC(pool, size_t, ranks + 1);
    if (!V->order || !start) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(start, 0, (ranks + 1) * sizeof *start); /* a counting sort by target triplet */
    for (g = 0; g < V->generator_count; ++g) ++start[ravac__triplet_rank(RAVAC__TARGET_MASK(V->generators[g])) + 1];
    for (x = 0; x < ranks; ++x) start[x + 1] += start[x];
    for (g = 0; g < V->generator_count; ++g)
        V->order[start[ravac__triplet_rank(RAVAC__TARGET_MASK(V->generators[g]))]++] = g;
    ravac__free(pool, start);
    V->tasks = V->generator_count < RAVAC__MU_TASKS ? V->generator_count : RAVAC__MU_TASKS;
    if (V->tasks == 0) V->tasks = 1;
    V->threaded = hooks->parallel_for != NULL;
    V->votes = RAVAC__ALLOC(pool, ravac__map_vote, V->generator_count * 6 + 1);
    if (!V->votes) return RAVAC_ERROR_OUT_OF_MEMORY;
    status = ravac__voting_buffers(V, pool);
    if (status != RAVAC_OK) return status;
    ravac__parallel_for(hooks, V->region_count < V->tasks ? V->region_count : V->tasks,
                        ravac__source_region_task, V);
    for (r = 0; r < rounds; ++r) {
        V->begin = V->generator_count * r / rounds;
        V->end = V->generator_count * (r + 1) / rounds;
        if (V->end > V->begin) ravac__parallel_for(hooks, V->tasks, ravac__vote_task, V);
        if (ravac__progress(hooks, (float)(r + 1) / (float)rounds, "voting"))
            return RAVAC_ERROR_CANCELLED;
    }
    for (x = 0; x < (V->threaded ? V->tasks : 1); ++x) { /* the disks' chunks: spares */
        if (V->disks[2 * x].failed || V->disks[2 * x + 1].failed) return RAVAC_ERROR_OUT_OF_MEMORY;
        ravac__disks_free(&V->disks[2 * x], spare);
        ravac__disks_free(&V->disks[2 * x + 1], spare);
        V->source_work[x].disks = V->target_work[x].disks = NULL; /* plain covers from here */
    }
    for (x = 0; x < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++x) gamma[x] = count[x] = 0.0;
    for (g = 0; g < V->generator_count * 6; ++g) {
        const ravac__map_vote *m = &V->votes[g];
        int l;
        if (m->state == 2) ++stats->maps_discarded;
        if (m->state == 3) ++stats->maps_mirrored;
        if (m->state != 1) continue;
        ++stats->maps_voted;
        stats->dense_source_samples += m->source_samples;
        stats->dense_target_samples += m->target_samples;
        for (l = 0; l < 3; ++l) {
            x = (size_t)m->source[l] * RAVAC__MAX_MATCH + m->target[l];
            gamma[x] += m->gamma[l];
            count[x] += 1.0;
        }
    }
    if (!(V->cfg->flags & RAVAC_VOTE_SUM)) {
        double prior = V->cfg->vote_prior > 0.0 ? V->cfg->vote_prior : 0.0;
        for (x = 0; x < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++x)
            if (count[x] > 0.0) gamma[x] /= count[x] + prior;
    } else { /* sums, scaled to [0,1] by the largest: the jump tests do not change */
        double top = 0.0;
        for (x = 0; x < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++x)
            if (gamma[x] > top) top = gamma[x];
        for (x = 0; top > 0.0 && x < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++x) gamma[x] /= top;
    }
    return RAVAC_OK;
}

/* >>combine ============================================================================ */

/* Section 6: per source extremity, the votes before the first jump larger than
   confidence_jump times the mean consecutive difference are high-confidence; a largest
   one-to-one matching of those at cost 1 - gamma; then, while the sorted confidences of
   the matches show a jump larger than outlier_jump times their mean difference (and than
   RAVAC__OUTLIER_FLOOR, with fewer matches below it than above: RAVAC__OUTLIERS_FEW), the
   least confident match is forbidden and the matching solved again. */

static void ravac__high_confidence(const double *gamma, uint32_t ns, uint32_t nt, double jump,
                                   float *cost)
{
    uint32_t i, j, a, b;
    for (i = 0; i < ns; ++i) {
        double d[RAVAC__MAX_MATCH], zeta;
        uint32_t idx[RAVAC__MAX_MATCH], keep = nt;
        for (j = 0; j < nt; ++j) { /* descending, lower j first on ties */
            double x = gamma[i * RAVAC__MAX_MATCH + j];
            for (b = j; b > 0 && d[b - 1] < x; --b) {
                d[b] = d[b - 1];
                idx[b] = idx[b - 1];
            }
            d[b] = x;
            idx[b] = j;
            cost[i * nt + j] = INFINITY;
        }
        zeta = nt > 1 ? (d[0] - d[nt - 1]) / (nt - 1) : 0.0;
        for (a = 0; a + 1 < nt; ++a)
            if (d[a] - d[a + 1] > jump * zeta) {
                keep = a + 1;
                break;
            }
        for (a = 0; a < keep; ++a)
            if (d[a] > 0.0) cost[i * nt + idx[a]] = (float)(1.0 - d[a]);
    }
}

typedef struct ravac__match_pair {
    uint32_t source, target; /* extremity indices */
    double confidence;
} ravac__match_pair;

/* Matches sorted by confidence, descending (ties: lower source first). */
static void ravac__sort_matches(ravac__match_pair *m, uint32_t n)
{
    uint32_t a, b;
    for (a = 1; a < n; ++a) {
        ravac__match_pair x = m[a];
        for (b = a; b > 0 && (m[b - 1].confidence < x.confidence ||
                              (m[b - 1].confidence == x.confidence && m[b - 1].source > x.source));
             --b)
            m[b] = m[b - 1];
        m[b] = x;
    }
}

/* Beyond the paper: a jump between the sorted confidences of the matches must also exceed
   RAVAC__OUTLIER_FLOOR (confidences are votes in [0, 1]). The paper's relative rule alone
   finds a "jump" in any tight spread: on FAUST tr_reg_000-rot -> tr_reg_000 (a rotated copy
   of the same mesh) all 14 extremity pairs were right, with confidences 0.868-0.931, and
   gaps of 0.014 against 3 times the mean gap of 0.005 removed three of them, one per round.
   Measured (ravac-bench --threads 1 --limit 8 --flags 3; file order / --renumber 1 /
   --renumber 2): 88 pairs of sets 1 and 2, extremity D_grd 0.0595 / 0.0605 / 0.0822 ->
   0.0593 / 0.0605 / 0.0823, pairs 795 / 774 / 801 -> 816 / 797 / 808 (faust, faust-scaled,
   tosca-hires-part: the added pairs are within 0.05 of their truth); 32 hi-res pairs
   unchanged (0.0905, 367 pairs). A floor of 0.05 keeps more (hi-res 367 -> 394 pairs) but
   wrong ones: hi-res 0.0905 -> 0.1071 (centaur-human 0.123 -> 0.175). */
#ifndef RAVAC__OUTLIER_FLOOR
#define RAVAC__OUTLIER_FLOOR 0.02
#endif
/* Beyond the paper: a jump marks outliers only when fewer matches lie below it than above
   it. The paper removes the least confident match while a jump is left, "since an outlier
   match is expected to have small confidence": the few below a jump are the suspects. But a
   jump near the top says that a few matches are unusually sure, not that the rest are
   wrong, and the rule then ate the body of the map one match per round: TOSCA low-res
   horse0 -> horse5, after its one outlier (0.170) went, had nine right matches at
   0.649-0.758 with a gap of 0.053 below the second, and three of them were removed in turn
   (the same pair scaled by 1e-4 kept all nine: the votes moved by 0.01). Measured
   (extremity D_grd / pairs, ravac-bench --threads 1 --limit 8 --flags 3; see the README,
   "Outliers are few"): the 88 pairs of sets (1) and (2) 0.0427 / 815 -> 0.0428 / 828, with
   --renumber 1 0.0428 / 795 -> 0.0429 / 825; the 32 hi-res pairs 0.0659 / 367 -> 0.0659 /
   372, with --renumber 1 0.0603 / 361 -> 0.0566 / 384; 69 pairs of 20 other suites
   (--limit 4) 0.1107 / 663 -> 0.1102 / 700 (bcicp-faust-reg faust-tr_reg_001 -> tr_reg_000
   0.226 / 8 -> 0.083 / 14). 0 restores the paper's rule. */
#ifndef RAVAC__OUTLIERS_FEW
#define RAVAC__OUTLIERS_FEW 1
#endif

/* Is there a consecutive difference larger than jump times the mean difference (and than
   RAVAC__OUTLIER_FLOOR), with fewer matches below it than above it (RAVAC__OUTLIERS_FEW:
   the gaps after match a = n / 2 on, a + 1 above and n - 1 - a below)? */
static int ravac__has_outlier(const ravac__match_pair *m, uint32_t n, double jump)
{
    uint32_t a;
    double zeta;
    if (n < 3) return 0;
    zeta = (m[0].confidence - m[n - 1].confidence) / (n - 1);
    for (a = RAVAC__OUTLIERS_FEW ? n / 2 : 0; a + 1 < n; ++a) {
        double gap = m[a].confidence - m[a + 1].confidence;
        if (gap > jump * zeta && gap > RAVAC__OUTLIER_FLOOR) return 1;
    }
    return 0;
}

/* Beyond the paper: intrinsic symmetries (left and right limbs) give near-equal votes to a
   pair and its mirror twin, and combining may mix them. Among the assignments that replace
   matches by near-equal alternatives (votes within flip_tolerance of the chosen one), the
   one whose extremity positions fit by a similarity transform with a proper rotation
   (no reflection) is kept: an orientation-preserving match, whatever the pose.
   The layout alone is fooled by poses: a raised arm fits the other arm's place better, so
   swapping the two hands of a body, and nothing else, could win. The objective therefore
   also counts the choice's geodesic distortion between all its extremities (a partial swap
   distorts them, a whole mirror flip does not), weighted by RAVAC__FLIP_ISOMETRY_WEIGHT.
   Measured (extremity D_grd, ravac-bench --limit 8 --flags 3): 88 pairs of 16 suites
   0.0884 -> 0.0858 (weights 0.5, 1: 0.0863); 32 pairs of 7 hi-res suites 0.147 -> 0.139.
   Six pairs improved by 0.02-0.19 and one worsened (a human to a gorilla, 0.27 -> 0.49),
   with weight 3. */

#ifndef RAVAC__FLIP_ISOMETRY_WEIGHT
#define RAVAC__FLIP_ISOMETRY_WEIGHT 3.0
#endif
/* The proper fit can still be the better of two poor ones while the choice as a whole fits
   better by a reflection (SCAPE crop-of-mesh012-left-foot -> mesh040: proper residual 0.237,
   mirrored 0.204): a mirror image. The objective adds RAVAC__FLIP_MIRROR_WEIGHT times the
   excess of the proper residual over the mirrored one: the triplet maps' orientation test
   (ravac__vote_map) applied to the whole map. Measured (extremity D_grd, --flags 3):
   - 88 pairs 0.0804 -> 0.0773 with weight 3 (1: 0.0803; 2, 5: 0.0773, 0.0774; 10: 0.0786);
   - 32 hi-res pairs 0.1375 -> 0.1271 (1: 0.1375; 2, 5: 0.1271; 10: 0.1317);
   - pairs changed with 3: that crop 0.360 -> 0.093, hi-res gorilla1 -> victoria0 0.352 ->
     0.045, centaur1 -> michael1 0.329 -> 0.192; one worse, gorilla1 -> michael0 0.436 ->
     0.548. */
#ifndef RAVAC__FLIP_MIRROR_WEIGHT
#define RAVAC__FLIP_MIRROR_WEIGHT 3.0
#endif
/* With more choices than the exhaustive search takes, the local search also starts from
   every match's first alternative: on tosca-hires michael0 -> michael1 (16 matches) the
   search from the combining choice ends in the whole mirror image (extremity D_grd 0.506),
   the second start in the right map (0.015). Measured: 32 hi-res pairs 0.1271 -> 0.1118;
   the 88 pairs of sets 1 and 2 unchanged (0.0773). */
#ifndef RAVAC__FLIP_SECOND_START
#define RAVAC__FLIP_SECOND_START 1
#endif
/* The alternatives of a match are not only its near-equal votes: the target extremities
   the ranking qualified for its source with an estimate within RAVAC__FLIP_ESTIMATE_SLACK of
   the chosen pair's (and of the same kind, tip or centre) are alternatives too. The votes
   of mirror twins can differ widely where the estimates do not: on SCAPE mesh002 -> mesh020
   the true hands got votes 0.13 and 0 against 0.47 and 0.51 for the swapped ones, from few
   maps, with estimates 0.025 and 0.023 against 0.018 and 0.015. The vote given up still
   counts in the objective. Not with RAVAC_HANDEDNESS (estimates cannot tell left from right,
   its votes can). Measured with the chirality term below (extremity D_grd, ravac-bench
   --threads 1 --limit 8 --flags 3; --limit 20 and the dense stages for the partial suites):
   - 88 pairs of sets 1 and 2: 0.0719 -> 0.0614 with slack 0.02 (0.005: 0.0660, 0.01:
     0.0648, 0.03: 0.0726, a FAUST pair flips whole; 0.01 without the chirality 0.0678,
     the chirality alone 0.0803, FAUST tr_reg_007 -> 000 flips whole);
   - 32 hi-res pairs: 0.0985 -> 0.0973 (0.01: 0.0970; 0.01 without the chirality 0.0918);
   - 47 partial pairs: 17 full -> crop 0.036 -> 0.039 (full map 0.051 -> 0.049, false
     matches 0.316 -> 0.292), scape-part 0.083 -> 0.077, tosca-hires-part 0.051 -> 0.028
     (full map 0.053 -> 0.031). With 0.01 the 17 went to 0.065: where the removed foot's
     extremities had won the crop's other foot, the rest of the map followed them (a
     consistent mirror image, where before only the pairs without truth were wrong). */
#ifndef RAVAC__FLIP_ESTIMATE_SLACK
#define RAVAC__FLIP_ESTIMATE_SLACK 0.02
#endif
/* The weight of the chirality term of the objective (ravac__chirality); 0 with
   RAVAC_HANDEDNESS. Measured with the estimate slack 0.01 (88 pairs): 0.15 -> 0.0677, 0.25
   -> 0.0648, 0.4 -> 0.0688; 0.25 without the least-squares mirror penalty
   (RAVAC__FLIP_MIRROR_WEIGHT 0) 0.0660. */
#ifndef RAVAC__FLIP_CHIRALITY_WEIGHT
#define RAVAC__FLIP_CHIRALITY_WEIGHT 0.25
#endif

/* The sides term (ravac__sides_agreement): an intrinsic orientation test of the choice,
   which poses cannot fool. The extrinsic terms above read the layout of the extremity
   positions, and a pose can make the right map look mirrored: on FAUST tr_reg_000 ->
   tr_reg_001 (scaled) its chirality is -0.33 and its proper residual exceeds the mirrored
   one, and the search took the mirror image (extremity D_grd 0.54). Its weight falls
   linearly from RAVAC__FLIP_SIDES_WEIGHT to 0 as the geodesic distortion of the choice made
   without it grows to RAVAC__FLIP_SIDES_GATE: the test needs corresponding witness points,
   which near-isometric shapes have (a mirror image is as isometric as the right map) and
   other classes do not (TOSCA gorilla1 -> michael0: distortion 0.11, and the test would
   swap the feet). The second search starts from the first one's choice and from the
   combining choice, and keeps the better end: from the combining choice alone it stopped
   short on SCAPE mesh012 -> mesh020 (objective 1.03 against 0.38 for the right map).
   Measured (extremity D_grd, ravac-bench --threads 1 --flags 3; --limit 8 for the sets of
   the README's "Vertex order"):
   - the 88 pairs of sets 1 and 2: 0.0593 -> 0.0515 (weight 1.25: 0.0589, 1.75: 0.0515, 2:
     0.0533 with one start); scape 0.097 -> 0.018, tosca-lowres-michael 0.038 -> 0.027,
     tosca-hires-part 0.024 -> 0.019, tosca-lowres-centaur-human 0.078 -> 0.083 (2: 0.102);
   - the 32 hi-res pairs 0.0905 -> 0.0880; all 20 SCAPE pairs 0.111 -> 0.068, all 36
     faust-scaled pairs 0.155 -> 0.062;
   - without the gate and without the filter of the three witness tests (weight 1): the 88
     pairs 0.0643, tosca-lowres-gorilla-human 0.056 -> 0.142. */
#ifndef RAVAC__FLIP_SIDES_WEIGHT
#define RAVAC__FLIP_SIDES_WEIGHT 1.5
#endif

/* The central-order term (ravac__central_agreement): a second intrinsic orientation test.
   From a shape's centre (the vertex of least summed geodesic to all its extremities) the
   geodesics to the extremities leave in directions whose cyclic order about the outward
   normal no bending changes, and a reflection reverses. A mirror twin swapped alone (a
   crop's removed fist taking the other fist) breaks that order against the rest, which
   the sides term cannot see: all its triangles join tips, and no tip lies between two
   twins. A whole mirror image keeps the order (reversed), so the term reads |agreement|
   and leaves whole mirrors to the other terms. Triples whose directions are within
   RAVAC__FLIP_CENTRAL_GAP radians of one another on either shape are left out (their
   order is noise). The two centres correspond only when the shapes show the same parts,
   so the term is on only when at least RAVAC__FLIP_CENTRAL_SHARE of the extremities of
   each shape are matched (a centaur's centre lies on its horse body, a man's on his
   belly). Measured (extremity D_grd, ravac-bench --threads 1 --flags 3):
   - the 88 pairs of sets (1) and (2): 0.0480 -> 0.0427 in file order, 0.0496 -> 0.0428
     and 0.0429 -> 0.0406 with --renumber 1 and 2 (scape-part 0.084 -> 0.040, 0.082 ->
     0.021, 0.078 -> 0.059; tosca-hires-part 0.020 -> 0.011); the 17 full -> crop pairs
     0.033 -> 0.021 (vertex map 0.031 -> 0.021); the 32 hi-res pairs unchanged;
   - but 72 pairs of 20 other suites (--limit 4) 0.105 -> 0.110: tosca-hires cat-horse
     0.127 -> 0.181, cat-wolf 0.088 -> 0.106, cat 0.019 -> 0.032;
   - weight 1 without the share rule: the 88 pairs 0.0457, all 20 SCAPE pairs 0.066 ->
     0.047 (mesh070 -> mesh002 0.405 -> 0.015: 6 of its 11 extremities are matched), but
     tosca-lowres centaur-horse 0.091 -> 0.122 and, with --renumber 1, centaur1 -> michael0
     0.056 -> 0.301; without the gap rule 0.0487, with centres that agree in geodesics to
     the matches (instead of both rules) 0.0548. */
#ifndef RAVAC__FLIP_CENTRAL_WEIGHT
#define RAVAC__FLIP_CENTRAL_WEIGHT 1.0
#endif
#ifndef RAVAC__FLIP_CENTRAL_GAP
#define RAVAC__FLIP_CENTRAL_GAP 0.3
#endif
#ifndef RAVAC__FLIP_CENTRAL_SHARE
#define RAVAC__FLIP_CENTRAL_SHARE 0.7
#endif
#ifndef RAVAC__FLIP_SIDES_GATE
#define RAVAC__FLIP_SIDES_GATE 0.1
#endif
/* The witness points of the path between two extremities a, b: the vertices within
   RAVAC__SIDES_BAND g(a, b) of its midpoint (|g_a - g_b| and g_a + g_b - g(a, b) both at
   most that). One vertex alone gave a weak test (right maps agreed 0.2-0.5): gradients turn
   near the cut locus of a third extremity, and the mean over the band cancels there. */
#ifndef RAVAC__SIDES_BAND
#define RAVAC__SIDES_BAND 0.1
#endif

/* Per shape, h[a][b][c]: the mean handedness (ravac__handedness of the fields a, b, c) over
   the witness points of the path from extremity a to b, which says on which side of that
   path c lies; h[b][a][c] = -h[a][b][c]; 0 where undefined. */
typedef struct ravac__sides {
    float h[RAVAC__MAX_MATCH][RAVAC__MAX_MATCH][RAVAC__MAX_MATCH];
} ravac__sides;

/* The sides table of X (normal: its outward vertex normals). O(n^2 V) for the bands, plus
   the gradients at their vertices. */
static void ravac__sides_build(const ravac__side *X, const float *normal, ravac__sides *t)
{
    const ravac__mesh *m = &X->shape->mesh;
    uint32_t a, b, c, v, n = X->n;
    memset(t, 0, sizeof *t);
    for (a = 0; a < n; ++a)
        for (b = a + 1; b < n; ++b) {
            const float *fa = X->field[a], *fb = X->field[b];
            double gab = ravac__g(X, a, b), delta = RAVAC__SIDES_BAND * gab, best = INFINITY;
            double sum[RAVAC__MAX_MATCH];
            uint32_t count = 0, mid = RAVAC_NO_MATCH;
            if (gab == INFINITY) continue;
            for (v = 0; v < m->vertex_count; ++v) /* the midpoint */
                if (fa[v] != INFINITY && fb[v] != INFINITY) {
                    double x = fabs((double)fa[v] - fb[v]) + fabs((double)fa[v] + fb[v] - gab);
                    if (x < best) best = x, mid = v;
                }
            if (mid == RAVAC_NO_MATCH) continue;
            for (c = 0; c < n; ++c) sum[c] = 0.0;
            for (v = 0; v < m->vertex_count; ++v) {
                ravac__tangent_fit tf;
                double grad[3][2];
                if (fa[v] == INFINITY || fb[v] == INFINITY) continue;
                if (v != mid && !(fabs((double)fa[v] - fb[v]) <= delta &&
                                  (double)fa[v] + fb[v] - gab <= delta))
                    continue;
                ++count;
                if (!ravac__tangent_fit_init(m, normal, v, 0, &tf) ||
                    !ravac__tangent_gradient(m, &tf, v, fa, grad[0]) ||
                    !ravac__tangent_gradient(m, &tf, v, fb, grad[1]))
                    continue;
                for (c = 0; c < n; ++c)
                    if (c != a && c != b && ravac__tangent_gradient(m, &tf, v, X->field[c], grad[2]))
                        sum[c] += ravac__turns(grad);
            }
            for (c = 0; c < n; ++c)
                if (c != a && c != b) {
                    t->h[a][b][c] = (float)(sum[c] / count);
                    t->h[b][a][c] = -t->h[a][b][c];
                }
        }
}

typedef struct ravac__flip_search {
    const ravac__side *S, *T;
    const double *gamma;
    uint32_t n, source[RAVAC__MAX_MATCH];
    double top[RAVAC__MAX_MATCH]; /* the vote of each match's combining choice */
    uint32_t n0;            /* the number of matches before any was dropped (ravac__flip_drop) */
    double dropped;         /* the relative votes given up by the matches dropped */
    uint32_t options[RAVAC__MAX_MATCH][RAVAC__MAX_MATCH], option_count[RAVAC__MAX_MATCH];
    uint32_t target[RAVAC__MAX_MATCH];
    double x[3 * RAVAC__MAX_MATCH];
    double chirality;       /* the weight of the chirality term (0 with RAVAC_HANDEDNESS) */
    const ravac__sides *sides_s, *sides_t; /* NULL without normals */
    double sides;           /* the weight of the sides term */
    int sides_local;        /* its votes weighted by each triangle's own distortion (the
                               guided start: RAVAC__FLIP_GUIDED_WEIGHT) */
    uint32_t part[RAVAC__MAX_MATCH]; /* per target extremity: its part (ravac__flip_parts) */
    uint32_t part_s[RAVAC__MAX_MATCH]; /* per source extremity: its part (ravac__flip_source_parts) */
    double central;         /* the weight of the central-order term (0: off) */
    double theta_s[RAVAC__MAX_MATCH], theta_t[RAVAC__MAX_MATCH]; /* directions at the centres */
    unsigned char theta_ok_s[RAVAC__MAX_MATCH], theta_ok_t[RAVAC__MAX_MATCH];
} ravac__flip_search;

static void ravac__extremity_position(const ravac__side *side, uint32_t e, double *p)
{
    const float *q = side->shape->mesh.positions + 3 * (size_t)side->vertex[e];
    p[0] = q[0];
    p[1] = q[1];
    p[2] = q[2];
}

/* The scale of matches: kappa with kappa * target geodesic ~ source geodesic, the ratio of
   their summed pairwise geodesics (1 without any). */
static double ravac__pair_scale(const ravac__side *S, const ravac__side *T,
                                const ravac__match_pair *m, uint32_t count)
{
    double gs = 0.0, gt = 0.0;
    uint32_t a, b;
    for (a = 0; a < count; ++a)
        for (b = a + 1; b < count; ++b) {
            double x = ravac__g(S, m[a].source, m[b].source), y = ravac__g(T, m[a].target, m[b].target);
            if (x != INFINITY && y != INFINITY) gs += x, gt += y;
        }
    return gs > 0.0 && gt > 0.0 ? gs / gt : 1.0;
}

/* The geodesic distortion of matches m: sum |g_S - kappa g_T| / sum g_S over their pairs
   (pairs between components left out), kappa their scale (ravac__pair_scale); 0 when
   either sum is 0. */
static double ravac__match_distortion(const ravac__side *S, const ravac__side *T,
                                      const ravac__match_pair *m, uint32_t count)
{
    double gs = 0.0, gt = 0.0, deviation = 0.0, kappa = ravac__pair_scale(S, T, m, count), a, b;
    uint32_t i, j;
    for (i = 0; i < count; ++i)
        for (j = i + 1; j < count; ++j) {
            a = ravac__g(S, m[i].source, m[j].source);
            b = ravac__g(T, m[i].target, m[j].target);
            if (a == INFINITY || b == INFINITY) continue; /* other components */
            gs += a;
            gt += b;
            deviation += fabs(a - kappa * b);
        }
    return gs > 0.0 && gt > 0.0 ? deviation / gs : 0.0;
}

/* The choice of f as matches (m: RAVAC__MAX_MATCH of them; the confidences 0). */
static void ravac__flip_matches(const ravac__flip_search *f, ravac__match_pair *m)
{
    uint32_t i;
    memset(m, 0, RAVAC__MAX_MATCH * sizeof *m); /* only n are read, which GCC 12 cannot tell */
    for (i = 0; i < f->n; ++i) m[i].source = f->source[i], m[i].target = f->target[i];
}

/* The geodesic distortion of a choice: the summed |g_S - kappa g_T| over all pairs of its
   matches, kappa the ratio of the summed geodesics, relative to the summed g_S. */
static double ravac__flip_distortion(const ravac__flip_search *f)
{
    ravac__match_pair m[RAVAC__MAX_MATCH];
    ravac__flip_matches(f, m);
    return ravac__match_distortion(f->S, f->T, m, f->n);
}

/* The signed volume of the tetrahedron (a, b, c, d), times 6. */
static double ravac__volume4(const double *a, const double *b, const double *c, const double *d)
{
    double u[3], v[3], w[3];
    int k;
    for (k = 0; k < 3; ++k) u[k] = b[k] - a[k], v[k] = c[k] - a[k], w[k] = d[k] - a[k];
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/* The chirality agreement of n matched points x -> y, in [-1, 1]: over every four matches,
   +1 when the two tetrahedra have the same orientation, -1 when not, weighted by the smaller
   of their volumes (relative to the cube of each set's spread: flat quadruples hardly
   count). A proper map of a rigid layout gives 1, a mirror image -1; an articulated limb
   turns only the quadruples that contain it, which is why this survives poses that fool a
   single fit of the whole layout. */
static double ravac__chirality(const double *x, const double *y, uint32_t n)
{
    double cx[3] = {0.0, 0.0, 0.0}, cy[3] = {0.0, 0.0, 0.0}, sx = 0.0, sy = 0.0;
    double agree = 0.0, total = 0.0;
    uint32_t i, j, l, q;
    int k;
    for (i = 0; i < n; ++i)
        for (k = 0; k < 3; ++k) cx[k] += x[3 * i + k] / n, cy[k] += y[3 * i + k] / n;
    for (i = 0; i < n; ++i)
        for (k = 0; k < 3; ++k) {
            sx += (x[3 * i + k] - cx[k]) * (x[3 * i + k] - cx[k]);
            sy += (y[3 * i + k] - cy[k]) * (y[3 * i + k] - cy[k]);
        }
    if (!(sx > 0.0) || !(sy > 0.0)) return 0.0;
    sx = pow(sx / n, 1.5);
    sy = pow(sy / n, 1.5);
    for (i = 0; i < n; ++i)
        for (j = i + 1; j < n; ++j)
            for (l = j + 1; l < n; ++l)
                for (q = l + 1; q < n; ++q) {
                    double vs = ravac__volume4(x + 3 * i, x + 3 * j, x + 3 * l, x + 3 * q) / sx;
                    double vt = ravac__volume4(y + 3 * i, y + 3 * j, y + 3 * l, y + 3 * q) / sy;
                    double w = fabs(vs) < fabs(vt) ? fabs(vs) : fabs(vt);
                    agree += vs * vt > 0.0 ? w : -w;
                    total += w;
                }
    return total > 0.0 ? agree / total : 0.0;
}

/* A vote of three matches s[0..3) -> t[0..3): +1 when they agree, -1 when not, 0 when
   undefined (left out); *weight gets its weight. */
typedef int (*ravac__triple_vote)(const ravac__flip_search *f, const uint32_t *s, const uint32_t *t,
                                  double *weight);

/* How far the geodesics of a triangle s -> t agree: 1 - their distortion (summed |g_S - kappa
   g_T| over its three sides, relative to its summed g_S) / RAVAC__FLIP_SIDES_GATE; at most
   1, not positive when they disagree by the gate or more or are undefined. */
static double ravac__triangle_agreement(const ravac__flip_search *f, const uint32_t *s,
                                        const uint32_t *t, double kappa)
{
    double gs = 0.0, deviation = 0.0;
    int q;
    for (q = 0; q < 3; ++q) {
        double a = ravac__g(f->S, s[q], s[(q + 1) % 3]), b = ravac__g(f->T, t[q], t[(q + 1) % 3]);
        gs += a;
        deviation += fabs(a - kappa * b);
    }
    return gs > 0.0 && gs != INFINITY ? 1.0 - deviation / gs / RAVAC__FLIP_SIDES_GATE : 0.0;
}

/* The weighted sum of the votes of every three matches (in index order) into *agree, and
   of their weights into *total. With kappa > 0 each weight is also multiplied by the
   triangle's ravac__triangle_agreement at that scale, and triangles without a positive one
   are left out. */
static void ravac__triple_votes(const ravac__flip_search *f, ravac__triple_vote vote, double kappa,
                                double *agree, double *total)
{
    uint32_t i, j, k, s[3], t[3];
    double w, local;
    int v;
    *agree = *total = 0.0;
    for (i = 0; i < f->n; ++i)
        for (j = i + 1; j < f->n; ++j)
            for (k = j + 1; k < f->n; ++k) {
                s[0] = f->source[i], s[1] = f->source[j], s[2] = f->source[k];
                t[0] = f->target[i], t[1] = f->target[j], t[2] = f->target[k];
                if ((v = vote(f, s, t, &w)) == 0) continue;
                if (kappa > 0.0) {
                    if (!((local = ravac__triangle_agreement(f, s, t, kappa)) > 0.0)) continue;
                    w *= local;
                }
                *agree += v > 0 ? w : -w;
                *total += w;
            }
}

/* The sides agreement of a choice, in [-1, 1]: over every three matches a, b, c -> x, y, z
   whose three witness tests agree on each shape (h[a][b][c], h[b][c][a], h[c][a][b] of one
   sign: a well-defined geodesic triangle), +1 when the two triangles turn the same way
   (the signs of the sums agree), -1 when not, weighted by the smaller |sum|. A proper map
   gives 1 whatever the pose, a mirror image -1. */
static int ravac__sides_vote(const ravac__flip_search *f, const uint32_t *s, const uint32_t *t,
                             double *weight)
{
    const ravac__sides *A = f->sides_s, *B = f->sides_t;
    uint32_t a = s[0], b = s[1], c = s[2], x = t[0], y = t[1], z = t[2];
    double s1 = A->h[a][b][c], s2 = A->h[b][c][a], s3 = A->h[c][a][b];
    double t1 = B->h[x][y][z], t2 = B->h[y][z][x], t3 = B->h[z][x][y], hs, ht;
    int ps = (s1 > 0.0) + (s2 > 0.0) + (s3 > 0.0), ms = (s1 < 0.0) + (s2 < 0.0) + (s3 < 0.0);
    int pt = (t1 > 0.0) + (t2 > 0.0) + (t3 > 0.0), mt = (t1 < 0.0) + (t2 < 0.0) + (t3 < 0.0);
    if ((ps != 3 && ms != 3) || (pt != 3 && mt != 3)) return 0; /* a 0 is undefined */
    hs = s1 + s2 + s3;
    ht = t1 + t2 + t3;
    *weight = fabs(hs) < fabs(ht) ? fabs(hs) : fabs(ht);
    return hs * ht > 0.0 ? 1 : -1;
}

/* The sides agreement of f's choice (ravac__sides_vote over every three matches). With
   f->sides_local each triangle's vote is also weighted by its ravac__triangle_agreement
   (kappa: the choice's scale), and triangles that do not agree are left out: the witness
   points of a triangle correspond where its own geodesics do, whatever the rest of the
   shapes (a centaur's human half against a man). */
static double ravac__sides_agreement(const ravac__flip_search *f)
{
    double agree, total, kappa = 0.0;
    if (f->sides_local) {
        ravac__match_pair m[RAVAC__MAX_MATCH];
        ravac__flip_matches(f, m);
        kappa = ravac__pair_scale(f->S, f->T, m, f->n);
    }
    ravac__triple_votes(f, ravac__sides_vote, kappa, &agree, &total);
    return total > 0.0 ? agree / total : 0.0;
}

/* The centre of side X: the vertex of least summed geodesic to all its extremities (lowest
   index on ties); RAVAC_NO_MATCH when none is reached by all. */
static uint32_t ravac__centre(const ravac__side *X)
{
    uint32_t v, e, c = RAVAC_NO_MATCH;
    double best = INFINITY;
    for (v = 0; v < X->shape->mesh.vertex_count; ++v) {
        double sum = 0.0;
        for (e = 0; e < X->n && sum < best; ++e) sum += X->field[e][v];
        if (sum < best) best = sum, c = v;
    }
    return c;
}

/* The directions at vertex c (the angle in c's tangent plane, about the outward normal)
   in which the geodesics to X's extremities leave: minus the gradient of each extremity's
   field, a least-squares fit over c's graph row (its edges and chords). ok[e] is 0 where
   undefined. */
static void ravac__central_directions(const ravac__side *X, const float *normal, uint32_t c,
                                      double *theta, unsigned char *ok)
{
    ravac__tangent_fit t;
    double grad[2];
    uint32_t e;
    for (e = 0; e < X->n; ++e) ok[e] = 0;
    if (c == RAVAC_NO_MATCH || !ravac__tangent_fit_init(&X->shape->mesh, normal, c, 1, &t)) return;
    for (e = 0; e < X->n; ++e)
        if (ravac__tangent_gradient(&X->shape->mesh, &t, c, X->field[e], grad) &&
            grad[0] * grad[0] + grad[1] * grad[1] > 0.0) {
            theta[e] = atan2(-grad[1], -grad[0]);
            ok[e] = 1;
        }
}

/* An angle difference in [0, 2 pi). */
static double ravac__turn_angle(double a)
{
    const double two_pi = 6.28318530717958647692;
    a = fmod(a, two_pi);
    return a < 0.0 ? a + two_pi : a;
}

/* The cyclic order of three directions (+1: b before c, turning counterclockwise from a;
   else -1), and in *gap the least of the three angles between neighbours. */
static int ravac__cyclic_order(double a, double b, double c, double *gap)
{
    const double two_pi = 6.28318530717958647692;
    double x = ravac__turn_angle(b - a), y = ravac__turn_angle(c - a);
    double lo = x < y ? x : y, hi = x < y ? y : x, least = lo;
    if (hi - lo < least) least = hi - lo;
    if (two_pi - hi < least) least = two_pi - hi;
    *gap = least;
    return x < y ? 1 : -1;
}

/* The central-order agreement of a choice, in [0, 1]: over every three matches whose
   directions are defined and more than RAVAC__FLIP_CENTRAL_GAP apart on both shapes, +1
   when their cyclic orders about the two centres agree, -1 when not, weighted by the
   smaller least gap; the absolute value of the weighted mean (1 without such triples). */
static int ravac__central_vote(const ravac__flip_search *f, const uint32_t *s, const uint32_t *t,
                               double *weight)
{
    double gs, gt;
    int os, ot;
    if (!f->theta_ok_s[s[0]] || !f->theta_ok_s[s[1]] || !f->theta_ok_s[s[2]] ||
        !f->theta_ok_t[t[0]] || !f->theta_ok_t[t[1]] || !f->theta_ok_t[t[2]])
        return 0;
    os = ravac__cyclic_order(f->theta_s[s[0]], f->theta_s[s[1]], f->theta_s[s[2]], &gs);
    ot = ravac__cyclic_order(f->theta_t[t[0]], f->theta_t[t[1]], f->theta_t[t[2]], &gt);
    *weight = gs < gt ? gs : gt;
    if (*weight < RAVAC__FLIP_CENTRAL_GAP) return 0;
    return os == ot ? 1 : -1;
}

static double ravac__central_agreement(const ravac__flip_search *f)
{
    double agree, total;
    ravac__triple_votes(f, ravac__central_vote, 0.0, &agree, &total);
    return total > 0.0 ? fabs(agree) / total : 1.0;
}

/* The objective of a choice: the relative residual of the proper fit, plus the mean
   relative vote given up against the combining choice (so that votes still count; a match
   dropped gives up all of its vote, and the mean is over the matches before any drop), plus
   the weighted geodesic distortion, plus the weighted excess of the proper residual over
   the mirrored one, plus the weighted sides disagreement (1 - sides) / 2, plus the
   weighted chirality disagreement (1 - chirality) / 2, plus the weighted central-order
   disagreement 1 - agreement, halved. These three are not negative and cost O(n^3),
   O(n^4) and O(n^3): each is added only when the rest is below bound (the caller's best so
   far), else the rest is returned, which the caller rejects all the same. */
static double ravac__flip_fit(const ravac__flip_search *f, double bound)
{
    double y[3 * RAVAC__MAX_MATCH] = {0.0}, loss = 0.0, proper, mirrored, fit;
    uint32_t k;
    for (k = 0; k < f->n; ++k) {
        ravac__extremity_position(f->T, f->target[k], y + 3 * k);
        if (f->top[k] > 0.0)
            loss += (f->top[k] - f->gamma[f->source[k] * RAVAC__MAX_MATCH + f->target[k]]) / f->top[k];
    }
    proper = ravac__fits(f->x, y, f->n, &mirrored);
    fit = proper + (loss + f->dropped) / f->n0 +
          RAVAC__FLIP_ISOMETRY_WEIGHT * ravac__flip_distortion(f) +
          (proper > mirrored ? RAVAC__FLIP_MIRROR_WEIGHT * (proper - mirrored) : 0.0);
    if (f->sides > 0.0 && fit < bound) fit += f->sides * 0.5 * (1.0 - ravac__sides_agreement(f));
    if (f->chirality > 0.0 && fit < bound)
        fit += f->chirality * 0.5 * (1.0 - ravac__chirality(f->x, y, f->n));
    if (f->central > 0.0 && fit < bound)
        fit += f->central * 0.5 * (1.0 - ravac__central_agreement(f));
    return fit;
}

static int ravac__is_option(const ravac__flip_search *f, uint32_t i, uint32_t t)
{
    uint32_t k;
    for (k = 0; k < f->option_count[i]; ++k)
        if (f->options[i][k] == t) return 1;
    return 0;
}

static void ravac__flip_swap(ravac__flip_search *f, uint32_t i, uint32_t j)
{
    uint32_t t = f->target[i];
    f->target[i] = f->target[j];
    f->target[j] = t;
}

/* One step of the local search: the best of every single move (a match takes a free
   alternative) and every swap of two matches' targets (each within its options); when none
   lowers the fit, the best of every two disjoint swaps at once (when there are at most
   RAVAC__FLIP_DOUBLE_SWAPS swaps). 0 when nothing lowers the fit. A body's feet swapped
   left for right are two swaps, heels and toes, and either one alone distorts more than
   both: on SCAPE mesh012 -> mesh020 the search stopped there (extremity D_grd 0.430),
   while the right map fitted better (objective 0.385 against 0.478). Measured (extremity
   D_grd, ravac-bench --threads 1 --flags 3): the 20 SCAPE pairs 0.1322 -> 0.1114 (0.1474
   -> 0.1267 and 0.1963 -> 0.1756 with --renumber 1 and 2; that pair 0.015 in all three);
   the 88 pairs of sets 1 and 2 and the 32 hi-res pairs (--limit 8) unchanged. Trying the
   double swaps at every step instead found the same SCAPE maps, but moved tosca-lowres
   centaur1 -> michael0 from 0.199 to 0.301, and took longer (combining on the 88 pairs:
   mean 12 ms, against 5 ms, and 3 ms without double swaps). */
#ifndef RAVAC__FLIP_DOUBLE_SWAPS
#define RAVAC__FLIP_DOUBLE_SWAPS 64u
#endif
#if RAVAC__FLIP_DOUBLE_SWAPS < 1
#error "RAVAC__FLIP_DOUBLE_SWAPS must be at least 1 (1: no double swaps)"
#endif
static int ravac__flip_step(ravac__flip_search *f, double *fit)
{
    uint32_t i, j, k, best_i = 0, best_j = 0, best_t = 0, kind = 0, swaps = 0;
    uint32_t a, b, best_a = 0, best_b = 0;
    uint8_t swap_i[RAVAC__FLIP_DOUBLE_SWAPS], swap_j[RAVAC__FLIP_DOUBLE_SWAPS];
    double best = *fit - 1e-9, x;
    unsigned char used[RAVAC__MAX_MATCH];
    memset(used, 0, sizeof used);
    for (i = 0; i < f->n; ++i) used[f->target[i]] = 1;
    for (i = 0; i < f->n; ++i) {
        uint32_t old = f->target[i];
        for (k = 0; k < f->option_count[i]; ++k) {
            if (used[f->options[i][k]]) continue;
            f->target[i] = f->options[i][k];
            if ((x = ravac__flip_fit(f, best)) < best) {
                best = x;
                kind = 1;
                best_i = i;
                best_t = f->options[i][k];
            }
            f->target[i] = old;
        }
        for (j = i + 1; j < f->n; ++j) {
            if (!ravac__is_option(f, i, f->target[j]) || !ravac__is_option(f, j, old)) continue;
            if (swaps < RAVAC__FLIP_DOUBLE_SWAPS) swap_i[swaps] = (uint8_t)i, swap_j[swaps] = (uint8_t)j;
            ++swaps;
            ravac__flip_swap(f, i, j);
            if ((x = ravac__flip_fit(f, best)) < best) {
                best = x;
                kind = 2;
                best_i = i;
                best_j = j;
            }
            ravac__flip_swap(f, i, j);
        }
    }
    if (!kind && swaps <= RAVAC__FLIP_DOUBLE_SWAPS) /* stuck: two disjoint swaps at once */
        for (a = 0; a < swaps; ++a)
            for (b = a + 1; b < swaps; ++b) {
                if (swap_i[b] == swap_i[a] || swap_i[b] == swap_j[a] || swap_j[b] == swap_i[a] ||
                    swap_j[b] == swap_j[a])
                    continue;
                ravac__flip_swap(f, swap_i[a], swap_j[a]);
                ravac__flip_swap(f, swap_i[b], swap_j[b]);
                if ((x = ravac__flip_fit(f, best)) < best) {
                    best = x;
                    kind = 3;
                    best_a = a;
                    best_b = b;
                }
                ravac__flip_swap(f, swap_i[b], swap_j[b]);
                ravac__flip_swap(f, swap_i[a], swap_j[a]);
            }
    if (kind == 1) f->target[best_i] = best_t;
    if (kind == 2) ravac__flip_swap(f, best_i, best_j);
    if (kind == 3) {
        ravac__flip_swap(f, swap_i[best_a], swap_j[best_a]);
        ravac__flip_swap(f, swap_i[best_b], swap_j[best_b]);
    }
    if (kind) *fit = best;
    return kind != 0;
}

/* Every one-to-one choice among the options, depth first (only when there are few: the
   caller checks the product of the option counts); the best fit into best[]. */
static void ravac__flip_exhaustive(ravac__flip_search *f, uint32_t i, unsigned char *used,
                                   double *best_fit, uint32_t *best)
{
    uint32_t k;
    if (i == f->n) {
        double fit = ravac__flip_fit(f, *best_fit - 1e-12);
        if (fit < *best_fit - 1e-12) {
            *best_fit = fit;
            memcpy(best, f->target, f->n * sizeof *best);
        }
        return;
    }
    for (k = 0; k < f->option_count[i]; ++k) {
        uint32_t t = f->options[i][k];
        if (used[t]) continue;
        used[t] = 1;
        f->target[i] = t;
        ravac__flip_exhaustive(f, i + 1, used, best_fit, best);
        used[t] = 0;
    }
}

/* The other way round: unmatched source extremities whose votes for matches' targets are
   within tolerance of the matches' own take their places when that fits better, one or two
   matches at a time (a heel and a toe move together), the best move first. On a crop
   without its left foot, the full shape's left heel and toe can win the crop's right ones,
   their mirror twins, and leave the right foot unmatched. Not with RAVAC_HANDEDNESS: its
   votes already tell the twins apart, and the layout then moves a fingertip to its twin
   (FAUST tr_reg_000 -> 007: 0.003 -> 0.074). Measured (extremity D_grd, --flags 3): 88
   pairs of 16 suites 0.0858 -> 0.0831 (two matches at a time only: 0.0887); 32 hi-res pairs
   0.1386 -> 0.1375; 8 full -> crop pairs 0.062 -> 0.017, their vertex maps' false matches
   0.50 -> 0.38.
   The votes are compared with the match's vote now when that is itself within tolerance of
   the combining's (top), else with top: the target moves can give a match a new target
   whose vote is lower, and its true source may be near that vote without reaching top's
   tolerance (tosca-lowres centaur0 -> the crop of centaur1 without its tail's end, --crop
   1: the removed tail tip held a back hoof at 0.52, top 0.65, the true hoof voting 0.46; the
   objective prefers the hoof, 0.340 against 0.369, and the vertex map's false matches go
   0.896 -> 0). A match whose vote fell far (a hand moved by the sides to a target with no
   vote at all) keeps top: with its own vote the gate opened to every source, and SCAPE
   mesh002 -> mesh020 lost a hand (0.003 -> 0.147). Measured (ravac-bench --threads 1): the
   88 pairs (--flags 3 --limit 8) in file order and --renumber 1 the same bits, --renumber 2
   two pairs moved (0.0406 -> 0.0406); the 32 hi-res pairs, 72 pairs of 20 other suites,
   the 17 full -> crop pairs and the 51 dense-suite pairs the same bits; generated crops
   (--limit 4) --crop 1 false matches 0.223 -> 0.185 (with --renumber 1: 0.241 -> 0.201),
   --crop 2 the same bits, --crop 3 one pair moved (michael1 -> its crop: extremity D_grd
   0.047 -> 0.062, coverage 0.741 -> 0.709). */
static int ravac__flip_source_ok(const ravac__flip_search *f, const unsigned char *used,
                                 double tolerance, uint32_t i, uint32_t s)
{
    double now = f->gamma[f->source[i] * RAVAC__MAX_MATCH + f->target[i]];
    double reference = now >= f->top[i] * (1.0 - tolerance) ? now : f->top[i];
    return !used[s] && f->S->is_max[s] == f->S->is_max[f->source[i]] &&
           f->gamma[s * RAVAC__MAX_MATCH + f->target[i]] >= reference * (1.0 - tolerance);
}

static void ravac__flip_set_source(ravac__flip_search *f, uint32_t i, uint32_t s)
{
    f->source[i] = s;
    ravac__extremity_position(f->S, s, f->x + 3 * i);
}

static void ravac__flip_sources(ravac__flip_search *f, double tolerance, double *fit)
{
    unsigned char used[RAVAC__MAX_MATCH];
    uint32_t i, j, s, u, step;
    memset(used, 0, sizeof used);
    for (i = 0; i < f->n; ++i) used[f->source[i]] = 1;
    for (step = 0; step < f->n; ++step) {
        double best = *fit - 1e-9, x;
        uint32_t bi = RAVAC_NO_MATCH, bj = RAVAC_NO_MATCH, bs = 0, bu = 0;
        for (i = 0; i < f->n; ++i) {
            uint32_t oi = f->source[i];
            for (s = 0; s < f->S->n; ++s) {
                if (!ravac__flip_source_ok(f, used, tolerance, i, s)) continue;
                ravac__flip_set_source(f, i, s);
                used[s] = 1;
                if ((x = ravac__flip_fit(f, best)) < best) best = x, bi = i, bj = RAVAC_NO_MATCH, bs = s;
                for (j = i + 1; j < f->n; ++j) {
                    uint32_t oj = f->source[j];
                    for (u = 0; u < f->S->n; ++u) {
                        if (!ravac__flip_source_ok(f, used, tolerance, j, u)) continue;
                        ravac__flip_set_source(f, j, u);
                        if ((x = ravac__flip_fit(f, best)) < best) best = x, bi = i, bj = j, bs = s, bu = u;
                        ravac__flip_set_source(f, j, oj);
                    }
                }
                used[s] = 0;
                ravac__flip_set_source(f, i, oi);
            }
        }
        if (bi == RAVAC_NO_MATCH) break;
        used[f->source[bi]] = 0;
        used[bs] = 1;
        ravac__flip_set_source(f, bi, bs);
        if (bj != RAVAC_NO_MATCH) {
            used[f->source[bj]] = 0;
            used[bu] = 1;
            ravac__flip_set_source(f, bj, bu);
        }
        *fit = best;
    }
}

/* Part swaps: a mirror twin can be a whole part, a hand of five fingertips swapped for the
   other hand while the feet and the head are right. Single moves, swaps and double swaps
   reach the other hand only through worse choices, and there are too many choices for the
   exhaustive search. So the target's extremities are grouped into parts (single linkage:
   geodesic distance below RAVAC__FLIP_PART_RADIUS times the target's diameter, the
   fingertips of a hand, the heel and toes of a foot), and a move exchanges two parts whole:
   every match whose target lies in one of them takes a free target of the other, the best
   votes first (a greedy assignment). The objective decides, as for every other move.
   Measured (extremity D_grd, ravac-bench --threads 1 --flags 3 --limit 8):
   - the 32 hi-res pairs of set (3): 0.0843 -> 0.0659 (gorilla1 -> victoria0 0.266 ->
     0.045, centaur0 -> michael0 0.415 -> 0.039, gorilla1 -> michael1 0.031 -> 0.038);
     tosca-hires-gorilla-human 0.166 -> 0.140, tosca-hires-centaur-human 0.108 -> 0.061;
   - the 88 pairs of sets (1) and (2): unchanged, 0.0480 / 0.0498 / 0.0432 in file order
     and with --renumber 1 / 2; the 17 full -> crop pairs and the 24 generated crops
     (--crop 1), dense stages included: unchanged;
   - radius 0.1 or 0.13: the same hi-res gains, but tosca-lowres centaur0 -> michael0 0.024
     -> 0.244 (its hands, one part each at that radius, swapped: the objective, not the
     search, was wrong there); 0.06: no gain. */
#ifndef RAVAC__FLIP_PART_RADIUS
#define RAVAC__FLIP_PART_RADIUS 0.08
#endif

/* The parts of side X's extremities: part[e] is the lowest extremity of e's part (the
   union-find of the mesh's components, each root the lowest of its set). */
static void ravac__flip_part_init(const ravac__side *X, uint32_t *part)
{
    uint32_t i, j, n = X->n;
    double radius = RAVAC__FLIP_PART_RADIUS * X->shape->diameter;
    for (i = 0; i < n; ++i) part[i] = i;
    for (i = 0; i < n; ++i)
        for (j = i + 1; j < n; ++j)
            if (ravac__g(X, i, j) < radius || ravac__g(X, j, i) < radius) {
                uint32_t a = ravac__find(part, i), b = ravac__find(part, j);
                if (a != b) part[a > b ? a : b] = a < b ? a : b;
            }
    for (i = 0; i < n; ++i) part[i] = ravac__find(part, i);
}

/* The best exchange of two parts (see above), made when it lowers the fit; 0 when none
   does. */
static int ravac__flip_parts(ravac__flip_search *f, double *fit)
{
    uint32_t keep[RAVAC__MAX_MATCH], best_target[RAVAC__MAX_MATCH];
    uint32_t i, j, k, P, Q, nt = f->T->n;
    double best = *fit - 1e-9, x;
    int found = 0;
    if (!(RAVAC__FLIP_PART_RADIUS > 0.0)) return 0;
    memcpy(keep, f->target, f->n * sizeof *keep);
    for (P = 0; P < nt; ++P)
        for (Q = P + 1; Q < nt; ++Q) {
            unsigned char used[RAVAC__MAX_MATCH], moving[RAVAC__MAX_MATCH];
            uint32_t count = 0, ok = 1;
            if (f->part[P] != P || f->part[Q] != Q) continue;
            memset(used, 0, sizeof used);
            for (i = 0; i < f->n; ++i) {
                uint32_t p = f->part[keep[i]];
                moving[i] = p == P || p == Q;
                count += moving[i];
                if (!moving[i]) used[keep[i]] = 1;
            }
            if (count < 2) continue; /* one match: a single move */
            for (k = 0; k < count && ok; ++k) { /* the best vote of all, each round */
                double g = -1.0;
                uint32_t bi = RAVAC_NO_MATCH, bt = RAVAC_NO_MATCH;
                for (i = 0; i < f->n; ++i) {
                    uint32_t other;
                    const double *row = f->gamma + (size_t)f->source[i] * RAVAC__MAX_MATCH;
                    if (moving[i] != 1) continue;
                    other = f->part[keep[i]] == P ? Q : P;
                    for (j = 0; j < nt; ++j)
                        if (f->part[j] == other && !used[j] && row[j] > g) {
                            g = row[j];
                            bi = i;
                            bt = j;
                        }
                }
                if (bi == RAVAC_NO_MATCH) ok = 0; /* the other part has too few targets */
                else {
                    f->target[bi] = bt;
                    used[bt] = 1;
                    moving[bi] = 2;
                }
            }
            if (ok && (x = ravac__flip_fit(f, best)) < best) {
                best = x;
                found = 1;
                memcpy(best_target, f->target, f->n * sizeof *best_target);
            }
            memcpy(f->target, keep, f->n * sizeof *keep);
        }
    if (found) {
        memcpy(f->target, best_target, f->n * sizeof *best_target);
        *fit = best;
    }
    return found;
}

/* Source part moves: the moves of the sources for a whole part. A crop without its left
   hand leaves the full shape's left fingertips matched to the crop's right ones (the twin
   wins the vote where its own counterpart is gone), and the full shape's right fingertips
   unmatched. One source at a time cannot move the hand: the four fingertips left behind hold
   it. So the sources are grouped into parts as the targets are (ravac__flip_part_init), and
   a move takes the matches of one source part to another part none of whose extremities is
   matched: every match whose source lies in the first takes a free source of the other,
   each within the vote tolerance of ravac__flip_sources, the best votes first. The best such
   move is made when it lowers the objective; again while one does. Returns 1 when one was
   made. (Exchanges of two matched parts too, as ravac__flip_parts makes on the targets: the
   objective then flipped the hands of tosca-lowres gorilla1 -> gorilla5, extremity D_grd
   0.013 -> 0.038, objective 0.84 -> 0.55.) */
#ifndef RAVAC__FLIP_SOURCE_PARTS
#define RAVAC__FLIP_SOURCE_PARTS 1
#endif
static int ravac__flip_source_parts(ravac__flip_search *f, double tolerance, double *fit)
{
    uint32_t keep[RAVAC__MAX_MATCH], best_source[RAVAC__MAX_MATCH];
    uint32_t i, k, s, P, Q, ns = f->S->n;
    double best = *fit - 1e-9, x;
    int found = 0;
    memcpy(keep, f->source, f->n * sizeof *keep);
    for (P = 0; P < ns; ++P)
        for (Q = P + 1; Q < ns; ++Q) {
            unsigned char used[RAVAC__MAX_MATCH], moving[RAVAC__MAX_MATCH];
            uint32_t count = 0, in_p = 0, ok = 1;
            if (f->part_s[P] != P || f->part_s[Q] != Q) continue;
            memset(used, 0, sizeof used);
            for (i = 0; i < f->n; ++i) {
                uint32_t p = f->part_s[keep[i]];
                moving[i] = p == P || p == Q;
                count += moving[i];
                in_p += p == P;
                if (!moving[i]) used[keep[i]] = 1;
            }
            if (count < 2) continue; /* one match: a move of ravac__flip_sources */
            if (in_p != 0 && in_p != count) continue; /* both matched: see above */
            for (k = 0; k < count && ok; ++k) { /* the best vote of all, each round */
                double g = -1.0;
                uint32_t bi = RAVAC_NO_MATCH, bs = RAVAC_NO_MATCH;
                for (i = 0; i < f->n; ++i) {
                    uint32_t other;
                    if (moving[i] != 1) continue;
                    other = f->part_s[keep[i]] == P ? Q : P;
                    for (s = 0; s < ns; ++s) {
                        double v = f->gamma[(size_t)s * RAVAC__MAX_MATCH + f->target[i]];
                        if (f->part_s[s] == other && !used[s] && v > g &&
                            f->S->is_max[s] == f->S->is_max[keep[i]] && v >= f->top[i] * (1.0 - tolerance))
                            g = v, bi = i, bs = s;
                    }
                }
                if (bi == RAVAC_NO_MATCH) ok = 0; /* the other part has too few sources */
                else {
                    ravac__flip_set_source(f, bi, bs);
                    used[bs] = 1;
                    moving[bi] = 2;
                }
            }
            if (ok && (x = ravac__flip_fit(f, best)) < best) {
                best = x;
                found = 1;
                memcpy(best_source, f->source, f->n * sizeof *best_source);
            }
            for (i = 0; i < f->n; ++i) ravac__flip_set_source(f, i, keep[i]);
        }
    if (found) {
        for (i = 0; i < f->n; ++i) ravac__flip_set_source(f, i, best_source[i]);
        *fit = best;
    }
    return found;
}

/* The local search: steps, or part swaps when no step helps, while one lowers the fit (at
   most 4 RAVAC__MAX_MATCH). */
static void ravac__flip_local(ravac__flip_search *f, double *fit)
{
    uint32_t steps;
    for (steps = 0; steps < 4 * RAVAC__MAX_MATCH; ++steps)
        if (!ravac__flip_step(f, fit) && !ravac__flip_parts(f, fit)) break;
}

/* The second start of the local search (RAVAC__FLIP_SECOND_START): every match takes its
   first free alternative (an option after its combining choice), else its combining choice
   if free; then a match left without a target takes its first option still free. A mirror
   flip swaps many pairs at once, which single moves and swaps reach only through worse
   choices. Returns 0 when some match is left without a target. */
static int ravac__flip_alternatives(ravac__flip_search *f)
{
    unsigned char used[RAVAC__MAX_MATCH];
    uint32_t i, k, pass;
    memset(used, 0, sizeof used);
    for (pass = 0; pass < 2; ++pass)
        for (i = 0; i < f->n; ++i) {
            uint32_t count = f->option_count[i];
            if (pass == 0) f->target[i] = RAVAC_NO_MATCH;
            else if (f->target[i] != RAVAC_NO_MATCH) continue;
            for (k = pass == 0 && count > 1 ? 1 : 0; k < count && used[f->options[i][k]]; ++k) {}
            if (pass == 0 && k == count && !used[f->options[i][0]]) k = 0;
            if (k == count) continue;
            f->target[i] = f->options[i][k];
            used[f->target[i]] = 1;
        }
    for (i = 0; i < f->n; ++i)
        if (f->target[i] == RAVAC_NO_MATCH) return 0;
    return 1;
}

/* The search over the targets from the choice in f: every choice when there are at most
   20000 (a mirror flip swaps several pairs at once, which single steps cannot reach), else
   a local search by single moves and swaps from it and from the second start. Returns the
   fit of the choice it leaves in f; *exhaustive tells which search ran. */
static double ravac__flip_targets(ravac__flip_search *f, int *exhaustive)
{
    double fit = ravac__flip_fit(f, INFINITY), combinations;
    uint32_t i, n = f->n;
    for (i = 0, combinations = 1.0; i < n; ++i) combinations *= f->option_count[i];
    *exhaustive = combinations <= 20000.0;
    if (*exhaustive) {
        unsigned char used[RAVAC__MAX_MATCH];
        uint32_t best[RAVAC__MAX_MATCH];
        memset(used, 0, sizeof used);
        memcpy(best, f->target, n * sizeof *best);
        ravac__flip_exhaustive(f, 0, used, &fit, best);
        memcpy(f->target, best, n * sizeof *best);
        if (ravac__flip_parts(f, &fit)) ravac__flip_local(f, &fit); /* beyond the options */
    } else {
        ravac__flip_local(f, &fit);
        if (RAVAC__FLIP_SECOND_START) { /* the second start, and the better end */
            uint32_t first[RAVAC__MAX_MATCH];
            double second = INFINITY;
            memcpy(first, f->target, n * sizeof *first);
            if (ravac__flip_alternatives(f)) {
                second = ravac__flip_fit(f, INFINITY);
                ravac__flip_local(f, &second);
            }
            if (second < fit) fit = second;
            else memcpy(f->target, first, n * sizeof *first);
        }
    }
    return fit;
}

/* The options of match i: its target first, then every target whose vote from its source is
   within tolerance of that target's (or, with rank, a qualified target of the same kind whose
   estimate is within RAVAC__FLIP_ESTIMATE_SLACK of it). */
static void ravac__flip_options(ravac__flip_search *f, const ravac__ranking *rank,
                                double tolerance, uint32_t i)
{
    size_t row = (size_t)f->source[i] * RAVAC__MAX_MATCH;
    uint32_t j, t = f->target[i];
    double g = f->gamma[row + t];
    f->option_count[i] = 0;
    f->options[i][f->option_count[i]++] = t;
    for (j = 0; j < f->T->n; ++j)
        if (j != t &&
            (f->gamma[row + j] >= g * (1.0 - tolerance) ||
             (rank && rank->qualified[row + j] && f->T->is_max[j] == f->S->is_max[f->source[i]] &&
              rank->estimate[row + j] <= rank->estimate[row + t] + RAVAC__FLIP_ESTIMATE_SLACK)))
            f->options[i][f->option_count[i]++] = j;
}

/* Joint moves, after the moves of the sources: an unmatched source extremity takes a
   match's place (as ravac__flip_sources allows: its vote for the target within tolerance),
   its options are those of its own votes, and the targets of all matches are searched again
   from there (ravac__flip_targets). The best such move is made when it lowers the objective
   by RAVAC__FLIP_JOINT_GAIN of it without raising the geodesic distortion of the choice;
   again while one does. A wrong twin can hold the other matches in place: on SCAPE mesh010
   -> mesh012 with the target renumbered, the two elbows' votes are near-equal, the
   numbering decides which wins, and with the wrong elbow the hands fit best swapped; the
   other elbow alone, or the hands swapped back alone, fit worse than both at once
   (objective 0.514 with the wrong elbow, 0.577 and 0.532 with one change, 0.411 with both).
   Measured (extremity D_grd, ravac-bench --threads 1 --flags 3, sets of the README):
   - the 88 pairs of sets (1) and (2): 0.0509 -> 0.0480 in file order, 0.0495 -> 0.0498 and
     0.0468 -> 0.0432 with --renumber 1 and 2; scape (first 8) 0.041 -> 0.016 with
     --renumber 2 (mesh010 -> mesh012 0.215 -> 0.012); gains of 0.04-0.14 on tosca-lowres
     gorilla1 -> gorilla5, centaur1 -> michael0, centaur1 -> horse5; losses on horse0 ->
     centaur1 (--renumber 1, 0.063 -> 0.210), michael1 -> centaur0 (--renumber 2, 0.011 ->
     0.048) and SCAPE mesh001 -> mesh012 (--renumber 1, 0.016 -> 0.033), each a choice of
     lower distortion and objective that the truth does not share;
   - without the gain margin and the distortion rule (any lower objective): file order
     0.0476, but --renumber 2 0.0472 (FAUST tr_reg_001-rot -> tr_reg_000 took its mirror
     image, distortion 0.024 -> 0.035, on the layout terms a pose fools: 0.015 -> 0.415). */
#ifndef RAVAC__FLIP_JOINT
#define RAVAC__FLIP_JOINT 1
#endif
#ifndef RAVAC__FLIP_JOINT_GAIN
#define RAVAC__FLIP_JOINT_GAIN 0.05
#endif
/* At most this many searches of the targets in all (a bound on the time: each is a local
   search when the choices are many). Seen: at most 15 per match set on faust, faust-scaled,
   tosca-hires-part, the tosca-lowres centaur suites and hi-res centaur0 -> michael0 (7-13
   matches). */
#ifndef RAVAC__FLIP_JOINT_SEARCHES
#define RAVAC__FLIP_JOINT_SEARCHES 256u
#endif
static void ravac__flip_joint(ravac__flip_search *f, const ravac__ranking *rank,
                              double tolerance, double *fit)
{
    unsigned char used[RAVAC__MAX_MATCH];
    uint32_t i, s, step, searches = 0, keep[RAVAC__MAX_MATCH], best_target[RAVAC__MAX_MATCH];
    uint32_t options[RAVAC__MAX_MATCH], option_count;
    int exhaustive;
    memset(used, 0, sizeof used);
    for (i = 0; i < f->n; ++i) used[f->source[i]] = 1;
    for (step = 0; step < f->n && searches < RAVAC__FLIP_JOINT_SEARCHES; ++step) {
        double best = *fit - RAVAC__FLIP_JOINT_GAIN * fabs(*fit) - 1e-9, x;
        double distortion = ravac__flip_distortion(f);
        uint32_t bi = RAVAC_NO_MATCH, bs = 0;
        memcpy(keep, f->target, f->n * sizeof *keep);
        for (i = 0; i < f->n; ++i) {
            uint32_t old = f->source[i];
            memcpy(options, f->options[i], sizeof options);
            option_count = f->option_count[i];
            for (s = 0; s < f->S->n && searches < RAVAC__FLIP_JOINT_SEARCHES; ++s) {
                if (!ravac__flip_source_ok(f, used, tolerance, i, s)) continue;
                ravac__flip_set_source(f, i, s);
                ravac__flip_options(f, rank, tolerance, i);
                x = ravac__flip_targets(f, &exhaustive);
                ++searches;
                if (x < best && ravac__flip_distortion(f) <= distortion) {
                    best = x, bi = i, bs = s;
                    memcpy(best_target, f->target, f->n * sizeof *best_target);
                }
                memcpy(f->target, keep, f->n * sizeof *keep);
            }
            ravac__flip_set_source(f, i, old);
            memcpy(f->options[i], options, sizeof options);
            f->option_count[i] = option_count;
        }
        if (bi == RAVAC_NO_MATCH) break;
        used[f->source[bi]] = 0;
        used[bs] = 1;
        ravac__flip_set_source(f, bi, bs);
        ravac__flip_options(f, rank, tolerance, bi);
        memcpy(f->target, best_target, f->n * sizeof *best_target);
        *fit = best;
    }
}

/* Drops: a twin can take a part's place with a match of its own part beside it. On SCAPE
   mesh012 -> crop-of-mesh010-left-hand (the crop has no left forearm) the full shape's left
   hand and left elbow won the crop's right hand and right elbow: a mirror image of the arm,
   consistent in itself, since the full shape's right elbow is no extremity. Its right hand,
   unmatched, votes for the crop's right hand near the left hand's vote (0.584 against 0.606),
   but taking the left hand's place alone leaves the left elbow's match against it and
   distorts more (0.058 against 0.037); the vertex map then sent the whole removed hand onto
   the crop's right hand (false matches 0.998). So the move: an unmatched source extremity
   takes the place of match i (as ravac__flip_sources allows), and the match j that disagrees
   most with the moved one (ravac__flip_worst_with) is dropped, when j's source is nearer to
   i's old source than to any other matched source (j came with the twin: ravac__flip_nearest).
   The dropped match's vote counts as given up, over the matches there were before any drop.
   The best such move is made when it lowers the objective by RAVAC__FLIP_JOINT_GAIN of it
   without raising the geodesic distortion, again while one does, and only while that
   distortion is below RAVAC__FLIP_SIDES_GATE (near-isometric shapes: between classes a
   dropped match mostly lowers a distortion that says little) and more than 4 matches are
   left. On that pair: objective 0.497 -> 0.402, distortion 0.037 -> 0.020. Measured
   (ravac-bench --threads 1; extremity D_grd with --flags 3 --limit 8; the 17 full -> crop
   pairs with the dense stages, --limit 20):
   - that pair alone changes of the 17: their false matches 0.294 -> 0.245, vertex map D_grd
     0.0213 -> 0.0183, coverage 0.902 -> 0.909 (that pair: 0.998 -> 0.167, 0.063 -> 0.012,
     0.895 -> 0.999);
   - unchanged: the 88 pairs of sets (1) and (2) in file order and with --renumber 1 and 2,
     the 32 hi-res pairs, 72 pairs of 20 other suites, and 7 x 24 generated crops
     (--limit 4 --crop 1 to 7);
   - without the rule on j and the gate (any match dropped, the best fit): 13 of the 88
     pairs changed, 0.0421 -> 0.0426 over the three orders (tosca-lowres cat0 -> cat1 0.132
     -> 0.171, distortion 0.14), the 17 full -> crop pairs' vertex map 0.0213 -> 0.0224;
     with the gate but j only the nearest to the old source: scape-part
     crop-of-mesh010-left-hand -> mesh012 with --renumber 2 0.113 -> 0.179 (its head
     dropped); j only the worst: 3, 2 and 4 of the 88 pairs changed in the three orders,
     0.0421 -> 0.0426 over them. */
#ifndef RAVAC__FLIP_DROP
#define RAVAC__FLIP_DROP 1
#endif

/* Exchanges matches i and j of the search (everything kept per match). */
static void ravac__flip_exchange(ravac__flip_search *f, uint32_t i, uint32_t j)
{
    uint32_t k, u;
    double t, x[3];
    u = f->source[i], f->source[i] = f->source[j], f->source[j] = u;
    u = f->target[i], f->target[i] = f->target[j], f->target[j] = u;
    t = f->top[i], f->top[i] = f->top[j], f->top[j] = t;
    u = f->option_count[i], f->option_count[i] = f->option_count[j], f->option_count[j] = u;
    for (k = 0; k < RAVAC__MAX_MATCH; ++k)
        u = f->options[i][k], f->options[i][k] = f->options[j][k], f->options[j][k] = u;
    memcpy(x, f->x + 3 * i, sizeof x);
    memcpy(f->x + 3 * i, f->x + 3 * j, sizeof x);
    memcpy(f->x + 3 * j, x, sizeof x);
}

/* The fit with match j dropped (moved last and left out); the search as it was after. */
static double ravac__flip_fit_without(ravac__flip_search *f, uint32_t j, double bound,
                                      double *distortion)
{
    double fit, dropped = f->dropped;
    ravac__flip_exchange(f, j, f->n - 1);
    --f->n;
    f->dropped += 1.0;
    fit = ravac__flip_fit(f, bound);
    *distortion = ravac__flip_distortion(f);
    f->dropped = dropped;
    ++f->n;
    ravac__flip_exchange(f, j, f->n - 1);
    return fit;
}

/* The match that disagrees most with match i: the largest |g_S - kappa g_T| between the two,
   kappa the scale of all the matches (ravac__pair_scale). */
static uint32_t ravac__flip_worst_with(const ravac__flip_search *f, uint32_t i)
{
    ravac__match_pair m[RAVAC__MAX_MATCH];
    double kappa, a, b, worst = -1.0;
    uint32_t j, w = RAVAC_NO_MATCH;
    ravac__flip_matches(f, m);
    kappa = ravac__pair_scale(f->S, f->T, m, f->n);
    for (j = 0; j < f->n; ++j) {
        if (j == i) continue;
        a = ravac__g(f->S, f->source[i], f->source[j]);
        b = ravac__g(f->T, f->target[i], f->target[j]);
        if (a == INFINITY || b == INFINITY) continue;
        if (fabs(a - kappa * b) > worst) worst = fabs(a - kappa * b), w = j;
    }
    return w;
}

/* 1 when source extremity a is at least as near to match j's source as the source of every
   other match is (j's own and a itself left out). */
static int ravac__flip_nearest(const ravac__flip_search *f, uint32_t j, uint32_t a)
{
    uint32_t k, sj = f->source[j];
    double g = ravac__g(f->S, sj, a);
    for (k = 0; k < f->n; ++k)
        if (k != j && f->source[k] != a && ravac__g(f->S, sj, f->source[k]) < g) return 0;
    return 1;
}

/* The drops (see RAVAC__FLIP_DROP) on f's choice, whose objective is *fit (lowered with each
   move made); f->n falls by one per move. */
static void ravac__flip_drop(ravac__flip_search *f, double tolerance, double *fit)
{
    unsigned char used[RAVAC__MAX_MATCH];
    uint32_t i, j, s;
    memset(used, 0, sizeof used);
    for (i = 0; i < f->n; ++i) used[f->source[i]] = 1;
    while (f->n > 4) {
        double best = *fit - RAVAC__FLIP_JOINT_GAIN * fabs(*fit) - 1e-9, x, d;
        double distortion = ravac__flip_distortion(f);
        uint32_t bi = RAVAC_NO_MATCH, bj = 0, bs = 0;
        if (!(distortion < RAVAC__FLIP_SIDES_GATE)) break; /* near-isometric shapes only */
        for (i = 0; i < f->n; ++i) {
            uint32_t old = f->source[i];
            for (s = 0; s < f->S->n; ++s) {
                if (!ravac__flip_source_ok(f, used, tolerance, i, s)) continue;
                ravac__flip_set_source(f, i, s);
                j = ravac__flip_worst_with(f, i);
                if (j != RAVAC_NO_MATCH && ravac__flip_nearest(f, j, old) &&
                    (x = ravac__flip_fit_without(f, j, best, &d)) < best && d <= distortion)
                    best = x, bi = i, bj = j, bs = s;
                ravac__flip_set_source(f, i, old);
            }
        }
        if (bi == RAVAC_NO_MATCH) break;
        used[f->source[bi]] = 0;
        used[f->source[bj]] = 0;
        used[bs] = 1;
        ravac__flip_set_source(f, bi, bs);
        ravac__flip_exchange(f, bj, f->n - 1);
        --f->n;
        f->dropped += 1.0;
        *fit = best;
    }
}

/* The two sides tables of f into *sides, built once (and the outward normals when still
   NULL), and f's pointers to them. */
static ravac_status ravac__flip_sides_tables(ravac__flip_search *f, float **normal_s,
                                             float **normal_t, ravac__sides **sides,
                                             ravac__pool *pool)
{
    if (!*sides) {
        if (!*normal_s) *normal_s = ravac__outward_normals(&f->S->shape->mesh, pool);
        if (!*normal_t) *normal_t = ravac__outward_normals(&f->T->shape->mesh, pool);
        if (!*normal_s || !*normal_t) return RAVAC_ERROR_OUT_OF_MEMORY;
        *sides = RAVAC__ALLOC(pool, ravac__sides, 2);
        if (!*sides) return RAVAC_ERROR_OUT_OF_MEMORY;
        ravac__sides_build(f->S, *normal_s, &(*sides)[0]);
        ravac__sides_build(f->T, *normal_t, &(*sides)[1]);
    }
    f->sides_s = &(*sides)[0];
    f->sides_t = &(*sides)[1];
    return RAVAC_OK;
}

/* The sides term's weight at geodesic distortion d of a choice: RAVAC__FLIP_SIDES_WEIGHT at 0,
   falling linearly to 0 at RAVAC__FLIP_SIDES_GATE (negative beyond: off). */
static double ravac__sides_weight(double d)
{
    return RAVAC__FLIP_SIDES_WEIGHT * (1.0 - d / RAVAC__FLIP_SIDES_GATE);
}

/* Between near-isometric shapes, the sides term (ravac__sides_agreement) with its gate: when
   the geodesic distortion of f's choice is below RAVAC__FLIP_SIDES_GATE, builds the two
   sides tables (ravac__flip_sides_tables) and sets f->sides; else leaves f as it is. */
static ravac_status ravac__flip_sides_on(ravac__flip_search *f, float **normal_s, float **normal_t,
                                         ravac__sides **sides, ravac__pool *pool)
{
    double weight = ravac__sides_weight(ravac__flip_distortion(f));
    ravac_status status;
    if (!(weight > 0.0)) return RAVAC_OK;
    status = ravac__flip_sides_tables(f, normal_s, normal_t, sides, pool);
    if (status != RAVAC_OK) return status;
    f->sides = weight;
    return RAVAC_OK;
}

/* How far geodesics x and y of one shape differ, for the twins' costs: |x - y|, 0 when both
   are INFINITY (between the same two components), longest (the longest geodesic among the
   extremities) when one is. */
static double ravac__twin_term(double x, double y, double longest)
{
    if (x == INFINITY || y == INFINITY) return x == y ? 0.0 : longest;
    return fabs(x - y);
}

/* The geodesic distortion of sigma as a self-map of extremities e[0..n) of side X: summed
   |g(e_c, e_k) - g(e_sigma(c), e_sigma(k))| over the pairs, relative to their summed g. */
static double ravac__twin_distortion(const ravac__side *X, const uint32_t *e, uint32_t n,
                                     const uint32_t *sigma, double longest)
{
    double deviation = 0.0, sum = 0.0;
    uint32_t c, k;
    for (c = 0; c < n; ++c)
        for (k = c + 1; k < n; ++k) {
            double x = ravac__g(X, e[c], e[k]);
            deviation += ravac__twin_term(x, ravac__g(X, e[sigma[c]], e[sigma[k]]), longest);
            if (x != INFINITY) sum += x;
        }
    return sum > 0.0 ? deviation / sum : INFINITY;
}

/* The mirror twins of extremities e[0..n) of side X (distinct): the permutation sigma of
   0..n-1, not the identity, that best keeps their geodesics and swaps a far pair (one at
   least half the longest geodesic among them apart): an intrinsic reflection of the set. For
   each far pair (a, b), sigma swaps a and b and takes every other c to the d whose distances
   to b and a are c's to a and b (the assignment solver); then, three times, to the d whose
   distances to every sigma(k) are c's to every k; then single exchanges of two images while
   one lowers the distortion (ravac__twin_distortion). The least distorted sigma over the far
   pairs is kept. *found is 0 when there is none (fewer than 3 extremities). O(n^6) at worst
   for n matches (n <= RAVAC__MAX_MATCH). */
static ravac_status ravac__flip_twins(const ravac__side *X, const uint32_t *e, uint32_t n,
                                      uint32_t *sigma, int *found, ravac__pool *pool)
{
    float *cost;
    ravac__matrix matrix;
    ravac__assign_pair forced[2];
    uint32_t a, b, c, d, k, pass, twin[RAVAC__MAX_MATCH];
    double longest = 0.0, best = INFINITY;
    ravac_status status = RAVAC_OK;
    *found = 0;
    if (n < 3) return RAVAC_OK;
    cost = RAVAC__ALLOC(pool, float, (size_t)n * n);
    if (!cost) return RAVAC_ERROR_OUT_OF_MEMORY;
    matrix.data = cost, matrix.rows = matrix.cols = n;
    for (a = 0; a < n; ++a)
        for (b = a + 1; b < n; ++b)
            if (ravac__g(X, e[a], e[b]) != INFINITY && ravac__g(X, e[a], e[b]) > longest)
                longest = ravac__g(X, e[a], e[b]);
    for (a = 0; a < n && status == RAVAC_OK; ++a)
        for (b = a + 1; b < n && status == RAVAC_OK; ++b) {
            double gab = ravac__g(X, e[a], e[b]), now;
            int moved = 1;
            if (gab == INFINITY || gab < 0.5 * longest) continue;
            forced[0].row = a, forced[0].col = b, forced[1].row = b, forced[1].col = a;
            for (pass = 0; pass < 4 && status == RAVAC_OK; ++pass) {
                for (c = 0; c < n; ++c)
                    for (d = 0; d < n; ++d) {
                        const uint32_t p = e[c], q = e[d];
                        double x = 0.0;
                        if (pass == 0) {
                            double to_a = ravac__g(X, p, e[a]), to_b = ravac__g(X, p, e[b]);
                            x = ravac__twin_term(to_a, ravac__g(X, q, e[b]), longest) +
                                ravac__twin_term(to_b, ravac__g(X, q, e[a]), longest);
                        } else {
                            for (k = 0; k < n; ++k) {
                                double own = ravac__g(X, p, e[k]);
                                x += ravac__twin_term(own, ravac__g(X, q, e[twin[k]]), longest);
                            }
                        }
                        cost[c * n + d] = (float)x;
                    }
                status = ravac__assign(&matrix, forced, 2, twin, NULL, pool);
            }
            if (status != RAVAC_OK) break;
            for (c = 0; c < n && twin[c] < n; ++c) {}
            if (c < n) continue; /* not a permutation (cannot happen for a square problem) */
            now = ravac__twin_distortion(X, e, n, twin, longest);
            while (moved) { /* single exchanges of two images, the far pair kept */
                moved = 0;
                for (c = 0; c < n; ++c)
                    for (d = c + 1; d < n; ++d) {
                        double x;
                        if (c == a || c == b || d == a || d == b) continue;
                        k = twin[c], twin[c] = twin[d], twin[d] = k;
                        x = ravac__twin_distortion(X, e, n, twin, longest);
                        if (x < now) now = x, moved = 1;
                        else k = twin[c], twin[c] = twin[d], twin[d] = k;
                    }
            }
            if (now < best) {
                best = now;
                memcpy(sigma, twin, n * sizeof *twin);
                *found = 1;
            }
        }
    ravac__free(pool, cost);
    return status;
}

/* The guided start: the targets searched once more from the combining choice (start), with
   the sides term at this weight whatever the gate, each triangle's vote weighted by how far
   its own geodesics agree (f->sides_local, ravac__triangle_agreement); then a local search
   from that end with the objective as it was, whose end replaces the search's when its
   objective is lower. The gate reads the distortion of a whole choice, and between shapes
   that share only some parts (a centaur and a man) it closes, or opens a little, while the
   shared parts agree closely. On tosca-hires centaur0 -> michael0 the search then ended on
   the arms and legs mirrored (objective 0.532, sides agreement -0.10), while the right map
   scores 0.300: no move or swap leads there through better choices, and the local votes
   do. The guided end only widens the search; the objective still decides. Measured
   (extremity D_grd, ravac-bench --threads 1 --flags 3 --limit 8; file order / --renumber 1
   / --renumber 2):
   - the 32 hi-res pairs of set (3): 0.0590 / 0.0612 / 0.0631 -> 0.0434 / 0.0555 / 0.0436
     (tosca-hires centaur-horse 0.0606 -> 0.0463, centaur-human 0.1012 -> 0.0531; centaur0 ->
     michael0 0.415 -> 0.030 and 0.404 -> 0.030, centaur0 -> horse5 0.159 -> 0.045, gorilla1
     -> victoria0 0.291 -> 0.050 with --renumber 2);
   - the 88 pairs of sets (1) and (2): 0.0302 / 0.0482 / 0.0515 -> 0.0321 / 0.0483 / 0.0511:
     tosca-lowres michael0 -> centaur1 0.024 -> 0.183 (the objective prefers the upper body
     mirrored, 0.598 against 0.702, and the sides agree with it), cat1 -> cat0 0.021 -> 0.030
     (0.064 -> 0.018 with --renumber 2);
   - the 35 partial pairs and the generated crops (--limit 4 --crop 1 / 2 / 3, and 1 / 2 with
     --renumber 1): the same figures;
   - 46 other-class pairs with truth (13 suites, --limit 4) 0.0961 -> 0.0917 (tosca-hires
     cat1 -> wolf1 0.216 -> 0.025); 188 self-made cuts 0.1090 -> 0.1100 (10 moved, tosca-lowres
     dog0 -> its cuts up to 0.05 worse); the 17 full -> crop pairs the same figures.
   Weights 0.4 and 1.5 gave the same maps but two. Cost: the sides tables are now built for
   every pair; combining 0.089 -> 0.092 s (mean of the 88 pairs), 0.52 -> 0.64 s (the 32).
   Not with RAVAC_HANDEDNESS. */
#ifndef RAVAC__FLIP_GUIDED_WEIGHT
#define RAVAC__FLIP_GUIDED_WEIGHT 0.75
#endif

/* The mirror start: after the guided start, every target is replaced by its mirror twin
   (ravac__flip_twins: the intrinsic reflection of the chosen targets) and searched from
   there as the guided start is; call its end the mirror end. When the mirror end distorts
   the geodesics less than the search's end, the shapes are at least that near-isometric,
   and the sides term's gate opens as far as the mirror end's distortion says (it never
   closes here). Then a local search from the mirror end under that objective, whose end
   replaces the search's when its objective is lower. A whole mirror image is as isometric as
   the right map between symmetric shapes, but not between two people in two poses: on
   faust-scaled tr_reg_001-rot -> tr_reg_024 the search ended on the whole mirror image
   (extremity D_grd 0.672, geodesic distortion 0.081, so the sides weight was 0.29 and the
   layout terms, which the poses fool, decided), while the right map distorts 0.047; no
   sequence of single moves and swaps leads there through better choices. Measured
   (extremity D_grd, ravac-bench --threads 1 --flags 3 --limit 8; file order / --renumber 1 /
   --renumber 2):
   - the 88 pairs of sets (1) and (2): 0.0321 / 0.0483 / 0.0511 -> 0.0229 / 0.0405 / 0.0511
     (that pair 0.672 -> 0.009; tosca-lowres michael0 -> centaur1 0.183 -> 0.048, whose
     guided end had the man's hands and ears on the centaur's other side; gorilla1 ->
     michael1 0.703 -> 0.021 with --renumber 1);
   - the 32 hi-res pairs of set (3): 0.0434 / 0.0555 / 0.0436 -> 0.0434 / 0.0446 / 0.0436
     (gorilla1 -> victoria0 0.399 -> 0.052 with --renumber 1);
   - all 36 faust-scaled pairs 0.0761 -> 0.0395; the partial pairs, the 17 full -> crop
     pairs, the 46 other-class pairs and the ablations the same; the generated crops the same
     but one (tosca-lowres gorilla1 -> gorilla5 0.182 -> 0.088, with --renumber 1 0.167 ->
     0.151 but false matches 0.098 -> 0.456); 188 self-made cuts 0.1100 -> 0.1105 (a gorilla
     cut 0.018 -> 0.100).
   Without the gate's rule (the mirror end only searched from) the 88 pairs 0.0304 in file
   order; with a local search from the search's choice under the opened gate before the
   mirror end competes, 0.0290 (the FAUST pair ends on a choice mixing both sides). Cost
   (ravac-match, medians of alternating runs): combining 1.97 -> 2.02 s on tosca-hires
   gorilla1 -> gorilla5 (this block 0.03 s of it), 0.52 -> 0.54 s on michael1 -> michael0;
   unchanged at 0.01 s on SCAPE and tosca-lowres pairs. Not with RAVAC_HANDEDNESS. */
#ifndef RAVAC__FLIP_MIRROR_START
#define RAVAC__FLIP_MIRROR_START 1
#endif

/* Searches from f's choice as the guided start does: the sides term at
   RAVAC__FLIP_GUIDED_WEIGHT whatever the gate, each triangle's vote weighted by its own
   agreement (f->sides_local); the whole search over the targets (ravac__flip_targets) when
   whole, else a local search. The weights are restored after. */
static void ravac__flip_guided_search(ravac__flip_search *f, int whole)
{
    double weight = f->sides, fit;
    int exhaustive;
    f->sides = RAVAC__FLIP_GUIDED_WEIGHT;
    f->sides_local = 1;
    if (whole) {
        ravac__flip_targets(f, &exhaustive);
    } else {
        fit = ravac__flip_fit(f, INFINITY);
        ravac__flip_local(f, &fit);
    }
    f->sides = weight;
    f->sides_local = 0;
}

/* The sides term can also come late: the gate is read on the first search's choice, and the
   moves of the sources (ravac__flip_sources, ravac__flip_joint) can bring the distortion
   below it after all (SCAPE mesh070 -> mesh000: 0.30 after the first search, 0.048 at the
   end). The targets are then searched once more with the term. Alone it did little
   (measured in an earlier session: the 88 pairs 0.0480 -> 0.0482, the 17 full -> crop pairs
   unchanged); with the part swaps (ravac__flip_parts) it keeps that SCAPE pair right, which
   their wider search had turned into its mirror image (0.009 -> 0.223: the layout terms
   alone prefer the hands swapped, objective 0.510 against 0.647). Measured with the part
   swaps (extremity D_grd, --threads 1 --flags 3): all 20 SCAPE pairs 0.0768 -> 0.0661 (as
   before the part swaps); the 88 pairs of sets (1) and (2) 0.0480 -> 0.0480 (tosca-lowres
   gorilla5 -> michael1 0.023 -> 0.013, tosca-hires holes-of-cat2 -> cat0 0.013 -> 0.021);
   the 32 hi-res pairs, the 17 full -> crop pairs, 36 faust-scaled pairs and 72 pairs of 20
   other suites unchanged. */
#ifndef RAVAC__FLIP_LATE_SIDES
#define RAVAC__FLIP_LATE_SIDES 1
#endif

/* The mirror start runs once more at the end, from the final choice (ravac__flip_mirror):
   the moves of the sources, the joint moves and the drops come after the first mirror start
   and can end in a choice whose own mirror image it never tried. On FAUST tr_reg_001-8k ->
   tr_reg_024 the right map scores 0.886 against 0.917 for the whole mirror image the search
   ended in (that pair still fails: the mirror end's local search stops in a mix of both
   sides). Not with RAVAC_HANDEDNESS. Measured (extremity D_grd, ravac-bench --threads 1
   --flags 3, the sets of the README's "How far a change can be read"), before -> after:
   - the 88 pairs 0.0306 -> 0.0304 in file order, 0.0324 -> 0.0323 and 0.0350 -> 0.0350 with
     --renumber 1 and 2 (tosca-lowres centaur0 -> horse0 0.074 -> 0.041, gorilla1 -> gorilla5
     0.030 -> 0.021 with --renumber 1; michael0 -> centaur1 0.048 -> 0.057, centaur1 -> michael0
     0.346 -> 0.352);
   - the 32 hi-res pairs 0.0460 -> 0.0444 in file order (tosca-hires centaur1 -> centaur0
     0.065 -> 0.019), 0.0368 -> 0.0372 and 0.0443 -> 0.0445 with --renumber 1 and 2;
   - the 136 held-out pairs 0.1323 -> 0.1312 (bcicp-tosca-noniso gorilla_02 -> man_02 0.169 ->
     0.038; the whole FAUST mirror images stay);
   - the 35 partial pairs unchanged (0.0191). */
#ifndef RAVAC__FLIP_MIRROR_END
#define RAVAC__FLIP_MIRROR_END 1
#endif

/* The mirror start from f's choice (RAVAC__FLIP_MIRROR_START): the choice taken through the
   twins of its targets (ravac__flip_twins), searched by the guided start and locally, replaces
   it when its objective is lower (*fit: the choice's, updated). When the mirror end is less
   distorted than the choice, the sides term's gate opens that far first. */
static ravac_status ravac__flip_mirror(ravac__flip_search *f, float **normal_s, float **normal_t,
                                       ravac__sides **sides, ravac__pool *pool, double *fit)
{
    uint32_t sigma[RAVAC__MAX_MATCH], mirror[RAVAC__MAX_MATCH], end[RAVAC__MAX_MATCH], i, n = f->n;
    double mirrored, least, raised;
    int found;
    ravac_status status = ravac__flip_twins(f->T, f->target, n, sigma, &found, pool);
    if (status != RAVAC_OK || !found) return status;
    status = ravac__flip_sides_tables(f, normal_s, normal_t, sides, pool);
    if (status != RAVAC_OK) return status;
    memcpy(end, f->target, n * sizeof *end);
    for (i = 0; i < n; ++i) f->target[i] = end[sigma[i]];
    ravac__flip_guided_search(f, 0);
    memcpy(mirror, f->target, n * sizeof *mirror);
    least = ravac__flip_distortion(f);
    raised = ravac__sides_weight(least);
    memcpy(f->target, end, n * sizeof *end);
    if (least < ravac__flip_distortion(f) && raised > f->sides) {
        /* the shapes are as isometric as the mirror end: the gate opens that far */
        f->sides = raised;
        *fit = ravac__flip_fit(f, INFINITY);
    }
    memcpy(f->target, mirror, n * sizeof *mirror);
    mirrored = ravac__flip_fit(f, INFINITY);
    ravac__flip_local(f, &mirrored);
    if (mirrored < *fit) *fit = mirrored;
    else memcpy(f->target, end, n * sizeof *end);
    return RAVAC_OK;
}

/* Replaces the targets of the matches by a near-equal choice (near-equal votes, or near-equal
   estimates when rank is given: RAVAC__FLIP_ESTIMATE_SLACK) that fits the layout better
   (ravac__flip_targets). Between near-isometric shapes the search runs again with the
   sides term, weighted by the distortion of the first search's choice
   (RAVAC__FLIP_SIDES_WEIGHT), from that choice and from the combining choice; the better
   end is kept. Then the guided start (RAVAC__FLIP_GUIDED_WEIGHT) may replace it, then the
   mirror start (RAVAC__FLIP_MIRROR_START), which may also open the sides term's gate. Then the
   sources move (ravac__flip_sources, and whole source parts:
   ravac__flip_source_parts), then sources and targets together (ravac__flip_joint), then a
   source moves and a match is dropped (ravac__flip_drop: *count can fall); when the sides
   term's gate opens only then, the targets are searched once more with it
   (RAVAC__FLIP_LATE_SIDES). The central-order term is on from the
   start when enough of both shapes' extremities are matched (RAVAC__FLIP_CENTRAL_SHARE). Its
   outward normals are *normal_s and *normal_t, computed here when still NULL and left there.
   With handedness (RAVAC_HANDEDNESS) its votes tell the twins apart: no estimates, no
   chirality, no central order, no moves of the sources. */
static ravac_status ravac__resolve_flips(const ravac__side *S, const ravac__side *T,
                                         const double *gamma, const ravac__ranking *rank,
                                         double tolerance, int handedness,
                                         float **normal_s, float **normal_t,
                                         ravac__match_pair *m, uint32_t *count, ravac__pool *pool)
{
    uint32_t n = *count;
    ravac__flip_search *f;
    ravac__sides *sides = NULL;
    uint32_t i, start[RAVAC__MAX_MATCH], end[RAVAC__MAX_MATCH];
    double fit, second;
    int exhaustive;
    ravac_status status;
    if (n < 4) return RAVAC_OK; /* three points always fit a proper rotation */
    f = RAVAC__ALLOC(pool, ravac__flip_search, 1);
    if (!f) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(f, 0, sizeof *f);
    f->S = S;
    f->T = T;
    f->gamma = gamma;
    f->n = f->n0 = n;
    f->chirality = handedness ? 0.0 : RAVAC__FLIP_CHIRALITY_WEIGHT;
    ravac__flip_part_init(T, f->part);
    ravac__flip_part_init(S, f->part_s);
    if (!handedness && RAVAC__FLIP_CENTRAL_WEIGHT > 0.0 &&
        (double)n >= RAVAC__FLIP_CENTRAL_SHARE * S->n &&
        (double)n >= RAVAC__FLIP_CENTRAL_SHARE * T->n) { /* see RAVAC__FLIP_CENTRAL_WEIGHT */
        if (!*normal_s) *normal_s = ravac__outward_normals(&S->shape->mesh, pool);
        if (!*normal_t) *normal_t = ravac__outward_normals(&T->shape->mesh, pool);
        if (!*normal_s || !*normal_t) return RAVAC_ERROR_OUT_OF_MEMORY;
        ravac__central_directions(S, *normal_s, ravac__centre(S), f->theta_s, f->theta_ok_s);
        ravac__central_directions(T, *normal_t, ravac__centre(T), f->theta_t, f->theta_ok_t);
        f->central = RAVAC__FLIP_CENTRAL_WEIGHT;
    }
    if (handedness) rank = NULL;
    for (i = 0; i < n; ++i) {
        ravac__extremity_position(S, m[i].source, f->x + 3 * i);
        f->target[i] = m[i].target;
        f->source[i] = m[i].source;
        f->top[i] = gamma[(size_t)m[i].source * RAVAC__MAX_MATCH + m[i].target];
        ravac__flip_options(f, rank, tolerance, i);
    }
    memcpy(start, f->target, n * sizeof *start);
    fit = ravac__flip_targets(f, &exhaustive);
    status = ravac__flip_sides_on(f, normal_s, normal_t, &sides, pool);
    if (status != RAVAC_OK) return status;
    if (f->sides > 0.0) {
        fit = ravac__flip_targets(f, &exhaustive); /* from the first search's choice */
        if (!exhaustive) { /* and from the combining choice (every choice: the same end) */
            memcpy(end, f->target, n * sizeof *end);
            memcpy(f->target, start, n * sizeof *start);
            second = ravac__flip_targets(f, &exhaustive);
            if (second < fit) fit = second;
            else memcpy(f->target, end, n * sizeof *end);
        }
    }
    if (!handedness && RAVAC__FLIP_GUIDED_WEIGHT > 0.0) { /* the guided start */
        double guided;
        status = ravac__flip_sides_tables(f, normal_s, normal_t, &sides, pool);
        if (status != RAVAC_OK) return status;
        memcpy(end, f->target, n * sizeof *end);
        memcpy(f->target, start, n * sizeof *start);
        ravac__flip_guided_search(f, 1);
        guided = ravac__flip_fit(f, INFINITY);
        ravac__flip_local(f, &guided);
        if (guided < fit) fit = guided;
        else memcpy(f->target, end, n * sizeof *end);
    }
    if (!handedness && RAVAC__FLIP_MIRROR_START) { /* the mirror start */
        status = ravac__flip_mirror(f, normal_s, normal_t, &sides, pool, &fit);
        if (status != RAVAC_OK) return status;
    }
    if (!handedness) ravac__flip_sources(f, tolerance, &fit);
    for (i = 0; !handedness && RAVAC__FLIP_SOURCE_PARTS && i < RAVAC__MAX_MATCH &&
                ravac__flip_source_parts(f, tolerance, &fit); ++i)
        ravac__flip_sources(f, tolerance, &fit);
    if (!handedness && RAVAC__FLIP_JOINT) ravac__flip_joint(f, rank, tolerance, &fit);
    if (!handedness && RAVAC__FLIP_DROP) ravac__flip_drop(f, tolerance, &fit);
    if (RAVAC__FLIP_LATE_SIDES && !(f->sides > 0.0)) { /* the gate opened after the source moves */
        status = ravac__flip_sides_on(f, normal_s, normal_t, &sides, pool);
        if (status != RAVAC_OK) return status;
        if (f->sides > 0.0) ravac__flip_targets(f, &exhaustive);
    }
    if (!handedness && RAVAC__FLIP_MIRROR_START && RAVAC__FLIP_MIRROR_END) {
        fit = ravac__flip_fit(f, INFINITY);
        status = ravac__flip_mirror(f, normal_s, normal_t, &sides, pool, &fit);
        if (status != RAVAC_OK) return status;
    }
    *count = n = f->n;
    for (i = 0; i < n; ++i) {
        m[i].source = f->source[i];
        m[i].target = f->target[i];
        m[i].confidence = gamma[f->source[i] * RAVAC__MAX_MATCH + f->target[i]];
    }
    ravac__sort_matches(m, n);
    ravac__free(pool, sides);
    ravac__free(pool, f);
    return RAVAC_OK;
}

static ravac_status ravac__combine(const double *gamma, uint32_t ns, uint32_t nt,
                                   const ravac__match_config *cfg, ravac__match_pair *out,
                                   uint32_t *out_count, size_t *rounds, ravac__pool *pool)
{
    float cost[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH];
    uint32_t r2c[RAVAC__MAX_MATCH], i, n;
    ravac__matrix C;
    ravac__high_confidence(gamma, ns, nt, cfg->confidence_jump, cost);
    C.data = cost;
    C.rows = ns;
    C.cols = nt;
    for (*rounds = 1;; ++*rounds) {
        ravac_status status = ravac__assign(&C, NULL, 0, r2c, NULL, pool);
        if (status != RAVAC_OK) return status;
        for (i = 0, n = 0; i < ns; ++i) {
            if (r2c[i] == RAVAC_NO_MATCH) continue;
            out[n].source = i;
            out[n].target = r2c[i];
            out[n].confidence = gamma[i * RAVAC__MAX_MATCH + r2c[i]];
            ++n;
        }
        ravac__sort_matches(out, n);
        if (!ravac__has_outlier(out, n, cfg->outlier_jump)) break;
        cost[out[n - 1].source * nt + out[n - 1].target] = INFINITY;
    }
    *out_count = n;
    return RAVAC_OK;
}

#ifndef RAVAC__EXTEND_TOLERANCE
#define RAVAC__EXTEND_TOLERANCE 0.08 /* relative geodesic disagreement of a counterpart */
#endif
/* A bent tail: on TOSCA low-res horse0 -> horse5 the tails' disagreement is 0.087 and no
   other pairing of either comes near it (the next: 0.29), but the tolerance kept the tail
   out of the landmarks, and its vertices took images from the far hooves and ears (errors
   of 0.12-0.14 of the diameter; vertex map D_grd 0.018). Mirror twins are rivals of each
   other, with near-equal disagreements, so they still need RAVAC__EXTEND_TOLERANCE. */
#ifndef RAVAC__EXTEND_UNIQUE_TOLERANCE
#define RAVAC__EXTEND_UNIQUE_TOLERANCE 0.16
#endif
#ifndef RAVAC__EXTEND_RATIO
#define RAVAC__EXTEND_RATIO 0.5
#endif

/* Where the geodesics of extremity e of side A (the source when source_side) to the matches
   m (all but the one at index skip) point on side B: the vertex w of B with the least
   sum over them of |g_A(e, a) - k g_B(w, b)|, k = kappa when A is the source, else
   1 / kappa. *error gets that sum over the summed g_A(e, a), *size their mean.
   RAVAC_NO_MATCH when e does not reach every a, or all of them are at distance 0. */
static uint32_t ravac__agreeing_vertex(const ravac__side *S, const ravac__side *T, double kappa,
                                       const ravac__match_pair *m, uint32_t count, uint32_t skip,
                                       int source_side, uint32_t e, double *error, double *size)
{
    const ravac__side *A = source_side ? S : T, *B = source_side ? T : S;
    double k = source_side ? kappa : 1.0 / kappa, sum = 0.0, best = INFINITY;
    uint32_t l, w, used = 0, found = RAVAC_NO_MATCH, n = B->shape->mesh.vertex_count;
    for (l = 0; l < count; ++l) {
        double g = ravac__g(A, e, source_side ? m[l].source : m[l].target);
        if (l == skip) continue;
        if (g == INFINITY) return RAVAC_NO_MATCH;
        sum += g;
        ++used;
    }
    if (!(sum > 0.0)) return RAVAC_NO_MATCH;
    for (w = 0; w < n; ++w) {
        double err = 0.0;
        for (l = 0; l < count && err < best; ++l) {
            uint32_t a = source_side ? m[l].source : m[l].target;
            uint32_t b = source_side ? m[l].target : m[l].source;
            if (l != skip) err += fabs(ravac__g(A, e, a) - k * B->field[b][w]);
        }
        if (err < best) best = err, found = w;
    }
    *error = best / sum;
    *size = sum / used;
    return found;
}

#ifndef RAVAC__CUT_FILTER
#define RAVAC__CUT_FILTER 1
#endif
/* Does extremity e lie on a cut: on the mesh boundary, with boundary vertices connected to
   it (through graph links between boundary vertices) as far as RAVAC__CUT_RIM times the
   shape's diameter from it? A crop's cut limb has a rim of about the limb's width (SCAPE
   crops: 0.08); the small holes of the corpus meshes, some at a tip, reach at most 0.03.
   seen and stack: scratch of vertex_count entries (ravac__rim_of's); seen all 0, and left
   so. */
static int ravac__on_cut(const ravac__side *side, uint32_t e, unsigned char *seen, uint32_t *stack)
{
    uint32_t count = ravac__rim_of(&side->shape->mesh, side->vertex[e], stack, seen);
    return ravac__rim_reach(side, e, stack, count) >= (float)RAVAC__CUT_RIM * side->shape->diameter;
}

/* Beyond the paper: a cut (a crop's removed hand) leaves a stump whose rim holds its mu
   maximum, so the stump's extremity lies on the cut (ravac__on_cut), and it can win the
   removed tip of the other shape (a body's hand) on geodesics that are short by the removed
   length. A pair with exactly one tip on a cut is kept only when that tip's geodesics to the
   other matches point at the other tip: the vertex they agree on best
   (ravac__agreeing_vertex) within RAVAC__EXTEND_TOLERANCE times their mean of it. Else the
   other tip has no counterpart and stays unmatched. Only with at least 3 other matches;
   *count gets the new count. */
static ravac_status ravac__cut_filter(const ravac__side *S, const ravac__side *T,
                                      ravac__match_pair *m, uint32_t *count, ravac__pool *pool)
{
    unsigned char drop[RAVAC__MAX_MATCH], *seen;
    double kappa = ravac__pair_scale(S, T, m, *count), error, size;
    uint32_t i, kept = 0, n = S->shape->mesh.vertex_count > T->shape->mesh.vertex_count
                                 ? S->shape->mesh.vertex_count : T->shape->mesh.vertex_count, *stack;
    if (*count < 4) return RAVAC_OK;
    seen = RAVAC__ALLOC(pool, unsigned char, n);
    stack = RAVAC__ALLOC(pool, uint32_t, n);
    if (!seen || !stack) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(seen, 0, n);
    for (i = 0; i < *count; ++i) {
        int open_s = ravac__on_cut(S, m[i].source, seen, stack);
        int open_t = ravac__on_cut(T, m[i].target, seen, stack);
        uint32_t e = open_s ? m[i].source : m[i].target, f = open_s ? m[i].target : m[i].source, w;
        const ravac__side *B = open_s ? T : S;
        double k = open_s ? kappa : 1.0 / kappa;
        drop[i] = 0;
        if (open_s == open_t) continue;
        w = ravac__agreeing_vertex(S, T, kappa, m, *count, i, open_s, e, &error, &size);
        if (w != RAVAC_NO_MATCH) drop[i] = k * B->field[f][w] > RAVAC__EXTEND_TOLERANCE * size;
    }
    for (i = 0; i < *count; ++i)
        if (!drop[i]) m[kept++] = m[i];
    *count = kept;
    ravac__free(pool, stack);
    ravac__free(pool, seen);
    return RAVAC_OK;
}

/* Beyond the paper: when the cut filter drops a match that the flip resolution had moved
   away from its combining target, the source takes that target back if no match holds it
   (the combining's choice, by the votes). On a crop of TOSCA low-res horse5 (ravac-bench
   --crop 2), the search moved the front left hoof's match (vote 0.61) onto a stump of the
   cut (vote 0, an alternative by its estimate), the filter dropped it, and the hoof's leg
   was left without a landmark: vertex map false matches 0.16 -> 0.87. Measured (ravac-bench
   --threads 1 --limit 4 --crop 1 / 2 / 3): false matches 0.188 / 0.235 / 0.240 -> 0.178 /
   0.198 / 0.240 (that pair 0.87 -> 0, tosca-lowres cat1 -> its crop 0.84 -> 0.61, nothing
   worse); the 88, 32 and 69 pairs of the README's sets, the 35 partial and the 51
   dense-suite pairs the same bits. combined: the combining's matches (count_combined); the
   restored pairs pass the filter again. With RAVAC__CUT_FALLBACK 0, the cut filter alone. */
#ifndef RAVAC__CUT_FALLBACK
#define RAVAC__CUT_FALLBACK 1
#endif
static ravac_status ravac__cut_fallback(const ravac__side *S, const ravac__side *T, const double *gamma,
                                        const ravac__match_pair *combined, uint32_t count_combined,
                                        ravac__match_pair *m, uint32_t *count, ravac__pool *pool)
{
    uint32_t before = *count, i, j, added = 0;
    ravac__match_pair kept[RAVAC__MAX_MATCH];
    ravac_status status;
    memcpy(kept, m, before * sizeof *m);
    status = ravac__cut_filter(S, T, m, count, pool);
    if (!RAVAC__CUT_FALLBACK || status != RAVAC_OK || *count == before) return status;
    for (i = 0; i < before; ++i) {
        uint32_t s = kept[i].source, t0 = RAVAC_NO_MATCH;
        for (j = 0; j < *count && m[j].source != s; ++j) {}
        if (j < *count) continue; /* still matched */
        for (j = 0; j < count_combined; ++j)
            if (combined[j].source == s) t0 = combined[j].target;
        if (t0 == RAVAC_NO_MATCH || t0 == kept[i].target) continue;
        for (j = 0; j < *count && m[j].target != t0; ++j) {}
        if (j < *count) continue; /* taken */
        m[*count].source = s;
        m[*count].target = t0;
        m[*count].confidence = gamma[(size_t)s * RAVAC__MAX_MATCH + t0];
        ++*count;
        ++added;
    }
    if (!added) return RAVAC_OK;
    ravac__sort_matches(m, *count);
    return ravac__cut_filter(S, T, m, count, pool);
}

#ifndef RAVAC__NEAR_SWAPS
#define RAVAC__NEAR_SWAPS 1
#endif
#ifndef RAVAC__NEAR_SWAP_RADIUS
#define RAVAC__NEAR_SWAP_RADIUS 0.15 /* share of the diameter: two tips of one part */
#endif
#ifndef RAVAC__NEAR_SWAP_GAIN
#define RAVAC__NEAR_SWAP_GAIN 0.03   /* the relative distortion a swap must save */
#endif

/* Beyond the paper: two tips of one part (a heel and the toe of a foot) can take each
   other's partners, and the mirror-twin search does not look at them (they are no twins):
   SCAPE mesh001 -> mesh012 had one foot's heel and toe crossed, the true pairs without a vote.
   Two matches whose tips lie within RAVAC__NEAR_SWAP_RADIUS of the diameter of each other on
   both shapes swap their targets when that lowers the geodesic distortion of the whole map
   by RAVAC__NEAR_SWAP_GAIN of it; the best such swap first, until none is left. Measured
   (extremity D_grd, ravac-bench --threads 1 --flags 3): the 88 pairs of sets (1) and (2),
   --limit 8, 0.0515 -> 0.0509 (SCAPE mesh001 -> mesh012 0.042 -> 0.014, tosca-lowres
   centaur0 -> michael0 0.051 -> 0.024, centaur1 -> horse5 0.087 -> 0.089); all 20 SCAPE pairs
   0.0675 -> 0.0661; the 32 hi-res pairs and the 17 full -> crop pairs unchanged. */
static void ravac__near_swaps(const ravac__side *S, const ravac__side *T, const double *gamma,
                              ravac__match_pair *m, uint32_t count)
{
    double rs = RAVAC__NEAR_SWAP_RADIUS * S->shape->diameter;
    double rt = RAVAC__NEAR_SWAP_RADIUS * T->shape->diameter;
    uint32_t round, i, j;
    for (round = 0; round < count; ++round) {
        double base = ravac__match_distortion(S, T, m, count), best = base * (1.0 - RAVAC__NEAR_SWAP_GAIN);
        uint32_t bi = RAVAC_NO_MATCH, bj = 0, x;
        for (i = 0; i < count; ++i)
            for (j = i + 1; j < count; ++j) {
                double d;
                if (!(ravac__g(S, m[i].source, m[j].source) <= rs) ||
                    !(ravac__g(T, m[i].target, m[j].target) <= rt))
                    continue;
                x = m[i].target, m[i].target = m[j].target, m[j].target = x;
                d = ravac__match_distortion(S, T, m, count);
                x = m[i].target, m[i].target = m[j].target, m[j].target = x;
                if (d < best) best = d, bi = i, bj = j;
            }
        if (bi == RAVAC_NO_MATCH) break;
        x = m[bi].target, m[bi].target = m[bj].target, m[bj].target = x;
        m[bi].confidence = gamma[m[bi].source * RAVAC__MAX_MATCH + m[bi].target];
        m[bj].confidence = gamma[m[bj].source * RAVAC__MAX_MATCH + m[bj].target];
    }
    ravac__sort_matches(m, count);
}

/* >>dense ============================================================================== */

struct ravac_correspondence {
    ravac__pool pool;
    size_t pair_count;
    ravac_pair *pairs;
    size_t dense_count;
    ravac_pair *dense;
    uint32_t *vertex_map;    /* source input_count entries, or NULL (RAVAC_NO_FULL_MAP) */
    ravac_match_stats stats;
};


/* Section 7: the dense map. Every 3-subset of the final extremity map (of its
   RAVAC__DENSE_PAIRS most confident pairs; see RAVAC__DENSE_USES for those left out) has
   its regions resampled, starting from the samples earlier regions placed inside it, and
   matched with the three extremity pairs forced, so that a source sample collects one
   candidate target per region it lies in. The candidates are blended into one target
   vertex.

   Then the full vertex map: every source vertex in the union of those regions gets the
   target vertex w that minimises the disagreement of geodesic distances,
     E(w) = sum over extremity pairs (s, t) |g_S(v, s) - kappa g_T(w, t)|
          + sum over dense pairs (s^, t^) near v |g_S(v, s^) - kappa g_T(w, t^)|,
   found by descent on the target graph from the image of a neighbour (the vertices are
   visited breadth first from the dense samples). The extremity terms place v on the right
   part; the dense terms, from bounded fields around the nearby samples, place it
   precisely there (the far extremities alone hardly tell apart the sides of a limb). */

#define RAVAC__DENSE_PAIRS 12u    /* extremity pairs whose triplets are resampled, at most */
/* Beyond the paper: not every 3-subset. The triplets are taken in order (the pairs in
   ravac__spread_order, the triplets lexicographic), and one whose three pairs are each in
   RAVAC__DENSE_USES triplets already is left out. Every pair still anchors
   min(RAVAC__DENSE_USES, C(n - 1, 2)) regions (none changes up to 7 pairs), but the
   triplets grow as n rather than n^3: 10 pairs keep 64 of 120, 12 keep 90 of 220. The
   regions overlap so much that a source sample had ~60 candidates on tosca-hires horse0 ->
   horse5 (491 samples in 120 regions of ~240). Measured (ravac-bench --threads 1 --limit 8;
   dense and vertex-map seconds, full map D_grd and coverage; all -> 15):
   - the 51 pairs of the issue-5 suites: dense + vertex map 14.5 -> 6.9 s; full map 0.0178
     -> 0.0177; tosca-hires-horse 0.0053 -> 0.0048, tosca-hires-centaur 0.0130 -> 0.0129
     (coverage 0.984 -> 0.979), tosca-hires-part 0.0110 -> 0.0109 (0.960 -> 0.957), scape,
     scape-part and shrec16-cuts-cat the same bits; dense map D_grd tosca-hires-horse
     0.0128 -> 0.0146, faust 0.0166 -> 0.0202 (fewer samples: 484 -> 458 and 531 -> 386);
   - the 17 full -> crop pairs: false matches 0.194 -> 0.193, coverage 0.899 -> 0.898; 24
     generated crops (--limit 4 --crop 1): full map 0.0929 -> 0.0934, coverage 0.860 -> 0.853;
   - other caps: 21: the 51 pairs 0.0176, centaur coverage 0.977, crops 0.0921 / 0.856; 12:
     0.0174, centaur 0.959; 10: 0.0175, 0.963 and crops 0.0933 / 0.852.
   Time: horse0 -> horse5 (ravac-bench --limit 1, medians of 5) dense 0.284 -> 0.136 s,
   vertex map 0.149 -> 0.127 s (21: 0.186 and 0.130; 12: 0.086 and 0.067). */
#ifndef RAVAC__DENSE_USES
#define RAVAC__DENSE_USES 15u
#endif
/* The dense map samples more densely than the voting: its radius is RAVAC__DENSE_MAP_RADIUS
   times the voting's (dense_radius_factor), which gives 195-265 samples on a SCAPE pair,
   as the paper's Table 2 (~250), instead of 130-175. The samples are the full map's
   landmarks, and their fields reach RAVAC__LOCAL_RADIUS of these radii, along the mesh
   edges: the distances are short, and both shapes err alike (the chords took a quarter
   more time and measured no better, also between remeshed FAUST shapes); the weights' r0
   stays the voting's radius (with the new one, the generated crops below had coverage
   0.864, low-res TOSCA cat and gorilla 0.05-0.11 lower). Measured (full map D_grd,
   ravac-bench --threads 1; the former radius and 2.5 radii along the chords -> 0.82 and
   3.2 radii along the edges, the passes settled at 2%):
   - the four functional-maps pairs: tosca-lowres horse0 -> horse5 0.0091 -> 0.0069, SCAPE
     mesh000 -> mesh001 0.0148 -> 0.0094, FAUST tr_reg_000 -> tr_reg_007 0.0176 -> 0.0162,
     the SCAPE crop -> mesh010 0.0001 -> 0.0011;
   - scape (first 8) 0.0203 -> 0.0166, tosca-hires-horse 0.0057 -> 0.0052; the 17 full ->
     crop pairs 0.0319 -> 0.0313 (false matches 0.273 -> 0.294, coverage 0.908 -> 0.907);
     24 generated crops (--limit 4 --crop 1) 0.0935 -> 0.0927 (false matches 0.283 ->
     0.296, coverage 0.891 -> 0.882);
   - other settings (r0 the new radius, no RAVAC__FIT_SETTLED), on the functional-maps
     pairs (horse, SCAPE, FAUST): 0.82 with 3.5 radii 0.0066 / 0.0086 / 0.0154 (the dense
     and full-map stages then took about 5% longer than the voting on SCAPE), with 2.8 /
     3.0 radii 0.0086 / 0.0094 / 0.0162 and 0.0086 / 0.0096 / 0.0159; 0.82 and 2.5 radii
     along the chords 0.0094 / 0.0103 / 0.0167; 0.9 with 2.8 / 3.2 radii along the chords
     0.0111 / 0.0095 / 0.0165 and 0.0113 / 0.0096 / 0.0170; the former radius with 3.5
     radii along the chords 0.0088 / 0.0117 / 0.0173.
   Time: see the README ("Denser landmarks", "Limits and complexity"). */
#ifndef RAVAC__DENSE_MAP_RADIUS
#define RAVAC__DENSE_MAP_RADIUS 0.82
#endif
#ifndef RAVAC__LOCAL_RADIUS
#define RAVAC__LOCAL_RADIUS 3.2   /* dense landmark fields reach this many sampling radii */
#endif
#ifndef RAVAC__LOCAL_EDGES
#define RAVAC__LOCAL_EDGES 1      /* the landmark fields run along the mesh edges only */
#endif
#ifndef RAVAC__FIT_TOLERANCE
#define RAVAC__FIT_TOLERANCE 0.2 /* a vertex whose fit residual is larger gets no match */
#endif
/* Passes of the full map at most: the first, then passes that move the dense landmarks to
   the images of their samples until at most 1 / RAVAC__FIT_SETTLED of them moves (about a
   fixed point: on SCAPE mesh000 -> mesh001, 3.5 radii along the chords, the passes moved
   230, 202, 106, 44, 19, 12, 11 and 2 of its 259 landmarks; stopping at 2% saved 8% of the
   full map's time and moved horse0 -> horse5 0.0066 -> 0.0069, SCAPE 0.0086 -> 0.0087,
   FAUST 0.0154 -> 0.0154). Measured (full map D_grd,
   ravac-bench --threads 1; 2 passes, the former rule -> 8): tosca-lowres horse0 -> horse5
   0.0104 -> 0.0091, scape (first 8) 0.0216 -> 0.0207, tosca-hires-horse 0.0060 -> 0.0057,
   37 pairs of 13 suites 0.0340 -> 0.0337 (coverage 0.935 -> 0.942), the 17 full -> crop
   pairs 0.0330 -> 0.0320; 4 passes: horse0 -> horse5 0.0093. */
#ifndef RAVAC__FIT_ROUNDS
#define RAVAC__FIT_ROUNDS 8u
#endif
#ifndef RAVAC__FIT_SETTLED
#define RAVAC__FIT_SETTLED 50u /* the passes stop when at most 1 / this of the landmarks moved */
#endif
#define RAVAC__DESCENT_STEPS 256u /* moves of one descent, at most */
typedef struct ravac__dense_triplet {
    uint32_t pair[3];        /* indices into the final matches */
    uint32_t *source, *target; /* region samples (welded vertices), the extremities first */
    uint32_t ns, nt;
    double kappa;
    uint32_t *match;         /* ns: index into target, or RAVAC_NO_MATCH */
} ravac__dense_triplet;

typedef struct ravac__dense {
    const ravac__side *S, *T;
    const ravac__match_pair *pairs;
    uint32_t pair_count;
    double kappa;            /* global scale: kappa * target geodesic ~ source geodesic */
    ravac__dense_triplet *triplets;
    size_t triplet_count, tasks;
    int threaded;
    float **costs;           /* per task */
    ravac__sap *sap;         /* per task */
    const float *normal_s, *normal_t; /* outward vertex normals, NULL without orientation */
    double **handedness;     /* per task: 2 x RAVAC__MAX_DENSE (with the normals) */
} ravac__dense;

/* One shape's growing set of dense samples, shared by the regions. */
typedef struct ravac__sample_set {
    uint32_t *list, count;   /* welded vertices in the order placed */
    uint32_t *index;         /* per welded vertex: its position in list, or RAVAC_NO_MATCH */
    uint32_t *scratch;       /* RAVAC__MAX_DENSE: the region's first samples */
} ravac__sample_set;

static ravac_status ravac__sample_set_init(ravac__sample_set *s, uint32_t n, ravac__pool *pool)
{
    uint32_t v;
    s->list = RAVAC__ALLOC(pool, uint32_t, n);
    s->index = RAVAC__ALLOC(pool, uint32_t, n);
    s->scratch = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE);
    if (!s->list || !s->index || !s->scratch) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (v = 0; v < n; ++v) s->index[v] = RAVAC_NO_MATCH;
    s->count = 0;
    return RAVAC_OK;
}

static void ravac__sample_set_add(ravac__sample_set *s, uint32_t v)
{
    if (s->index[v] != RAVAC_NO_MATCH) return;
    s->index[v] = s->count;
    s->list[s->count++] = v;
}

/* Samples the region in w->mask (section 5.2), starting with first[0..3) and then every
   sample already in the set that lies in the region; new samples join the set. */
static uint32_t ravac__resample_region(const ravac_shape *shape, ravac__sampling_work *w,
                                       ravac__sample_set *set, const uint32_t *first,
                                       float radius, uint32_t *out)
{
    uint32_t i, count = 3, total;
    for (i = 0; i < 3; ++i) set->scratch[i] = first[i];
    for (i = 0; i < set->count && count < RAVAC__MAX_DENSE; ++i) {
        uint32_t v = set->list[i];
        if (w->mask[v] && v != first[0] && v != first[1] && v != first[2]) set->scratch[count++] = v;
    }
    total = ravac__dense_samples(shape, w, set->scratch, count, radius, out);
    for (i = 0; i < total; ++i) ravac__sample_set_add(set, out[i]);
    return total;
}

/* Beyond the paper (off with RAVAC_INTRINSIC_ONLY): distances to three extremities do not
   tell the two sides of the plane through them apart (a torso's front from its back), so a
   triplet's matching may send its samples to the mirror image. The cost of a pair of
   samples therefore also counts their handedness difference (ravac__handedness over the
   triplet's three fields), RAVAC__DENSE_HANDEDNESS_WEIGHT times the triplet's mean source
   geodesic for the largest difference (6), which no bending changes and a reflection
   reverses. Measured (ravac-bench --threads 1 --limit 8, the issue-5 suites; the 17 full
   -> crop pairs with --limit 20), full map D_grd without -> with weight 1:
   scape 0.0634 -> 0.0583, tosca-hires-horse 0.0070 -> 0.0060, the four functional-maps
   pairs 0.0159 -> 0.0130, the full -> crop pairs 0.0379 -> 0.0337 (false matches 0.284 ->
   0.279); weights 0.2, 0.5, 2, 3, 10 gave scape 0.0590, 0.0591, 0.0578, 0.0588, 0.0588 and
   the functional-maps pairs 0.0125, 0.0123, 0.0137, 0.0142, 0.0149. The orientation filter
   still helps on top of it: without it, scape 0.0601, the full -> crop pairs 0.0352. */
#ifndef RAVAC__DENSE_HANDEDNESS_WEIGHT
#define RAVAC__DENSE_HANDEDNESS_WEIGHT 1.0
#endif

static void ravac__dense_match_task(size_t task, void *context)
{
    ravac__dense *D = (ravac__dense *)context;
    size_t slot = D->threaded ? task : 0, t;
    for (t = task; t < D->triplet_count; t += D->tasks) {
        ravac__dense_triplet *R = &D->triplets[t];
        const float *fs[3], *ft[3];
        float *c = D->costs[slot];
        ravac__matrix cost;
        ravac__assign_pair forced[3];
        uint32_t p, q, l;
        for (l = 0; l < 3; ++l) {
            fs[l] = D->S->field[D->pairs[R->pair[l]].source];
            ft[l] = D->T->field[D->pairs[R->pair[l]].target];
            forced[l].row = forced[l].col = l;
        }
        for (p = 0; p < R->ns; ++p)
            for (q = 0; q < R->nt; ++q) {
                double d = 0.0;
                for (l = 0; l < 3; ++l) d += fabs(fs[l][R->source[p]] - R->kappa * ft[l][R->target[q]]);
                c[(size_t)p * R->nt + q] = (float)d;
            }
        if (D->handedness) { /* see RAVAC__DENSE_HANDEDNESS_WEIGHT */
            double *hs = D->handedness[slot], *ht = hs + RAVAC__MAX_DENSE, weight = 0.0;
            for (l = 0; l < 3; ++l)
                weight += ravac__g(D->S, D->pairs[R->pair[l]].source,
                                   D->pairs[R->pair[(l + 1) % 3]].source);
            weight *= RAVAC__DENSE_HANDEDNESS_WEIGHT / (3.0 * 6.0);
            for (p = 0; p < R->ns; ++p)
                hs[p] = ravac__handedness(&D->S->shape->mesh, D->normal_s, R->source[p], fs);
            for (q = 0; q < R->nt; ++q)
                ht[q] = ravac__handedness(&D->T->shape->mesh, D->normal_t, R->target[q], ft);
            ravac__add_handedness(c, hs, R->ns, ht, R->nt, weight);
        }
        cost.data = c;
        cost.rows = R->ns;
        cost.cols = R->nt;
        if (ravac__sap_solve(&D->sap[slot], &cost, forced, 3, R->match, NULL) != RAVAC_OK)
            for (p = 0; p < R->ns; ++p) R->match[p] = RAVAC_NO_MATCH;
    }
}

/* Does extremity e of side A have a counterpart on side B: some vertex w of B whose
   geodesics to the matched pairs agree with e's (ravac__agreeing_vertex), mean
   |g_A(e, a) - k g_B(w, b)| below RAVAC__EXTEND_TOLERANCE times mean g_A(e, a)? *w gets the
   vertex that agrees best (RAVAC_NO_MATCH: none), *gap that mean (in A's units). */
static int ravac__has_counterpart(const ravac__dense *D, int source_side, uint32_t e,
                                  uint32_t *w, double *gap)
{
    double error = INFINITY, size = 0.0;
    *w = ravac__agreeing_vertex(D->S, D->T, D->kappa, D->pairs, D->pair_count, RAVAC_NO_MATCH,
                                source_side, e, &error, &size);
    *gap = error * size;
    return *w != RAVAC_NO_MATCH && error < RAVAC__EXTEND_TOLERANCE;
}

/* Beyond the paper: a tip on a cut without a counterpart (a crop's stump: the other shape
   goes on beyond it) gives way on its own shape, but the other shape's region went on past
   the place where it points. The two regions then differ by the part beyond the cut, and
   the dense matching sends that part onto the stump. So each such tip's image is cut away
   too: around the vertex w of the other shape whose geodesics to the matched pairs agree
   best with the tip's (ravac__agreeing_vertex), within the tip's own radius (half its
   geodesic to the nearest member of the triplet) less the mean disagreement at w, in the
   other shape's units. Only tips on the mesh boundary: a tip inside a shape whose part the
   other lacks (a full body's removed hand) has no image beside a cut, and cutting the other
   shape's region there took the crop's stump area out (coverage of scape-part 0.965 ->
   0.924, shrec16-cuts-cat 0.997 -> 0.757). Measured (ravac-bench --threads 1; generated crops
   --limit 4 --crop 1 / 2 / 3, 24 pairs each): false matches 0.308 / 0.315 / 0.300 -> 0.297
   / 0.280 / 0.291, coverage 0.880 / 0.894 / 0.880 -> 0.873 / 0.890 / 0.877, vertex map
   D_grd 0.0957 / 0.0574 / 0.0650 -> 0.0938 / 0.0576 / 0.0642; the same bits on the 51 pairs
   of the issue-5 suites (--limit 8) and the 17 full -> crop pairs. With the counterpart
   test at 0.04 instead of RAVAC__EXTEND_TOLERANCE as well (more tips give way): false
   matches 0.237 / 0.224 / 0.248, but coverage 0.834 / 0.854 / 0.855, tosca-hires-centaur
   0.984 -> 0.910, the 17 pairs' false matches 0.245 -> 0.257. */
#ifndef RAVAC__REGION_IMAGES
#define RAVAC__REGION_IMAGES 1
#endif

/* Beyond the paper: a part the other shape lost to a cut, a hand beyond a crop's wrist, has
   its tips pass the counterpart test: the test is relative (RAVAC__EXTEND_TOLERANCE of the
   tip's mean geodesic to the pairs), and a hand is short beside the geodesics to the feet. The
   vertex that agrees best is then on the rim (every path from the tip crosses it), and the
   mean disagreement there is about the depth of the part beyond the rim. So a tip not on a
   boundary of its own, whose best vertex lies within that disagreement of the other shape's
   boundary, gives way too, when the disagreement is at least RAVAC__TIP_RIM_DEPTH of the
   other shape's diameter (a tip whose counterpart is merely near a cut stays: SCAPE mesh000
   -> a crop of mesh010 (--crop 3) had one 0.02 diameters from the rim, and its false
   matches went 0.179 -> 0.454 without this bound). Measured (ravac-bench --threads 1
   --limit 4 --crop 1, 24 pairs): false matches 0.246 -> 0.223, coverage 0.853 -> 0.850
   (FAUST tr_reg_007 -> the crop of tr_reg_024 without its left hand 0.759 -> 0.287;
   tr_reg_007 -> tr_reg_000, a wrong map, 0.195 -> 0.111); --crop 2 and 3 and the 17 full
   -> crop pairs: the same bits; of the 51 pairs of the issue-5 suites one changed (BCICP
   FAUST tr_reg_011 -> tr_reg_013, a remeshed target with holes: vertex map D_grd 0.0172 ->
   0.0174). */
#ifndef RAVAC__TIP_RIM_DEPTH
#define RAVAC__TIP_RIM_DEPTH 0.04
#endif

/* Per side X: the unmatched tips that RAVAC__TIP_RIM_DEPTH lets give way, into gives_way
   (X's, on X's tips), from pointed and disagreement (ravac__has_counterpart's, in X's
   units); k: X's units per the other side's. w: work arrays of the other side. */
static ravac_status ravac__tips_beyond_rim(const ravac__side *X, const ravac__side *Y, double k,
                                           const uint32_t *pointed, const double *disagreement,
                                           unsigned char *gives_way, ravac__dijkstra *w,
                                           ravac__pool *pool)
{
    const ravac__mesh *my = &Y->shape->mesh;
    uint32_t a, *list;
    double reach = 0.0, gap[RAVAC__MAX_MATCH]; /* per tip that may give way, in Y's units; else 0 */
    float *rim;
    for (a = 0; a < X->n; ++a) {
        gap[a] = gives_way[a] || X->shape->mesh.boundary[X->vertex[a]] ? 0.0 : disagreement[a] / k;
        if (!(gap[a] >= RAVAC__TIP_RIM_DEPTH * Y->shape->diameter)) gap[a] = 0.0;
        if (gap[a] > reach) reach = gap[a];
    }
    if (!(reach > 0.0)) return RAVAC_OK;
    list = RAVAC__ALLOC(pool, uint32_t, my->vertex_count);
    rim = RAVAC__ALLOC(pool, float, my->vertex_count);
    if (!list || !rim) return RAVAC_ERROR_OUT_OF_MEMORY;
    ravac__boundary_field(my, w, list, rim, (float)reach); /* none: rim all INFINITY */
    for (a = 0; a < X->n; ++a)
        if (gap[a] > 0.0 && rim[pointed[a]] <= gap[a]) gives_way[a] = 1;
    ravac__free(pool, rim);
    ravac__free(pool, list);
    return RAVAC_OK;
}

/* The triplets of pairs 0 .. n - 1 (n at most RAVAC__MAX_MATCH) that the dense map
   resamples, in lexicographic order into out[].pair: every 3-subset but those whose three
   pairs are each in uses kept triplets already (see RAVAC__DENSE_USES). Returns their
   number. */
static size_t ravac__dense_plan(uint32_t n, uint32_t uses, ravac__dense_triplet *out)
{
    uint32_t in[RAVAC__MAX_MATCH], a, b, c;
    size_t t = 0;
    memset(in, 0, sizeof in);
    for (a = 0; a < n; ++a)
        for (b = a + 1; b < n; ++b)
            for (c = b + 1; c < n; ++c) {
                if (in[a] >= uses && in[b] >= uses && in[c] >= uses) continue;
                ++in[a], ++in[b], ++in[c];
                out[t].pair[0] = a;
                out[t].pair[1] = b;
                out[t++].pair[2] = c;
            }
    return t;
}

/* The triplets of the first min(pair_count, RAVAC__DENSE_PAIRS) pairs (ravac__dense_plan),
   their regions and samples (sequential: each region starts from the samples of the earlier
   ones), and the union of the source regions in covered. *radius gets the mean source
   sampling radius. The cover disks' chunks end in *spare (spare NULL: freed).
   Unlike the voting's, these regions do not give way to an unmatched tip that has a
   counterpart (ravac__has_counterpart): a common part the combining dropped (a horse's
   tail) still needs samples, while a part with no counterpart stays out. Measured against
   giving way to every tip (ravac-bench --limit 8, full map D_grd and coverage):
   tosca-hires-horse 0.0109 -> 0.0074 and 0.983 -> 0.998; scape 0.0922 -> 0.0892 and
   0.967 -> 0.986; tosca-hires-part 0.0381 -> 0.0380, 0.874 -> 0.888, false matches
   0.232 -> 0.179; scape-part 0.0922 -> 0.0943, 0.908 -> 0.927; 8 full -> crop pairs
   0.0625 -> 0.0613, false matches 0.502 -> 0.501; the four functional-maps pairs 0.0241 ->
   0.0229, 0.919 -> 0.985. Without the counterpart test (no unmatched tip given way to) a
   removed limb is mapped onto a closed target (tests/test_match.cpp: false matches 0.94). */
static ravac_status ravac__dense_regions(ravac__dense *D, ravac__sample_set *ss,
                                         ravac__sample_set *ts, unsigned char *covered,
                                         double dense_radius_factor, double *radius,
                                         ravac__run_chunk **spare, const ravac_hooks *hooks,
                                         ravac__pool *pool)
{
    const ravac__mesh *ms = &D->S->shape->mesh, *mt = &D->T->shape->mesh;
    uint32_t n = D->pair_count < RAVAC__DENSE_PAIRS ? D->pair_count : RAVAC__DENSE_PAIRS;
    uint32_t a, v, l;
    size_t t;
    double radius_sum = 0.0;
    unsigned char give_way_s[RAVAC__MAX_MATCH], give_way_t[RAVAC__MAX_MATCH];
    /* per side X (0: source, 1: target): for each unmatched maximum of X, the vertex of the
       other side its geodesics point at (ravac__has_counterpart) and their mean disagreement
       there; then, see RAVAC__REGION_IMAGES, X's tips on a cut without a counterpart, the
       field from that vertex, the disagreement (X's units) and the radius of a triplet's cut */
    uint32_t pointed[2][RAVAC__MAX_MATCH];
    double disagreement[2][RAVAC__MAX_MATCH];
    float *image_field[2][RAVAC__MAX_MATCH];
    uint32_t image_tip[2][RAVAC__MAX_MATCH], image_count[2] = {0, 0};
    double image_gap[2][RAVAC__MAX_MATCH], image_radius[2][RAVAC__MAX_MATCH];
    ravac__sampling_work ws, wt;
    ravac__disks disks[2];  /* a sample's cover is the same in every region it lies in */
    ravac_status status = ravac__sampling_work_init(&ws, ms->vertex_count, pool);
    if (status == RAVAC_OK) status = ravac__sampling_work_init(&wt, mt->vertex_count, pool);
    if (status == RAVAC_OK) status = ravac__disks_init(&disks[0], ms->vertex_count, pool);
    if (status == RAVAC_OK) status = ravac__disks_init(&disks[1], mt->vertex_count, pool);
    if (status != RAVAC_OK) return status;
    ws.disks = &disks[0];
    wt.disks = &disks[1];
    disks[0].spare = disks[1].spare = spare; /* the voting's chunks */
    D->triplets = RAVAC__ALLOC(pool, ravac__dense_triplet, (size_t)n * (n - 1) * (n - 2) / 6 + 1);
    if (!D->triplets) return RAVAC_ERROR_OUT_OF_MEMORY;
    D->triplet_count = ravac__dense_plan(n, RAVAC__DENSE_USES, D->triplets);
    memset(give_way_s, 0, sizeof give_way_s);
    memset(give_way_t, 0, sizeof give_way_t);
    for (a = 0; a < D->pair_count; ++a) { /* every matched extremity is a sample, and a tip
                                             the regions give way to */
        ravac__sample_set_add(ss, D->S->vertex[D->pairs[a].source]);
        ravac__sample_set_add(ts, D->T->vertex[D->pairs[a].target]);
        give_way_s[D->pairs[a].source] = 1;
        give_way_t[D->pairs[a].target] = 1;
    }
    for (l = 0; l < 2; ++l) { /* and so is an unmatched one without a counterpart */
        const ravac__side *X = l ? D->T : D->S;
        unsigned char *gives_way = l ? give_way_t : give_way_s;
        for (a = 0; a < X->n; ++a) {
            pointed[l][a] = RAVAC_NO_MATCH;
            gives_way[a] = gives_way[a] || !X->is_max[a] ||
                           !ravac__has_counterpart(D, !l, a, &pointed[l][a], &disagreement[l][a]);
        }
    }
    for (l = 0; RAVAC__TIP_RIM_DEPTH > 0.0 && l < 2; ++l) {
        status = ravac__tips_beyond_rim(l ? D->T : D->S, l ? D->S : D->T,
                                        l ? 1.0 / D->kappa : D->kappa, pointed[l],
                                        disagreement[l], l ? give_way_t : give_way_s,
                                        l ? &ws.dijkstra : &wt.dijkstra, pool);
        if (status != RAVAC_OK) return status;
    }
    for (l = 0; RAVAC__REGION_IMAGES && l < 2; ++l) {
        const ravac__side *X = l ? D->T : D->S, *Y = l ? D->S : D->T;
        const unsigned char *gives_way = l ? give_way_t : give_way_s;
        for (a = 0; a < X->n; ++a) { /* pointed: an unmatched maximum's */
            float *f;
            if (!gives_way[a] || pointed[l][a] == RAVAC_NO_MATCH ||
                !X->shape->mesh.boundary[X->vertex[a]])
                continue;
            f = RAVAC__ALLOC(pool, float, Y->shape->mesh.vertex_count);
            if (!f) return RAVAC_ERROR_OUT_OF_MEMORY;
            ravac__geodesic_field(&Y->shape->mesh.graph, l ? &ws.dijkstra : &wt.dijkstra, f,
                                  &pointed[l][a], 1, Y->shape->edges_only);
            image_field[l][image_count[l]] = f;
            image_tip[l][image_count[l]] = a;
            image_gap[l][image_count[l]++] = disagreement[l][a];
        }
    }
    for (t = 0; t < D->triplet_count; ++t) {
        ravac__dense_triplet *R = &D->triplets[t];
        uint32_t ms3[3], mt3[3], fs[3], ft[3];
        double area_s, g_s, g_t, r;
        for (l = 0; l < 3; ++l) {
            ms3[l] = D->pairs[R->pair[l]].source;
            mt3[l] = D->pairs[R->pair[l]].target;
            fs[l] = D->S->vertex[ms3[l]];
            ft[l] = D->T->vertex[mt3[l]];
        }
        R->kappa = 0.0;
        for (l = 0; l < 3; ++l) {
            double gt = ravac__g(D->T, mt3[l], mt3[(l + 1) % 3]);
            R->kappa += gt > 0.0 ? ravac__g(D->S, ms3[l], ms3[(l + 1) % 3]) / gt : D->kappa;
        }
        R->kappa /= 3.0;
        if (!(R->kappa > 0.0) || R->kappa == INFINITY) R->kappa = D->kappa;
        R->source = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE);
        R->target = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE);
        R->match = RAVAC__ALLOC(pool, uint32_t, RAVAC__MAX_DENSE);
        if (!R->source || !R->target || !R->match) return RAVAC_ERROR_OUT_OF_MEMORY;
        for (l = 0; l < 2; ++l) { /* the other side's cut around the image of X's tip */
            const ravac__side *X = l ? D->T : D->S;
            const uint32_t *m3 = l ? mt3 : ms3;
            double k = l ? 1.0 / D->kappa : D->kappa; /* X's units / k: the other's */
            for (v = 0; v < image_count[l]; ++v) {
                double nearest_d = INFINITY;
                uint32_t q;
                for (q = 0; q < 3; ++q)
                    if (ravac__g(X, m3[q], image_tip[l][v]) < nearest_d) nearest_d = ravac__g(X, m3[q], image_tip[l][v]);
                image_radius[l][v] = nearest_d == INFINITY ? 0.0 : (0.5 * nearest_d - image_gap[l][v]) / k;
            }
        }
        area_s = ravac__region(D->S, ms3, give_way_s, (const float *const *)image_field[1],
                               image_radius[1], image_count[1], &ws, &g_s);
        ravac__region(D->T, mt3, give_way_t, (const float *const *)image_field[0],
                      image_radius[0], image_count[0], &wt, &g_t);
        for (v = 0; v < ms->vertex_count; ++v) covered[v] |= ws.mask[v];
        r = dense_radius_factor * sqrt(area_s / 3.14159265358979323846);
        radius_sum += r;
        R->ns = ravac__resample_region(D->S->shape, &ws, ss, fs, (float)r, R->source);
        R->nt = ravac__resample_region(D->T->shape, &wt, ts, ft, (float)(r / R->kappa), R->target);
        if (disks[0].failed || disks[1].failed) return RAVAC_ERROR_OUT_OF_MEMORY;
        if (ravac__progress(hooks, 0.5f * (float)(t + 1) / (float)D->triplet_count, "dense"))
            return RAVAC_ERROR_CANCELLED;
    }
    *radius = t ? radius_sum / (double)t : 0.0;
    for (l = 0; l < 2; ++l)
        for (v = image_count[l]; v > 0; --v) ravac__free(pool, image_field[l][v - 1]);
    ravac__disks_free(&disks[1], spare);
    ravac__disks_free(&disks[0], spare);
    ravac__sampling_work_free(&wt, pool);
    ravac__sampling_work_free(&ws, pool);
    return RAVAC_OK;
}

/* Blends the candidates of each source sample: the candidate with the least summed
   Euclidean distance to the others (a medoid: it is always one of them, never a point
   between two far-apart candidates), or with RAVAC_DENSE_MEAN the target vertex nearest
   the mean candidate position (the paper). Confidence: the share of candidates within
   radius (target units) of the chosen vertex. */
static ravac_status ravac__dense_blend(const ravac__dense *D, const ravac__sample_set *ss,
                                       int mean, double radius, uint32_t *blend, float *confidence,
                                       ravac__pool *pool)
{
    const ravac__mesh *mt = &D->T->shape->mesh;
    uint32_t *offsets = RAVAC__ALLOC(pool, uint32_t, ss->count + 1), *cand, i, p, k;
    size_t t, total = 0;
    if (!offsets) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(offsets, 0, (ss->count + 1) * sizeof *offsets);
    for (t = 0; t < D->triplet_count; ++t)
        for (p = 0; p < D->triplets[t].ns; ++p)
            if (D->triplets[t].match[p] != RAVAC_NO_MATCH) {
                ++offsets[ss->index[D->triplets[t].source[p]] + 1];
                ++total;
            }
    for (i = 0; i < ss->count; ++i) offsets[i + 1] += offsets[i];
    cand = RAVAC__ALLOC(pool, uint32_t, total + 1);
    if (!cand) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (t = 0; t < D->triplet_count; ++t) { /* triplet order: the lists are deterministic */
        const ravac__dense_triplet *R = &D->triplets[t];
        for (p = 0; p < R->ns; ++p)
            if (R->match[p] != RAVAC_NO_MATCH) cand[offsets[ss->index[R->source[p]]]++] = R->target[R->match[p]];
    }
    for (i = ss->count; i > 0; --i) offsets[i] = offsets[i - 1];
    offsets[0] = 0;
    for (i = 0; i < ss->count; ++i) {
        const uint32_t *c = cand + offsets[i];
        uint32_t count = offsets[i + 1] - offsets[i], best = RAVAC_NO_MATCH, agree = 0;
        if (count == 0) {
            blend[i] = RAVAC_NO_MATCH;
            confidence[i] = 0.0f;
            continue;
        }
        if (mean) {
            double centre[3] = {0.0, 0.0, 0.0}, nearest_d = INFINITY;
            float fc[3];
            uint32_t v;
            for (k = 0; k < count; ++k)
                for (p = 0; p < 3; ++p) centre[p] += mt->positions[(size_t)c[k] * 3 + p];
            for (p = 0; p < 3; ++p) fc[p] = (float)(centre[p] / count);
            for (v = 0; v < mt->vertex_count; ++v) {
                double d = ravac__distance3(mt->positions + (size_t)v * 3, fc);
                if (d < nearest_d && mt->component[v] == mt->component[c[0]]) nearest_d = d, best = v;
            }
        } else {
            double least = INFINITY;
            for (k = 0; k < count; ++k) {
                double sum = 0.0;
                for (p = 0; p < count; ++p)
                    sum += ravac__distance3(mt->positions + (size_t)c[k] * 3, mt->positions + (size_t)c[p] * 3);
                if (sum < least) least = sum, best = c[k];
            }
        }
        for (k = 0; k < count; ++k)
            if (ravac__distance3(mt->positions + (size_t)c[k] * 3, mt->positions + (size_t)best * 3) <= radius) ++agree;
        blend[i] = best;
        confidence[i] = (float)agree / (float)count;
    }
    ravac__free(pool, cand);
    ravac__free(pool, offsets);
    return RAVAC_OK;
}

/* Bounded fields from landmarks, stored by vertex: the landmarks within radius of vertex
   v are entry[offsets[v] .. offsets[v + 1]) (id ascending, at dist). The runs
   themselves can be kept too (landmark k reached run[k][0 .. length[k])), so that a rebuild
   for moved landmarks reruns only the landmarks that moved. The runs live in chunks, which a
   rebuild takes over. A kept run has a place of an eighth more entries than it needs, and a
   moved landmark's new run is written over its old one when it fits (nearly always: a
   landmark moves by a vertex or two), so a run is not copied, and the lists' chunk is
   reused while it has room (a first build keeping its runs leaves room for its unmatched
   landmarks at the mean run length: a later pass matches most of them). (Runs grown in one
   array were copied at every growth, and a rebuild copied every run it kept: memcpy and the
   page faults of the new arrays took 5.5% of tosca-hires horse0 -> horse5; new places for
   every moved run, and the copy that gathered them when the dead places outgrew the live
   runs, took 7 ms of 76 in the vertex map of SCAPE mesh000 -> mesh001.) */

typedef struct ravac__local_fields {
    uint32_t *offsets;
    ravac__reach *entry;       /* the lists: a landmark (id) and its distance */
    ravac__run_chunk *lists;   /* the one chunk that holds them */
    size_t room;               /* the entries it has room for */
    uint32_t *landmark, count; /* the landmarks of the kept runs (count 0: none kept) */
    ravac__reach **run;
    uint32_t *length, *place;  /* run k's entries, and the entries its place has room for */
    ravac__run_chunk *chunks;  /* the runs' storage, the newest first */
    size_t live, stale;        /* the chunks' entries that a run holds, and dead places' */
} ravac__local_fields;

/* The length of the longest of f's lists over vertices 0..n, at least 1. */
static uint32_t ravac__longest_list(const ravac__local_fields *f, uint32_t n)
{
    uint32_t v, longest = 1;
    for (v = 0; v < n; ++v)
        if (f->offsets[v + 1] - f->offsets[v] > longest) longest = f->offsets[v + 1] - f->offsets[v];
    return longest;
}

static void ravac__local_fields_free_runs(ravac__pool *pool, ravac__local_fields *f)
{
    ravac__run_chunks_free(&f->chunks, pool);
    ravac__free(pool, f->place);
    ravac__free(pool, f->length);
    ravac__free(pool, f->run);
    ravac__free(pool, f->landmark);
    f->place = f->length = NULL, f->run = NULL, f->landmark = NULL;
    f->count = 0, f->live = f->stale = 0;
}

static void ravac__local_fields_free(ravac__pool *pool, ravac__local_fields *f)
{
    ravac__local_fields_free_runs(pool, f);
    ravac__run_chunks_free(&f->lists, pool);
    ravac__free(pool, f->offsets);
    memset(f, 0, sizeof *f);
}

/* The fields of landmarks[0..count) within radius into out, their runs kept when
   keep_runs. With prev (kept runs of as many landmarks with the same radius, or NULL), out
   takes over prev's runs and arrays (prev is left empty), and a landmark that prev has at
   the same place keeps its run instead of a new Dijkstra: the same result. With spare (or
   NULL), new runs and lists go to its chunks first, and the runs not kept leave theirs
   there, as do lists outgrown: the target's fields then take the memory of the source's,
   already written (tosca-hires horse: 10 MB, 2.5K page faults). */
static ravac_status ravac__local_fields_build(const ravac_shape *shape, const uint32_t *landmarks,
                                              uint32_t count, float radius,
                                              ravac__local_fields *prev, int keep_runs,
                                              ravac__run_chunk **spare, ravac__local_fields *out,
                                              ravac__pool *pool)
{
    const ravac__mesh *m = &shape->mesh;
    uint32_t n = m->vertex_count, k, i;
    size_t fresh = 0, total, e, capacity = (size_t)n * 4, ran = 0;
    ravac__dijkstra w;
    float *dist = RAVAC__ALLOC(pool, float, n);
    int reuse = prev && prev->count == count && prev->run != NULL;
    memset(out, 0, sizeof *out);
    if (!dist) return RAVAC_ERROR_OUT_OF_MEMORY;
    if (reuse) {
        *out = *prev;
        memset(prev, 0, sizeof *prev);
    } else {
        out->run = RAVAC__ALLOC(pool, ravac__reach *, (size_t)count + 1);
        out->length = RAVAC__ALLOC(pool, uint32_t, (size_t)count + 1);
        out->place = RAVAC__ALLOC(pool, uint32_t, (size_t)count + 1);
        out->landmark = RAVAC__ALLOC(pool, uint32_t, (size_t)count + 1);
        out->offsets = RAVAC__ALLOC(pool, uint32_t, (size_t)n + 1);
        if (!out->run || !out->length || !out->place || !out->landmark || !out->offsets)
            return RAVAC_ERROR_OUT_OF_MEMORY;
        for (k = 0; k < count; ++k) out->run[k] = NULL, out->length[k] = out->place[k] = 0;
        out->count = count;
    }
    if (ravac__dijkstra_init(&w, n, pool) != RAVAC_OK) return RAVAC_ERROR_OUT_OF_MEMORY;
    ravac__fill(dist, n, INFINITY);
    for (k = 0; k < count; ++k) { /* the runs, in landmark order */
        ravac__reach *r;
        uint32_t need;
        if (reuse && landmarks[k] != RAVAC_NO_MATCH && out->landmark[k] == landmarks[k]) continue;
        out->live -= out->length[k];
        out->landmark[k] = landmarks[k];
        out->length[k] = 0; /* an unmatched landmark keeps its place for later */
        if (landmarks[k] == RAVAC_NO_MATCH) continue;
        ravac__dijkstra_run(&m->graph, &w, dist, &landmarks[k], 1, radius,
                            shape->edges_only || RAVAC__LOCAL_EDGES, RAVAC_NO_MATCH);
        r = out->run[k];
        if (w.touched_count > out->place[k]) { /* a new place; the old one dies */
            need = keep_runs ? w.touched_count + w.touched_count / 8 + 4 : w.touched_count;
            if (reuse) capacity = need + n;
            else if (ran) /* this run and the rest at the rate so far */
                capacity = fresh / ran * (count - k) + fresh / ran * (count - k) / 16 + n;
            r = ravac__run_room(&out->chunks, spare, need, capacity, pool);
            if (!r) return RAVAC_ERROR_OUT_OF_MEMORY;
            out->chunks->used += need;
            out->stale += out->place[k];
            out->run[k] = r, out->place[k] = need;
            fresh += need, ++ran;
        }
        ravac__copy_run(r, &w, dist);
        out->length[k] = w.touched_count;
        out->live += w.touched_count;
        ravac__dijkstra_clear(&w, dist);
    }
    if (out->stale > out->live) { /* more dead places than live runs: move the live together */
        ravac__run_chunk *old = out->chunks;
        ravac__reach *r;
        size_t room = 0;
        for (k = 0; k < count; ++k) room += out->length[k] ? out->place[k] : 0;
        out->chunks = NULL;
        r = ravac__run_room(&out->chunks, NULL, room, room, pool);
        if (!r) return RAVAC_ERROR_OUT_OF_MEMORY;
        for (k = 0; k < count; ++k) {
            if (!out->length[k]) { /* an unmatched landmark's place goes */
                out->run[k] = NULL, out->place[k] = 0;
                continue;
            }
            memcpy(r, out->run[k], out->length[k] * sizeof *r);
            out->run[k] = r;
            r += out->place[k];
        }
        out->chunks->used = room, out->stale = 0;
        ravac__run_chunks_free(&old, pool);
    }
    memset(out->offsets, 0, ((size_t)n + 1) * sizeof *out->offsets);
    for (k = 0; k < count; ++k)
        for (e = 0; e < out->length[k]; ++e) ++out->offsets[out->run[k][e].id + 1];
    for (i = 0; i < n; ++i) out->offsets[i + 1] += out->offsets[i];
    total = out->offsets[n];
    if (out->room < total + 1) { /* a rebuild reuses them: room for a little more, and for
                                    the unmatched landmarks' runs at the mean length */
        size_t room = total + 1, matched = 0;
        if (keep_runs) {
            for (k = 0; k < count; ++k) matched += landmarks[k] != RAVAC_NO_MATCH;
            room += total / 32 + (matched ? total / matched * (count - matched) : 0);
        }
        ravac__run_chunks_give(&out->lists, spare, pool);
        out->entry = ravac__run_room(&out->lists, spare, room, room, pool);
        if (!out->entry) return RAVAC_ERROR_OUT_OF_MEMORY;
        out->lists->used = room;
        out->room = room;
    }
    memcpy(w.touched, out->offsets, (size_t)n * sizeof *w.touched); /* fill cursors */
    for (k = 0; k < count; ++k) { /* stable by vertex: landmark order in each list */
        const ravac__reach *r = out->run[k];
        for (e = 0; e < out->length[k]; ++e) {
            ravac__reach *slot = out->entry + w.touched[r[e].id]++;
            slot->id = k;
            slot->dist = r[e].dist;
        }
    }
    if (!keep_runs) { /* the chunks, emptied, for a later build */
        ravac__run_chunks_give(&out->chunks, spare, pool);
        ravac__local_fields_free_runs(pool, out);
    }
    ravac__free(pool, w.touched);
    ravac__free(pool, w.slot);
    ravac__free(pool, w.heap);
    ravac__free(pool, dist);
    return RAVAC_OK;
}

/* Beyond the paper: distances to a few landmarks do not tell the two sides of a flat
   layout apart (a torso's front and back are nearly as far from the hands, the feet and
   the head), so the dense matching and the blend can send a patch of samples to the other
   side: a reflection of that patch, which the geodesic fit of the full map then keeps. A
   map that does not reflect keeps the orientation of small triangles about the outward
   normals: for a sample v and two of its neighbours a, b (the samples whose local fields
   reach it), det(a - v, b - v, n_S(v)) and det(a' - v', b' - v', n_T(v')) of their images
   have the same sign. A sample whose neighbour pairs, weighted by the source determinant,
   mostly disagree is dropped from the dense map (blend[i] = RAVAC_NO_MATCH); the full map
   then reaches its vertices from their neighbours. The reversed samples can be most of
   them (SCAPE mesh010 -> mesh012: 121 of 198, with every extremity pair right), but not
   80%: a map reversed almost everywhere is a mirror image as a whole, which dropping would
   only empty. Needs consistently wound triangles; the normals are turned outward per
   component (off with RAVAC_INTRINSIC_ONLY). Measured (ravac-bench --threads 1 --limit 8,
   the issue-5 suites; the 17 full -> crop pairs with --limit 20):
   - dense map: scape 0.0798 -> 0.0630, tosca-hires-horse 0.0180 -> 0.0156, the four
     functional-maps pairs 0.0281 -> 0.0172, the 17 full -> crop pairs 0.0545 -> 0.0425;
   - full map: scape 0.0761 -> 0.0634 (mesh000 -> mesh001 0.0364 -> 0.0206, mesh010 ->
     mesh012 0.049 -> 0.023), tosca-hires-horse 0.0076 -> 0.0070, the functional-maps pairs
     0.0230 -> 0.0159, the full -> crop pairs 0.0459 -> 0.0379 (false matches 0.290 ->
     0.284). Two of the 31 pairs got worse, both with a wrong extremity map: SCAPE mesh001
     -> mesh012 0.321 -> 0.325, mesh040 -> crop-of-mesh012-left-foot 0.181 -> 0.188. With
     a majority rule instead (drop only when fewer than half
     are reversed): scape full map 0.0697. */
#ifndef RAVAC__ORIENTATION_FILTER
#define RAVAC__ORIENTATION_FILTER 1
#endif

/* det(u, v, n) = n . (u x v) for offsets u, v (formed from floats as ravac__triangle_cross
   forms them): the turn from u to v about n. */
static double ravac__turn_of(const double *u, const double *v, const float *n)
{
    double c[3];
    ravac__cross(u, v, c);
    return n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
}

/* The orientation filter (see above) on blend, the targets of the samples ss->list; ls: the
   samples' local fields on the source; the normals are D's. */
static ravac_status ravac__orientation_filter(const ravac__dense *D, const ravac__sample_set *ss,
                                              const ravac__local_fields *ls, uint32_t *blend,
                                              ravac__pool *pool)
{
    const ravac__mesh *ms = &D->S->shape->mesh, *mt = &D->T->shape->mesh;
    const float *ns = D->normal_s, *nt = D->normal_t;
    unsigned char *reversed = RAVAC__ALLOC(pool, unsigned char, ss->count + 1);
    uint32_t i, v, reversed_count = 0, judged = 0;
    /* per neighbour of a sample: its offsets from the sample on both shapes */
    double *offset = RAVAC__ALLOC(pool, double, 6 * (size_t)ravac__longest_list(ls, ms->vertex_count));
    if (!reversed || !offset) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < ss->count; ++i) {
        uint32_t a, b, k, used = 0, begin, end;
        const float *pv, *qv, *nv, *nw;
        double agree = 0.0, total = 0.0;
        v = ss->list[i];
        begin = ls->offsets[v], end = ls->offsets[v + 1];
        reversed[i] = 0;
        if (blend[i] == RAVAC_NO_MATCH) continue;
        pv = ms->positions + 3 * (size_t)v, qv = mt->positions + 3 * (size_t)blend[i];
        nv = ns + 3 * (size_t)v, nw = nt + 3 * (size_t)blend[i];
        for (a = begin; a < end; ++a) { /* the neighbours with an image, in list order */
            uint32_t ka = ls->entry[a].id;
            const float *pa, *qa;
            double *o = offset + 6 * (size_t)used;
            if (ka == i || blend[ka] == RAVAC_NO_MATCH) continue;
            pa = ms->positions + 3 * (size_t)ss->list[ka], qa = mt->positions + 3 * (size_t)blend[ka];
            for (k = 0; k < 3; ++k) {
                o[k] = (double)pa[k] - pv[k];
                o[3 + k] = (double)qa[k] - qv[k];
            }
            ++used;
        }
        for (a = 0; a < used; ++a)
            for (b = a + 1; b < used; ++b) {
                double os = ravac__turn_of(offset + 6 * (size_t)a, offset + 6 * (size_t)b, nv);
                double ot = ravac__turn_of(offset + 6 * (size_t)a + 3, offset + 6 * (size_t)b + 3, nw);
                total += fabs(os);
                agree += (os > 0.0) == (ot > 0.0) ? fabs(os) : -fabs(os);
            }
        if (total > 0.0) {
            ++judged;
            reversed[i] = agree < 0.0;
            reversed_count += reversed[i];
        }
    }
    if (5 * (size_t)reversed_count < 4 * (size_t)judged) /* not a mirror image as a whole */
        for (i = 0; i < ss->count; ++i)
            if (reversed[i]) blend[i] = RAVAC_NO_MATCH;
    ravac__free(pool, offset);
    ravac__free(pool, reversed);
    return RAVAC_OK;
}

/* The full map's objective for source vertex v (welded) at target vertex w. */
typedef struct ravac__fit {
    const ravac__dense *D;
    const ravac__local_fields *ls, *lt;
    double target_radius;    /* of the target's local fields */
    int local;               /* use the local (dense) terms */
    double r0;               /* source distances are weighted by 1 / (distance + r0) */
    double *weights;         /* room for the weights of the longest local list of ls */
    uint32_t *stamp;         /* per landmark: the call whose target list held it (see
                                ravac__fit_energy); stamp[landmark count] the last call */
    float *reach;            /* per landmark: its distance in that list */
    uint32_t landmarks;      /* the landmark count */
} ravac__fit;

/* The source side of v's terms, read once for every w a descent tries: the extremity
   pairs that reach v (their target extremity, g_S(v, s) and its weight), and the weights
   of v's local terms (F->weights). */
typedef struct ravac__fit_source {
    uint32_t v, count;
    uint32_t target[RAVAC__MAX_MATCH];
    double a[RAVAC__MAX_MATCH], weight[RAVAC__MAX_MATCH];
} ravac__fit_source;

/* Non-isometric stretch grows with distance, so each term is weighted by
   1 / (g_S(v, landmark) + r0): near landmarks count most. */
static void ravac__fit_source_init(const ravac__fit *F, uint32_t v, ravac__fit_source *src)
{
    const ravac__dense *D = F->D;
    uint32_t l, i;
    src->v = v;
    src->count = 0;
    for (l = 0; l < D->pair_count; ++l) {
        float a = D->S->field[D->pairs[l].source][v];
        if (a == INFINITY) continue;
        src->target[src->count] = D->pairs[l].target;
        src->a[src->count] = a;
        src->weight[src->count++] = 1.0 / (a + F->r0);
    }
    if (F->local)
        for (i = F->ls->offsets[v]; i < F->ls->offsets[v + 1]; ++i)
            F->weights[i - F->ls->offsets[v]] = 1.0 / (F->ls->entry[i].dist + F->r0);
}

static double ravac__fit_energy(const ravac__fit *F, const ravac__fit_source *src, uint32_t w)
{
    const ravac__dense *D = F->D;
    double e = 0.0, kappa = D->kappa, farthest_d = kappa * D->T->shape->diameter;
    uint32_t l, i, j, v = src->v, ib = F->ls->offsets[v], ie = F->ls->offsets[v + 1];
    uint32_t je = F->lt->offsets[w + 1];
    for (l = 0; l < src->count; ++l) {
        float b = D->T->field[src->target[l]][w];
        e += (b == INFINITY ? src->a[l] + farthest_d : fabs(src->a[l] - kappa * b)) * src->weight[l];
    }
    if (F->local) { /* w's landmarks marked with this call's stamp, then v's terms in order
                       (the same sums as a merge of the two ascending lists, for 5/6 of its
                       time: tosca-hires horse0 -> horse5, 3.5% -> 2.9% of the match) */
        uint32_t *stamp = F->stamp, call = ++stamp[F->landmarks];
        if (call == 0) { /* the stamps wrapped: none is current */
            memset(stamp, 0, F->landmarks * sizeof *stamp);
            call = stamp[F->landmarks] = 1;
        }
        for (j = F->lt->offsets[w]; j < je; ++j) {
            stamp[F->lt->entry[j].id] = call;
            F->reach[F->lt->entry[j].id] = F->lt->entry[j].dist;
        }
        for (i = ib; i < ie; ++i) {
            uint32_t k = F->ls->entry[i].id;
            double a = F->ls->entry[i].dist;
            if (stamp[k] == call) e += fabs(a - kappa * F->reach[k]) * F->weights[i - ib];
            else e += (kappa * F->target_radius - a) * F->weights[i - ib]; /* beyond the field: at least this */
        }
    }
    return e;
}

/* The energy at (v, w) per term: the mean relative disagreement of the distances. */
static double ravac__fit_residual(const ravac__fit *F, uint32_t v, uint32_t w)
{
    ravac__fit_source src;
    uint32_t terms;
    ravac__fit_source_init(F, v, &src);
    terms = src.count + (F->local ? F->ls->offsets[v + 1] - F->ls->offsets[v] : 0);
    return terms ? ravac__fit_energy(F, &src, w) / terms : INFINITY;
}

/* Descent from w over the target's mesh edges (the chords add 20% time and no accuracy).
   A step's neighbours include the vertex it left and some of that one's neighbours: the
   energies of the last RAVAC__DESCENT_MEMO vertices tried are kept and read again. */
#define RAVAC__DESCENT_MEMO 32u
static uint32_t ravac__fit_descend(const ravac__fit *F, uint32_t v, uint32_t w)
{
    ravac__graph view;
    const ravac__graph *g = ravac__edge_rows(&F->D->T->shape->mesh.graph, &view);
    ravac__fit_source src;
    uint32_t memo_vertex[RAVAC__DESCENT_MEMO], memo_count = 0, step;
    double memo_energy[RAVAC__DESCENT_MEMO], e;
    ravac__fit_source_init(F, v, &src);
    e = ravac__fit_energy(F, &src, w);
    memo_vertex[0] = w, memo_energy[0] = e, memo_count = 1;
    for (step = 0; step < RAVAC__DESCENT_STEPS; ++step) {
        uint32_t j, k, best = w;
        uint32_t filled = memo_count < RAVAC__DESCENT_MEMO ? memo_count : RAVAC__DESCENT_MEMO;
        for (j = g->offsets[w]; j < g->edge_end[w]; ++j) {
            uint32_t u = g->targets[j];
            double x;
            for (k = 0; k < filled && memo_vertex[k] != u; ++k) {}
            if (k < filled) x = memo_energy[k];
            else {
                x = ravac__fit_energy(F, &src, u);
                memo_vertex[memo_count % RAVAC__DESCENT_MEMO] = u;
                memo_energy[memo_count++ % RAVAC__DESCENT_MEMO] = x;
            }
            if (x < e) e = x, best = u;
        }
        if (best == w) break;
        w = best;
    }
    return w;
}

/* Breadth first over the covered source vertices (welded) from queue[0 .. seeds), each
   with its start in from[] (the others' from[] RAVAC_NO_MATCH): a vertex popped that
   descends gets image[v], its descent from from[v], and passes its image on (one that does
   not, its own start) as the start of its neighbours not reached yet. With samples_only
   (the first pass), the seeds and the other samples (sample_index[v] set) descend; else
   (the last), every vertex but the seeds, whose images are final. Progress from
   progress_from over progress_span. */
static ravac_status ravac__fit_spread(const ravac__fit *F, const unsigned char *covered,
                                      const uint32_t *sample_index, int samples_only,
                                      uint32_t seeds, uint32_t *queue, uint32_t *from,
                                      uint32_t *image, const ravac_hooks *hooks,
                                      float progress_from, float progress_span)
{
    const ravac__graph *g = &F->D->S->shape->mesh.graph;
    uint32_t n = g->vertex_count, head = 0, tail = seeds, next_report = n / 4;
    while (head < tail) {
        uint32_t v = queue[head], j, start;
        int seed = head++ < seeds;
        if (samples_only ? seed || sample_index[v] != RAVAC_NO_MATCH : !seed)
            image[v] = ravac__fit_descend(F, v, from[v]);
        start = image[v] != RAVAC_NO_MATCH ? image[v] : from[v];
        for (j = g->offsets[v]; j < g->edge_end[v]; ++j) {
            uint32_t u = g->targets[j];
            if (!covered[u] || from[u] != RAVAC_NO_MATCH) continue;
            from[u] = start;
            queue[tail++] = u;
        }
        if (head >= next_report) {
            next_report += n / 4 + 1;
            if (ravac__progress(hooks, progress_from + progress_span * (float)head / (float)n,
                                "vertex map"))
                return RAVAC_ERROR_CANCELLED;
        }
    }
    return RAVAC_OK;
}

/* Whether the local fields that reach source vertex v include a landmark with flag set. */
static int ravac__reached_by(const ravac__local_fields *ls, uint32_t v, const unsigned char *flag)
{
    uint32_t k;
    for (k = ls->offsets[v]; k < ls->offsets[v + 1]; ++k)
        if (flag[ls->entry[k].id]) return 1;
    return 0;
}

#ifndef RAVAC__RIM_BAND
#define RAVAC__RIM_BAND 3.0  /* sampling radii: an image this near the target's boundary is at the rim */
#endif
#ifndef RAVAC__RIM_SLACK
#define RAVAC__RIM_SLACK 1.0 /* sampling radii: the distances may disagree this much */
#endif
/* Near the rim: an image nearer the target's boundary than its own uncertainty, from a
   source vertex farther than kappa times that from its own boundary, gets no match. The
   uncertainty of v's image w is RAVAC__RIM_NEAR times the fit residual at (v, w) (the mean
   relative disagreement of the distances to the landmarks) times the landmarks' reach
   (RAVAC__LOCAL_RADIUS sampling radii), at most the rim band: an exact map (a shape to its
   own copy with holes) has residuals near 0 and keeps every vertex beside a hole, an
   approximate one cannot tell a vertex whose counterpart lies just inside the rim from one
   whose counterpart lies in a hole or was cut away, and small holes (tens of vertices,
   narrower than the band) are all "beside a cut" for the anchors' test. Measured (17 full
   -> crop pairs: vertex map coverage / false matches; ravac-bench --threads 1):
   - off: 0.910 / 0.236 (tosca-hires cat0, cat1 -> holes-of-cat2: 0.854 / 0.95, 0.853 /
     0.65; centaur1 -> its copy with holes 0.925 / 0);
   - 1: 0.906 / 0.218; 2: 0.899 / 0.195 (cat0, cat1 0.819 / 0.80, 0.827 / 0.37; centaur1
     unchanged); 4: 0.883 / 0.161 (cat0, cat1 coverage 0.76);
   - a fixed band of one sampling radius instead: 0.867 / 0.164, but centaur1 -> its copy
     with holes 0.925 -> 0.725 (every vertex beside a hole lost, with an exact map).
   See the README ("Near the rim") for the other suites. */
#ifndef RAVAC__RIM_NEAR
#define RAVAC__RIM_NEAR 2.0
#endif
#ifndef RAVAC__RIM_TEST
#define RAVAC__RIM_TEST 1
#endif

/* Beyond the rim: a part of the source with no counterpart (a crop's removed head, the inside
   of a hole) has its images pressed against the target's boundary, near it but seldom on it.
   The images within band (target units) of the boundary are "at the rim"; the other matched
   vertices are the anchors. A source vertex v at the rim keeps its match when its distance to
   the anchors, g_S(v, anchors), is at most kappa g_T(image(v), their images) + slack: so it is
   beside a cut, or between holes. Beyond a cut, g_S grows with the depth of v in the removed
   part while its image stays at the rim. Such vertices get no match. Then, with an
   uncertainty (per source vertex, target units, at most band; NULL: none), an image within
   uncertainty[v] of the boundary, from a source vertex v farther than kappa uncertainty[v]
   from its own boundary, gets no match either (RAVAC__RIM_NEAR). Measured (the first test; false
   matches, ravac-bench --threads 1 --limit 4 --crop 1 / --crop 2, 24 generated crops each;
   see the README, "Beyond the rim"): 0.286 -> 0.266 and 0.357 -> 0.334, coverage within
   0.003; the corpus's 17 full -> crop pairs 0.280 -> 0.279. */
static ravac_status ravac__beyond_rim(const ravac__mesh *ms, const ravac__mesh *mt, double kappa,
                                      double band, double slack, const float *uncertainty,
                                      uint32_t *image, ravac__pool *pool)
{
    uint32_t i, count = 0, n = ms->vertex_count, m = mt->vertex_count;
    size_t big = n > m ? n : m;
    float *rim = RAVAC__ALLOC(pool, float, m), *gs = RAVAC__ALLOC(pool, float, n);
    float *gt = RAVAC__ALLOC(pool, float, m);
    uint32_t *list = RAVAC__ALLOC(pool, uint32_t, big);
    ravac__dijkstra w;
    ravac_status status = ravac__dijkstra_init(&w, (uint32_t)big, pool);
    if (!rim || !gs || !gt || !list || status != RAVAC_OK) return RAVAC_ERROR_OUT_OF_MEMORY;
    if (ravac__boundary_field(mt, &w, list, rim, (float)band)) {
        for (i = 0, count = 0; i < n; ++i) /* the anchors */
            if (image[i] != RAVAC_NO_MATCH && rim[image[i]] == INFINITY) list[count++] = i;
        if (count) {
            ravac__geodesic_field(&ms->graph, &w, gs, list, count, 1);
            for (i = 0; i < count; ++i) list[i] = image[list[i]];
            ravac__geodesic_field(&mt->graph, &w, gt, list, count, 1);
            for (i = 0; i < n; ++i)
                if (image[i] != RAVAC_NO_MATCH && rim[image[i]] != INFINITY &&
                    gs[i] > kappa * gt[image[i]] + slack)
                    image[i] = RAVAC_NO_MATCH;
        }
        if (uncertainty) { /* an image nearer the target's boundary than its uncertainty,
                              from a source vertex not as near its own (RAVAC__RIM_NEAR) */
            ravac__boundary_field(ms, &w, list, gs, (float)(kappa * band));
            for (i = 0; i < n; ++i)
                if (image[i] != RAVAC_NO_MATCH && rim[image[i]] <= uncertainty[i] &&
                    !(gs[i] <= kappa * uncertainty[i]))
                    image[i] = RAVAC_NO_MATCH;
        }
    }
    ravac__free(pool, w.touched);
    ravac__free(pool, w.slot);
    ravac__free(pool, w.heap);
    ravac__free(pool, list);
    ravac__free(pool, gt);
    ravac__free(pool, gs);
    ravac__free(pool, rim);
    return RAVAC_OK;
}

/* The full map over the covered source vertices (welded); image[v] = target welded vertex
   or RAVAC_NO_MATCH. First the dense samples descend (ravac__fit_descend), from their
   blended targets (the samples the orientation filter dropped: from the image of the
   nearest sample, breadth first). Then passes over the samples alone (their images are the
   next pass's landmarks, and nothing else feeds back), each with the dense landmarks moved
   to the previous pass's images of the samples, until at most 1 / RAVAC__FIT_SETTLED of
   them moves (those few images do not become landmarks) or RAVAC__FIT_ROUNDS passes have
   run. A pass reruns only the fields of the landmarks that moved, and descends again only
   from the samples whose fields contain one of them: the energy of the others is the one
   their image already minimises. Then the other vertices, breadth first from the samples,
   each descending from the image of the neighbour that reached it, with the final
   landmarks (they descended in the first pass too, and again where a landmark of theirs
   had moved: on SCAPE mesh000 -> mesh001, 13 and 10.5 ms of a 55 ms vertex map). Then a
   vertex keeps no match when it lies beyond the rim of a cut (ravac__beyond_rim), when its
   distances disagree (residual above RAVAC__FIT_TOLERANCE), or when it lands on the
   target's boundary (a hole or a cut: the descent slides a part with no counterpart to the
   nearest edge of what is there) while it is not on the source's own boundary; and what
   these cut off from every landmark extremity keeps no match either. */
static ravac_status ravac__full_map(const ravac__dense *D, const ravac__sample_set *ss,
                                    const ravac__local_fields *ls, const uint32_t *blend,
                                    const unsigned char *covered, double radius, uint32_t *image,
                                    ravac__run_chunk **spare, const ravac_hooks *hooks,
                                    ravac__pool *pool)
{
    const ravac__mesh *ms = &D->S->shape->mesh, *mt = &D->T->shape->mesh;
    uint32_t n = ms->vertex_count, i, head = 0, tail = 0, round, moved;
    uint32_t *queue = RAVAC__ALLOC(pool, uint32_t, n), *from = RAVAC__ALLOC(pool, uint32_t, n);
    uint32_t *targets = RAVAC__ALLOC(pool, uint32_t, ss->count + 1);
    unsigned char *move = RAVAC__ALLOC(pool, unsigned char, (size_t)ss->count + 1);
    ravac__local_fields lt, previous;
    ravac__fit F;
    double *residual;
    ravac_status status;
    if (!queue || !from || !targets || !move) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(&previous, 0, sizeof previous);
    for (i = 0; i < ss->count; ++i) targets[i] = blend[i];
    F.D = D;
    F.ls = ls;
    F.lt = &lt;
    F.target_radius = RAVAC__LOCAL_RADIUS * radius / D->kappa;
    F.local = 1;
    F.r0 = radius / RAVAC__DENSE_MAP_RADIUS; /* the voting's sampling radius */
    F.weights = RAVAC__ALLOC(pool, double, ravac__longest_list(ls, n));
    F.landmarks = ss->count;
    F.stamp = RAVAC__ALLOC(pool, uint32_t, (size_t)ss->count + 1);
    F.reach = RAVAC__ALLOC(pool, float, (size_t)ss->count + 1);
    if (!F.weights || !F.stamp || !F.reach) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(F.stamp, 0, ((size_t)ss->count + 1) * sizeof *F.stamp);
    for (round = 0;; ++round) {
        int last = round + 1 == RAVAC__FIT_ROUNDS;
        status = ravac__local_fields_build(D->T->shape, targets, ss->count, (float)F.target_radius,
                                           round ? &previous : NULL, !last, spare, &lt, pool);
        if (status != RAVAC_OK) return status;
        if (round > 0) {
            ravac__local_fields_free(pool, &previous);
            for (i = 0; i < ss->count; ++i) { /* the samples only: they are the landmarks */
                uint32_t v = ss->list[i];
                if (image[v] != RAVAC_NO_MATCH && ravac__reached_by(ls, v, move))
                    image[v] = ravac__fit_descend(&F, v, image[v]);
            }
        } else { /* the samples, from their blended targets or (the samples the
                    orientation filter dropped) from the image of the nearest sample */
            for (i = 0; i < n; ++i) image[i] = RAVAC_NO_MATCH, from[i] = RAVAC_NO_MATCH;
            for (i = 0, tail = 0; i < ss->count; ++i) {
                uint32_t v = ss->list[i];
                if (blend[i] == RAVAC_NO_MATCH) continue;
                from[v] = blend[i];   /* the start of v's descent */
                queue[tail++] = v;
            }
            status = ravac__fit_spread(&F, covered, ss->index, 1, tail, queue, from, image,
                                       hooks, 0.0f, 0.05f);
            if (status != RAVAC_OK) return status;
        }
        /* the next pass's dense landmarks: the images of the samples under this map */
        for (i = 0, moved = 0; i < ss->count; ++i) {
            uint32_t w = image[ss->list[i]];
            move[i] = w != RAVAC_NO_MATCH && w != targets[i];
            moved += move[i];
        }
        if (last || !moved || (RAVAC__FIT_SETTLED && moved * RAVAC__FIT_SETTLED <= ss->count)) break;
        previous = lt; /* the next pass reruns only the moved, and takes over the rest */
        for (i = 0; i < ss->count; ++i)
            if (move[i]) targets[i] = image[ss->list[i]];
        if (ravac__progress(hooks, 0.05f + 0.45f * (float)(round + 1) / RAVAC__FIT_ROUNDS, "vertex map"))
            return RAVAC_ERROR_CANCELLED;
    }
    /* the other vertices, with the final landmarks, each from its neighbour's image */
    for (i = 0; i < n; ++i) from[i] = RAVAC_NO_MATCH;
    for (i = 0, tail = 0; i < ss->count; ++i) {
        uint32_t v = ss->list[i];
        if (image[v] == RAVAC_NO_MATCH) continue;
        from[v] = image[v];
        queue[tail++] = v;
    }
    status = ravac__fit_spread(&F, covered, ss->index, 0, tail, queue, from, image, hooks,
                               0.5f, 0.45f);
    if (status != RAVAC_OK) return status;
    residual = RAVAC__ALLOC(pool, double, n); /* of each match, read by the tests below */
    if (!residual) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < n; ++i)
        residual[i] = image[i] == RAVAC_NO_MATCH ? 0.0 : ravac__fit_residual(&F, i, image[i]);
    if (RAVAC__RIM_TEST) {
        float *uncertainty = NULL;
        if (RAVAC__RIM_NEAR > 0.0) { /* each image's uncertainty, from its residual (see
                                        RAVAC__RIM_NEAR) */
            double band = RAVAC__RIM_BAND * radius / D->kappa;
            uncertainty = RAVAC__ALLOC(pool, float, n);
            if (!uncertainty) return RAVAC_ERROR_OUT_OF_MEMORY;
            for (i = 0; i < n; ++i) {
                double u = RAVAC__RIM_NEAR * residual[i] * RAVAC__LOCAL_RADIUS * radius / D->kappa;
                uncertainty[i] = (float)(u < band ? u : band);
            }
        }
        status = ravac__beyond_rim(ms, mt, D->kappa, RAVAC__RIM_BAND * radius / D->kappa,
                                   RAVAC__RIM_SLACK * radius, uncertainty, image, pool);
        ravac__free(pool, uncertainty);
        if (status != RAVAC_OK) return status;
    }
    for (i = 0; i < n; ++i) /* no counterpart: see above */
        if (image[i] != RAVAC_NO_MATCH &&
            ((mt->boundary[image[i]] && !ms->boundary[i]) || residual[i] > RAVAC__FIT_TOLERANCE))
            image[i] = RAVAC_NO_MATCH;
    ravac__free(pool, residual);
    for (i = 0; i < n; ++i) from[i] = RAVAC_NO_MATCH; /* keep what is connected to a landmark */
    head = tail = 0;
    for (i = 0; i < D->pair_count; ++i) {
        uint32_t v = D->S->vertex[D->pairs[i].source];
        if (image[v] == RAVAC_NO_MATCH || from[v] == 0) continue;
        from[v] = 0;
        queue[tail++] = v;
    }
    while (head < tail) {
        uint32_t v = queue[head++], j;
        for (j = ms->graph.offsets[v]; j < ms->graph.edge_end[v]; ++j) {
            uint32_t u = ms->graph.targets[j];
            if (image[u] == RAVAC_NO_MATCH || from[u] == 0) continue;
            from[u] = 0;
            queue[tail++] = u;
        }
    }
    for (i = 0; i < n; ++i)
        if (from[i] != 0) image[i] = RAVAC_NO_MATCH;
    ravac__local_fields_free(pool, &lt);
    ravac__free(pool, F.reach);
    ravac__free(pool, F.stamp);
    ravac__free(pool, F.weights);
    ravac__free(pool, move);
    ravac__free(pool, targets);
    ravac__free(pool, from);
    ravac__free(pool, queue);
    return RAVAC_OK;
}

/* Beyond the paper: the dense map needs landmarks spread over the common part, and the
   combining may keep pairs from one region only (the fingertips of two hands, say). Each
   unmatched source extremity i and unmatched target extremity j whose geodesics to the
   matched pairs agree, e(i, j) = mean |g_S(i, s) - kappa g_T(j, t)| / mean g_S(i, s) below
   RAVAC__EXTEND_TOLERANCE, join the landmarks, the best first. A pair without a rival joins
   up to RAVAC__EXTEND_UNIQUE_TOLERANCE: its e is below RAVAC__EXTEND_RATIO times that of
   every other pairing of i or of j still open. Returns the new count. */
static uint32_t ravac__extend_matches(const ravac__side *S, const ravac__side *T, double kappa,
                                      ravac__match_pair *m, uint32_t count)
{
    unsigned char used_s[RAVAC__MAX_MATCH], used_t[RAVAC__MAX_MATCH];
    double e[RAVAC__MAX_MATCH][RAVAC__MAX_MATCH];
    uint32_t i, j, l, base = count;
    if (count < 3) return count;
    memset(used_s, 0, sizeof used_s);
    memset(used_t, 0, sizeof used_t);
    for (l = 0; l < count; ++l) used_s[m[l].source] = used_t[m[l].target] = 1;
    for (i = 0; i < S->n; ++i)
        for (j = 0; j < T->n; ++j) {
            double err = 0.0, size = 0.0;
            e[i][j] = INFINITY;
            if (used_s[i] || used_t[j] || S->is_max[i] != T->is_max[j]) continue;
            for (l = 0; l < base; ++l) { /* against the combined pairs only */
                double a = ravac__g(S, i, m[l].source), b = ravac__g(T, j, m[l].target);
                if (a == INFINITY || b == INFINITY) break;
                err += fabs(a - kappa * b);
                size += a;
            }
            if (l == base && size > 0.0) e[i][j] = err / size;
        }
    while (count < S->n && count < T->n) {
        double best = INFINITY, other = INFINITY;
        uint32_t bi = RAVAC_NO_MATCH, bj = RAVAC_NO_MATCH;
        for (i = 0; i < S->n; ++i)
            for (j = 0; j < T->n; ++j)
                if (!used_s[i] && !used_t[j] && e[i][j] < best) best = e[i][j], bi = i, bj = j;
        if (bi == RAVAC_NO_MATCH) break;
        for (l = 0; l < T->n; ++l)
            if (l != bj && !used_t[l] && e[bi][l] < other) other = e[bi][l];
        for (l = 0; l < S->n; ++l)
            if (l != bi && !used_s[l] && e[l][bj] < other) other = e[l][bj];
        if (!(best < RAVAC__EXTEND_TOLERANCE ||
              (best < RAVAC__EXTEND_UNIQUE_TOLERANCE && best < RAVAC__EXTEND_RATIO * other)))
            break;
        m[count].source = bi;
        m[count].target = bj;
        m[count].confidence = 0.0;
        used_s[bi] = used_t[bj] = 1;
        ++count;
    }
    return count;
}

/* Orders the landmarks farthest first: the first stays, then each next one is the farthest
   (source geodesic) from those before it, so that the triplets of the first
   RAVAC__DENSE_PAIRS span the matched part instead of a cluster of fingertips. */
static void ravac__spread_order(const ravac__side *S, ravac__match_pair *m, uint32_t count)
{
    double nearest_d[RAVAC__MAX_MATCH];
    uint32_t a, b;
    for (b = 1; b < count; ++b) nearest_d[b] = ravac__g(S, m[0].source, m[b].source);
    for (a = 1; a < count; ++a) {
        uint32_t farthest_d = a;
        ravac__match_pair x;
        double keep;
        for (b = a + 1; b < count; ++b)
            if (nearest_d[b] > nearest_d[farthest_d]) farthest_d = b;
        x = m[a], m[a] = m[farthest_d], m[farthest_d] = x;
        keep = nearest_d[a], nearest_d[a] = nearest_d[farthest_d], nearest_d[farthest_d] = keep;
        for (b = a + 1; b < count; ++b)
            if (ravac__g(S, m[a].source, m[b].source) < nearest_d[b]) nearest_d[b] = ravac__g(S, m[a].source, m[b].source);
    }
}

/* D's outward vertex normals, for the handedness of the dense matching and the orientation
   filter: the sides' when they were computed (RAVAC_HANDEDNESS, or the flip resolution),
   else computed here. */
static ravac_status ravac__dense_normals(ravac__dense *D, ravac__pool *pool)
{
    D->normal_s = D->S->normal ? D->S->normal : ravac__outward_normals(&D->S->shape->mesh, pool);
    D->normal_t = D->T->normal ? D->T->normal : ravac__outward_normals(&D->T->shape->mesh, pool);
    return D->normal_s && D->normal_t ? RAVAC_OK : RAVAC_ERROR_OUT_OF_MEMORY;
}

/* Section 7 and the full map for the final matches, into c. */
static ravac_status ravac__dense_run(const ravac__side *S, const ravac__side *T,
                                     const ravac__match_pair *matches, uint32_t count,
                                     const ravac__match_config *cfg, const ravac_hooks *hooks,
                                     ravac__run_chunk *spare, ravac_correspondence *c,
                                     ravac__pool *scratch)
{
    const ravac__mesh *ms = &S->shape->mesh, *mt = &T->shape->mesh;
    ravac__dense D;
    ravac__sample_set ss, ts;
    ravac__local_fields ls;
    /* The dense stage's cover disks leave their chunks here for the source fields' runs,
       whose chunks then hold the target's; the assignment buffers and the regions' work
       arrays are freed before the fields, whose lists take chunks from here as well.
       Measured (page faults of the dense and vertex maps, ravac-bench --limit 1): SCAPE
       mesh000 -> mesh001 2815 -> 2234, tosca-hires horse0 -> horse5 10971 -> 8223, the same
       bits; a fault costs about 9 us on the machine measured. spare starts with the voting's
       disks' chunks. */
    unsigned char *covered;
    uint32_t *blend, *image = NULL, i, a;
    float *confidence;
    double radius = 0.0;
    size_t t, slots;
    ravac_status status;
    int full = !(cfg->flags & RAVAC_NO_FULL_MAP);
    int orient = !(cfg->flags & RAVAC_INTRINSIC_ONLY) &&
                 (RAVAC__ORIENTATION_FILTER || RAVAC__DENSE_HANDEDNESS_WEIGHT > 0.0);
    ravac__match_pair landmarks[RAVAC__MAX_MATCH];
    if (ravac__progress(hooks, 0.0f, "dense")) return RAVAC_ERROR_CANCELLED;
    memset(&D, 0, sizeof D);
    D.S = S;
    D.T = T;
    D.pairs = matches;
    D.pair_count = count;
    D.kappa = ravac__pair_scale(S, T, matches, count);
    memcpy(landmarks, matches, count * sizeof *matches);
    count = ravac__extend_matches(S, T, D.kappa, landmarks, count);
    D.pairs = matches = landmarks;
    D.pair_count = count;
    ravac__spread_order(S, landmarks, count);
    status = ravac__sample_set_init(&ss, ms->vertex_count, scratch);
    if (status == RAVAC_OK) status = ravac__sample_set_init(&ts, mt->vertex_count, scratch);
    covered = RAVAC__ALLOC(scratch, unsigned char, ms->vertex_count);
    if (status != RAVAC_OK || !covered) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(covered, 0, ms->vertex_count);
    if (count >= 3) {
        status = ravac__dense_regions(&D, &ss, &ts, covered,
                                      cfg->dense_radius_factor * RAVAC__DENSE_MAP_RADIUS, &radius,
                                      &spare, hooks, scratch);
        if (status != RAVAC_OK) return status;
        D.tasks = D.triplet_count < RAVAC__MU_TASKS ? D.triplet_count : RAVAC__MU_TASKS;
        D.threaded = hooks->parallel_for != NULL;
        slots = D.threaded ? D.tasks : 1;
        D.costs = RAVAC__ALLOC(scratch, float *, slots);
        D.sap = RAVAC__ALLOC(scratch, ravac__sap, slots);
        if (!D.costs || !D.sap) return RAVAC_ERROR_OUT_OF_MEMORY;
        if (orient && ravac__dense_normals(&D, scratch) != RAVAC_OK) return RAVAC_ERROR_OUT_OF_MEMORY;
        if (D.normal_s && RAVAC__DENSE_HANDEDNESS_WEIGHT > 0.0) {
            D.handedness = RAVAC__ALLOC(scratch, double *, slots);
            if (!D.handedness) return RAVAC_ERROR_OUT_OF_MEMORY;
        }
        for (t = 0; t < slots; ++t) {
            D.costs[t] = RAVAC__ALLOC(scratch, float, (size_t)RAVAC__MAX_DENSE * RAVAC__MAX_DENSE);
            if (D.handedness) D.handedness[t] = RAVAC__ALLOC(scratch, double, 2 * (size_t)RAVAC__MAX_DENSE);
            if (!D.costs[t] || (D.handedness && !D.handedness[t]) ||
                ravac__sap_init(&D.sap[t], RAVAC__MAX_DENSE, RAVAC__MAX_DENSE, scratch) != RAVAC_OK)
                return RAVAC_ERROR_OUT_OF_MEMORY;
        }
        ravac__parallel_for(hooks, D.tasks, ravac__dense_match_task, &D);
        for (t = 0; t < slots; ++t) { /* freed before the fields: their memory serves them */
            ravac__free(scratch, D.costs[t]);
            if (D.handedness) ravac__free(scratch, D.handedness[t]);
            ravac__sap_free(&D.sap[t], scratch);
        }
    } else { /* too few pairs for a region: the extremity pairs are the dense map */
        for (a = 0; a < count; ++a) {
            ravac__sample_set_add(&ss, S->vertex[matches[a].source]);
            ravac__sample_set_add(&ts, T->vertex[matches[a].target]);
        }
    }
    blend = RAVAC__ALLOC(scratch, uint32_t, ss.count + 1);
    confidence = RAVAC__ALLOC(scratch, float, ss.count + 1);
    if (!blend || !confidence) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(&ls, 0, sizeof ls);
    if (count >= 3) {
        int filter = RAVAC__ORIENTATION_FILTER && D.normal_s != NULL;
        status = ravac__dense_blend(&D, &ss, (cfg->flags & RAVAC_DENSE_MEAN) != 0,
                                    radius / D.kappa, blend, confidence, scratch);
        /* the samples' local fields: their neighbours here, the full map's terms later */
        if (status == RAVAC_OK && (full || filter))
            status = ravac__local_fields_build(S->shape, ss.list, ss.count,
                                               (float)(RAVAC__LOCAL_RADIUS * radius), NULL, 0,
                                               &spare, &ls, scratch);
        if (status == RAVAC_OK && filter) status = ravac__orientation_filter(&D, &ss, &ls, blend, scratch);
        if (status != RAVAC_OK) return status;
    } else {
        for (a = 0; a < count; ++a) {
            blend[a] = T->vertex[matches[a].target];
            confidence[a] = (float)matches[a].confidence;
        }
    }
    c->dense = RAVAC__ALLOC(&c->pool, ravac_pair, ss.count + 1);
    if (!c->dense) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < ss.count; ++i) {
        ravac_pair *p = &c->dense[c->dense_count];
        if (blend[i] == RAVAC_NO_MATCH) continue;
        p->source = ms->representative[ss.list[i]];
        p->target = mt->representative[blend[i]];
        p->confidence = confidence[i];
        ++c->dense_count;
    }
    c->stats.dense_triplets = D.triplet_count;
    c->stats.dense_pairs = c->dense_count;
    if (ravac__progress(hooks, 1.0f, "dense")) return RAVAC_ERROR_CANCELLED;
    if (!full) {
        ravac__run_chunks_free(&spare, scratch);
        ravac__local_fields_free(scratch, &ls);
        return RAVAC_OK;
    }
    if (ravac__progress(hooks, 0.0f, "vertex map")) return RAVAC_ERROR_CANCELLED;
    image = RAVAC__ALLOC(scratch, uint32_t, ms->vertex_count);
    c->vertex_map = RAVAC__ALLOC(&c->pool, uint32_t, (size_t)ms->input_count + 1);
    if (!image || !c->vertex_map) return RAVAC_ERROR_OUT_OF_MEMORY;
    if (count >= 3) {
        status = ravac__full_map(&D, &ss, &ls, blend, covered, radius, image, &spare, hooks, scratch);
        ravac__run_chunks_free(&spare, scratch);
        ravac__local_fields_free(scratch, &ls);
        if (status != RAVAC_OK) return status;
    } else {
        for (i = 0; i < ms->vertex_count; ++i) image[i] = RAVAC_NO_MATCH;
        for (i = 0; i < ss.count; ++i) image[ss.list[i]] = blend[i];
    }
    for (i = 0; i < ms->input_count; ++i) {
        uint32_t w = image[ms->weld[i]];
        c->vertex_map[i] = w == RAVAC_NO_MATCH ? RAVAC_NO_MATCH : mt->representative[w];
        if (w != RAVAC_NO_MATCH) ++c->stats.mapped_vertices;
    }
    return ravac__progress(hooks, 1.0f, "vertex map") ? RAVAC_ERROR_CANCELLED : RAVAC_OK;
}

/* >>match ============================================================================== */

RAVAC_API void ravac_match_options_default(ravac_match_options *o)
{
    if (!o) return;
    if (o->generator_threshold == 0.0f) o->generator_threshold = RAVAC_DEFAULT_GENERATOR_THRESHOLD;
    if (o->max_tuple == 0) o->max_tuple = RAVAC_DEFAULT_MAX_TUPLE;
    if (o->region_area_ratio == 0.0f) o->region_area_ratio = RAVAC_DEFAULT_REGION_AREA_RATIO;
    if (o->dense_radius_factor == 0.0f) o->dense_radius_factor = RAVAC_DEFAULT_DENSE_RADIUS_FACTOR;
    if (o->confidence_jump == 0.0f) o->confidence_jump = RAVAC_DEFAULT_CONFIDENCE_JUMP;
    if (o->outlier_jump == 0.0f) o->outlier_jump = RAVAC_DEFAULT_OUTLIER_JUMP;
    if (o->max_generators == 0) o->max_generators = RAVAC_DEFAULT_MAX_GENERATORS;
    if (o->max_maps_per_triplet == 0) o->max_maps_per_triplet = RAVAC_DEFAULT_MAX_MAPS_PER_TRIPLET;
    if (o->vote_scale == 0.0f) o->vote_scale = RAVAC_DEFAULT_VOTE_SCALE;
    if (o->vote_prior == 0.0f) o->vote_prior = RAVAC_DEFAULT_VOTE_PRIOR;
    if (o->flip_tolerance == 0.0f) o->flip_tolerance = RAVAC_DEFAULT_FLIP_TOLERANCE;
}

static int ravac__positive(float x) { return x > 0.0f && ravac__finite(x); }

static ravac_status ravac__resolve_match_options(const ravac_match_options *in,
                                                 ravac_match_options *o, ravac__match_config *c)
{
    if (in) *o = *in;
    else memset(o, 0, sizeof *o);
    ravac_match_options_default(o);
    if (!ravac__valid_allocator(&o->hooks.allocator) || !ravac__positive(o->generator_threshold) ||
        !ravac__positive(o->region_area_ratio) || o->region_area_ratio < 1.0f ||
        !ravac__positive(o->dense_radius_factor) || !ravac__positive(o->confidence_jump) ||
        !ravac__positive(o->outlier_jump) || !ravac__positive(o->vote_scale) || !ravac__finite(o->vote_prior) || !ravac__positive(o->flip_tolerance) ||
        o->flip_tolerance >= 1.0f || o->max_tuple < 2 || o->max_tuple > RAVAC__MAX_K)
        return RAVAC_ERROR_INVALID_ARGUMENT;
    c->generator_threshold = o->generator_threshold;
    c->region_area_ratio = o->region_area_ratio;
    c->dense_radius_factor = o->dense_radius_factor;
    c->confidence_jump = o->confidence_jump;
    c->outlier_jump = o->outlier_jump;
    c->max_tuple = o->max_tuple;
    c->max_generators = o->max_generators;
    c->max_maps_per_triplet = o->max_maps_per_triplet;
    c->vote_scale = o->vote_scale;
    c->vote_prior = o->vote_prior;
    c->flip_tolerance = o->flip_tolerance;
    c->flags = o->flags;
    return RAVAC_OK;
}

/* Table 4 v.1, no voting and combining: the partial maps that passed the ranking and the
   region test are blended directly. Each maps its three source extremities to target
   extremities (the forced pairs of its dense matching), so a source extremity's candidates
   are the target extremities of the maps it is in; the blend is their medoid (least summed
   distance to the others, with multiplicity), its confidence the share of candidates equal
   to it. Conflicts for one target go to the best supported source. Returns the count. */
static uint32_t ravac__blend_extremities(const ravac__voting *V, ravac__match_pair *out)
{
    const size_t M = RAVAC__MAX_MATCH;
    double support[RAVAC__MAX_MATCH * RAVAC__MAX_MATCH], total[RAVAC__MAX_MATCH];
    unsigned char taken[RAVAC__MAX_MATCH];
    ravac__match_pair best[RAVAC__MAX_MATCH];
    uint32_t i, j, k, count = 0, n = 0;
    size_t g;
    memset(support, 0, sizeof support);
    memset(taken, 0, sizeof taken);
    for (g = 0; g < V->generator_count * 6; ++g) {
        const ravac__map_vote *m = &V->votes[g];
        int l;
        if (m->state != 1) continue;
        for (l = 0; l < 3; ++l) support[m->source[l] * M + m->target[l]] += 1.0;
    }
    for (i = 0; i < V->S->n; ++i) {
        double least = INFINITY, p[3], q[3];
        uint32_t pick = RAVAC_NO_MATCH;
        total[i] = 0.0;
        for (j = 0; j < V->T->n; ++j) total[i] += support[i * M + j];
        if (total[i] == 0.0) continue;
        for (j = 0; j < V->T->n; ++j) {
            double sum = 0.0;
            if (support[i * M + j] == 0.0) continue;
            ravac__extremity_position(V->T, j, p);
            for (k = 0; k < V->T->n; ++k) {
                if (support[i * M + k] == 0.0) continue;
                ravac__extremity_position(V->T, k, q);
                sum += support[i * M + k] * sqrt((p[0] - q[0]) * (p[0] - q[0]) +
                                                 (p[1] - q[1]) * (p[1] - q[1]) +
                                                 (p[2] - q[2]) * (p[2] - q[2]));
            }
            if (sum < least) least = sum, pick = j;
        }
        best[n].source = i;
        best[n].target = pick;
        best[n].confidence = support[i * M + pick] / total[i];
        ++n;
    }
    ravac__sort_matches(best, n);
    for (k = 0; k < n; ++k) /* most confident first: one-to-one */
        if (!taken[best[k].target]) {
            taken[best[k].target] = 1;
            out[count++] = best[k];
        }
    return count;
}

/* Beyond the paper, for shapes of several components: two pairs agree only if their
   sources reach each other exactly when their targets do. In order of confidence, a pair
   that disagrees with one kept before it is dropped (two copies of a body matched to one:
   the pairs then come from one copy). Returns the count kept; the order is unchanged. */
static uint32_t ravac__reachability_filter(const ravac__side *S, const ravac__side *T,
                                           ravac__match_pair *m, uint32_t count)
{
    uint32_t i, j, kept = 0;
    for (i = 0; i < count; ++i) {
        for (j = 0; j < kept; ++j)
            if ((ravac__g(S, m[i].source, m[j].source) == INFINITY) !=
                (ravac__g(T, m[i].target, m[j].target) == INFINITY))
                break;
        if (j == kept) m[kept++] = m[i];
    }
    return kept;
}

/* Ranking, voting and combining into c (the scratch pool holds every temporary). */
static ravac_status ravac__match_run(const ravac_shape *source, const ravac_shape *target,
                                     const ravac_match_options *o, const ravac__match_config *cfg,
                                     ravac_correspondence *c, ravac__pool *scratch)
{
    const ravac_hooks *hooks = &o->hooks;
    ravac__side *S = RAVAC__ALLOC(scratch, ravac__side, 2), *T;
    ravac__ranking *rank = RAVAC__ALLOC(scratch, ravac__ranking, 1);
    double *gamma = RAVAC__ALLOC(scratch, double, RAVAC__MAX_MATCH * RAVAC__MAX_MATCH);
    ravac__match_pair *matches = RAVAC__ALLOC(scratch, ravac__match_pair, 2 * RAVAC__MAX_MATCH);
    ravac__match_pair *combined = matches + RAVAC__MAX_MATCH; /* the combining's, before the flips */
    uint32_t count_combined = 0;
    ravac__voting V;
    ravac__run_chunk *spare = NULL; /* the voting's cover disks, emptied, for the dense stage */
    uint32_t count = 0, i;
    int k;
    ravac_status status;
    if (!S || !rank || !gamma || !matches) return RAVAC_ERROR_OUT_OF_MEMORY;
    T = S + 1;
    ravac__side_init(S, source, NULL, 0);
    ravac__side_init(T, target, NULL, 0);
    if (!(cfg->flags & RAVAC_KEEP_CUT_TIPS)) {
        size_t most = source->mesh.vertex_count > target->mesh.vertex_count ? source->mesh.vertex_count
                                                                            : target->mesh.vertex_count;
        uint32_t *rim = RAVAC__ALLOC(scratch, uint32_t, most);
        unsigned char *seen = RAVAC__ALLOC(scratch, unsigned char, most);
        if (!rim || !seen) return RAVAC_ERROR_OUT_OF_MEMORY;
        memset(seen, 0, most);
        ravac__leave_cut_tips(S, rim, seen);
        ravac__leave_cut_tips(T, rim, seen);
        ravac__free(scratch, seen);
        ravac__free(scratch, rim);
    }
    if (S->n < 3 || T->n < 3) return RAVAC_ERROR_TOO_FEW_EXTREMITIES;
    if (cfg->flags & RAVAC_HANDEDNESS) {
        S->normal = ravac__outward_normals(&S->shape->mesh, scratch);
        T->normal = ravac__outward_normals(&T->shape->mesh, scratch);
        if (!S->normal || !T->normal) return RAVAC_ERROR_OUT_OF_MEMORY;
    }
    memset(rank, 0, sizeof *rank);
    c->stats.source_extremities = S->n;
    c->stats.target_extremities = T->n;
    if (ravac__progress(hooks, 0.0f, "ranking")) return RAVAC_ERROR_CANCELLED;
    status = ravac__generators(S, T, cfg, rank, scratch);
    if (status == RAVAC_OK && !(cfg->flags & RAVAC_ABLATE_RANKING))
        status = ravac__estimates(S, T, cfg, rank, scratch);
    if (status != RAVAC_OK) return status;
    ravac__qualify(S, T, rank, (cfg->flags & RAVAC_ABLATE_RANKING) != 0);
    for (k = 3; k <= RAVAC__MAX_K; ++k) c->stats.generators[k] = rank->generators[k].count;
    for (i = 0; i < RAVAC__MAX_MATCH * RAVAC__MAX_MATCH; ++i) c->stats.qualified_pairs += rank->qualified[i];
    if (ravac__progress(hooks, 1.0f, "ranking") || ravac__progress(hooks, 0.0f, "voting"))
        return RAVAC_ERROR_CANCELLED;
    memset(&V, 0, sizeof V);
    V.S = S;
    V.T = T;
    V.cfg = cfg;
    V.ranking = rank;
    V.all_maps = (cfg->flags & RAVAC_ABLATE_RANKING) != 0;
    status = ravac__vote(&V, &rank->generators[3], hooks, gamma, &c->stats, &spare, scratch);
    if (status != RAVAC_OK) return status;
    if (ravac__progress(hooks, 0.0f, "combining")) return RAVAC_ERROR_CANCELLED;
    if (cfg->flags & RAVAC_ABLATE_VOTING) {
        count = ravac__blend_extremities(&V, matches);
    } else {
        status = ravac__combine(gamma, S->n, T->n, cfg, matches, &count, &c->stats.combining_rounds, scratch);
        if (status != RAVAC_OK) return status;
    }
    memcpy(combined, matches, count * sizeof *matches);
    count_combined = count;
    if (!(cfg->flags & (RAVAC_INTRINSIC_ONLY | RAVAC_ABLATE_VOTING)))
        /* the sides term's normals, when computed, are kept for the dense stage (the voting is
           done: S->normal no longer means RAVAC_HANDEDNESS) */
        status = ravac__resolve_flips(S, T, gamma, (cfg->flags & RAVAC_ABLATE_RANKING) ? NULL : rank,
                                      cfg->flip_tolerance, (cfg->flags & RAVAC_HANDEDNESS) != 0,
                                      &S->normal, &T->normal, matches, &count, scratch);
    if (status != RAVAC_OK) return status;
    if (RAVAC__NEAR_SWAPS) ravac__near_swaps(S, T, gamma, matches, count);
    count = ravac__reachability_filter(S, T, matches, count);
    if (RAVAC__CUT_FILTER)
        status = ravac__cut_fallback(S, T, gamma, combined, count_combined, matches, &count, scratch);
    if (status != RAVAC_OK) return status;
    c->pairs = RAVAC__ALLOC(&c->pool, ravac_pair, count ? count : 1);
    if (!c->pairs) return RAVAC_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < count; ++i) {
        c->pairs[i].source = source->extremities[S->index[matches[i].source]].vertex;
        c->pairs[i].target = target->extremities[T->index[matches[i].target]].vertex;
        c->pairs[i].confidence = (float)matches[i].confidence;
    }
    c->pair_count = count;
    if (ravac__progress(hooks, 1.0f, "combining")) return RAVAC_ERROR_CANCELLED;
    if (cfg->flags & RAVAC_NO_DENSE) return RAVAC_OK;
    S->n = S->all; /* the tips of cuts too (ravac__leave_cut_tips) */
    T->n = T->all;
    return ravac__dense_run(S, T, matches, count, cfg, hooks, spare, c, scratch);
}

RAVAC_API ravac_status ravac_match(const ravac_shape *source, const ravac_shape *target,
                                   const ravac_match_options *options, ravac_correspondence **out)
{
    ravac_match_options o;
    ravac__match_config cfg;
    ravac__pool scratch;
    ravac_correspondence *c;
    ravac_status status;
    if (!out) return RAVAC_ERROR_INVALID_ARGUMENT;
    *out = NULL;
    if (!source || !target) return RAVAC_ERROR_INVALID_ARGUMENT;
    status = ravac__resolve_match_options(options, &o, &cfg);
    if (status != RAVAC_OK) return status;
    c = (ravac_correspondence *)ravac__raw_alloc(&o.hooks.allocator, sizeof *c);
    if (!c) return RAVAC_ERROR_OUT_OF_MEMORY;
    memset(c, 0, sizeof *c);
    ravac__pool_init(&c->pool, &o.hooks.allocator);
    ravac__pool_init(&scratch, &o.hooks.allocator);
    status = ravac__match_run(source, target, &o, &cfg, c, &scratch);
    c->stats.peak_bytes = scratch.peak + c->pool.bytes + sizeof *c;
    ravac__pool_release(&scratch);
    if (status != RAVAC_OK) {
        ravac_correspondence_destroy(c);
        return status;
    }
    *out = c;
    return RAVAC_OK;
}

RAVAC_API void ravac_correspondence_destroy(ravac_correspondence *c)
{
    if (c) ravac__release_owner(&c->pool, c);
}

RAVAC_API size_t ravac_correspondence_extremity_count(const ravac_correspondence *c)
{
    return c ? c->pair_count : 0;
}

RAVAC_API const ravac_pair *ravac_correspondence_extremities(const ravac_correspondence *c)
{
    return c ? c->pairs : NULL;
}

RAVAC_API size_t ravac_correspondence_dense_count(const ravac_correspondence *c)
{
    return c ? c->dense_count : 0;
}

RAVAC_API const ravac_pair *ravac_correspondence_dense(const ravac_correspondence *c)
{
    return c && c->dense_count ? c->dense : NULL;
}

RAVAC_API const uint32_t *ravac_correspondence_vertex_map(const ravac_correspondence *c)
{
    return c ? c->vertex_map : NULL;
}

RAVAC_API size_t ravac_shape_memory(const ravac_shape *shape)
{
    return shape ? shape->pool.bytes + sizeof *shape : 0;
}

RAVAC_API size_t ravac_estimate_shape_memory(size_t vertex_count, size_t triangle_count,
                                             size_t extremity_count, int parallel)
{
    double fields =
        (double)(extremity_count < RAVAC__MAX_MATCH ? extremity_count : RAVAC__MAX_MATCH);
    double v = (double)vertex_count, bytes = 420.0 * v + 48.0 * (double)triangle_count +
                                             4.0 * fields * v;
    if (parallel) bytes += 144.0 * v; /* 8 x 18 V: 8 x 8 V fell short of the peak with a
                                          parallel_for on SCAPE (7.6 against 7.3 MB) */
    /* the bucket queues' windows: the workspaces alive at once */
    bytes += (parallel ? RAVAC__MU_TASKS + 1.0 : 2.0) * sizeof(ravac__queue_cell) * RAVAC__BUCKETS;
    return bytes >= (double)((size_t)-1) ? (size_t)-1 : (size_t)bytes;
}

RAVAC_API size_t ravac_estimate_match_memory(const ravac_shape *source, const ravac_shape *target,
                                             const ravac_match_options *options)
{
    double v, slots, keys, bytes;
    size_t n, cap;
    if (!source || !target) return 0;
    v = (double)source->mesh.vertex_count + (double)target->mesh.vertex_count;
    slots = options && options->hooks.parallel_for ? (double)RAVAC__MU_TASKS : 1.0;
    n = source->extremity_count > target->extremity_count ? source->extremity_count : target->extremity_count;
    if (n > RAVAC__MAX_MATCH) n = RAVAC__MAX_MATCH;
    cap = options && options->max_generators ? options->max_generators : RAVAC_DEFAULT_MAX_GENERATORS;
    keys = (double)cap * 3.0; /* three tuple sizes */
    if (n < 12) { /* fewer generators than the cap: C(n, k)^2 k! bounds them */
        double bound = 0.0, c = 1.0;
        size_t k;
        for (k = 1; k <= 5 && k <= n; ++k) {
            c = c * (double)(n - k + 1) / (double)k;
            if (k >= 3) bound += c * c * (k == 3 ? 6.0 : k == 4 ? 24.0 : 120.0);
        }
        if (bound < keys) keys = bound;
    }
    bytes = (1.0 + 2.8 * slots) * 1048576.0 + 64.0 * v * slots +
            (150.0 + 60.0 * (double)n) * v + 24.0 * keys;
    /* the voting's cover disks: their arrays per task, their chunks at the budget (they
       then go on to the dense stage, which may leave them unused) */
    bytes += 20.0 * v * slots + 8.0 * RAVAC__VOTING_DISK_BUDGET * v;
    if (!(options && (options->flags & RAVAC_SAMPLE_VOTES)))
        bytes += 8.0 * v * slots; /* the voting's target cells (ravac__cells) */
    bytes += 8.0 * keys / 3.0; /* the voting's order of its generators (of G(3), a third) */
    /* the full map's landmark fields: about 25-45 landmarks per vertex at 3.2 radii (more
       on a fine mesh), 8 bytes each on the source and up to 32 on the target (its lists,
       its runs in places an eighth larger, and dead places, at most as many as the runs) */
    bytes += 70.0 * RAVAC__LOCAL_RADIUS * RAVAC__LOCAL_RADIUS * v;
    if (n >= 5) /* the ranking's consistency tables of the 5-subsets, one per shape */
        bytes += 16.0 * (double)n * (double)(n - 1) * (double)(n - 2) * (double)(n - 3) * (double)(n - 4) / 120.0;
    if (options && (options->flags & RAVAC_HANDEDNESS)) { /* the normals, and per source triplet
                                                              the handedness of its samples */
        double ns = (double)(source->extremity_count < RAVAC__MAX_MATCH ? source->extremity_count
                                                                         : RAVAC__MAX_MATCH);
        bytes += 12.0 * v + 8.0 * RAVAC__MAX_DENSE * ns * (ns - 1.0) * (ns - 2.0) / 6.0;
    }
    if (options && (options->flags & RAVAC_NUMBERING_FREE)) bytes += 16.0 * v * slots; /* sort keys */
    return bytes >= (double)((size_t)-1) ? (size_t)-1 : (size_t)bytes;
}

RAVAC_API ravac_status ravac_correspondence_stats(const ravac_correspondence *c,
                                                  ravac_match_stats *stats)
{
    if (!c || !stats) return RAVAC_ERROR_INVALID_ARGUMENT;
    *stats = c->stats;
    return RAVAC_OK;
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
