// ravac_bench.cpp - the evaluation harness build/ravac-bench: runs the suites of the
// evaluation corpus (<data>/pairs/<suite>.tsv, described in the corpus README) through the
// stages ravac implements so far and reports what each achieves against ground truth.
//
// Build and run from the project root:
//   make build/ravac.o build/ravac-bench
//   build/ravac-bench [--data DIR] [--suite NAME]... [--all] [--limit N] [--report FILE.md]
//                     [--tsv FILE] [--threads N] [--scale H] [--tolerance T] [--renumber SEED] [--crop SEED]
//                     [--crop-radius R] [--crop-scale S]
//                     [--quiet]   (and the match options of --help)
//
// Per pair (source -> target, truth[source vertex] = target vertex or RAVAC_NO_MATCH):
//   identity: truth[i] = i. .map: one integer per line, -1 = no match. .pairs: sparse
//   landmarks "a b [name]"; a source vertex takes the image b of its geodesically nearest
//   landmark a if that is within tolerance * diameter(source), else no match (the first
//   line wins when an a repeats). none: no truth, truth figures are "-" / NaN.
//   The figures are listed (with their meaning) in kPairColumns and kShapeColumns below.
//
// Outputs:
//   stdout  the table header, each suite's row as soon as the suite is done, then the
//           whole table again, the failures and the slowest shapes.
//   stderr  a progress line (only when stderr is a terminal and without --quiet).
//   --tsv FILE        one row per pair after a header line: suite, source, target, truth,
//                     every pair figure, error (empty if the pair succeeded). The per-shape
//                     figures go to a second file, FILE with ".shapes.tsv" appended: suite,
//                     mesh, every shape figure, error. Missing values are written as NaN.
//   --report FILE.md  Markdown: command line, date, options, the suite table, the column
//                     legend, notes about the truth kinds, failures, slowest shapes.
// Exit status: 0; 1 if any suite or pair failed (a mesh that does not load, a shape that is
// not created, a bad truth file: reported, and the run goes on); 2 on bad arguments. A
// missing data directory is not an error: a message and exit 0.
//
// Adding a figure: a field in PairFigures (or ShapeFigures), set it in evaluate_pair() (or
// fill_shape_figures()), and one descriptor line in kPairColumns (or kShapeColumns); the table, the
// report and the TSV files take their columns from those lists.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <unistd.h>

#include "mesh_io.h"
#include "ravac.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char *const kDefaultSuites[] = {
    "tosca-lowres-horse", "tosca-lowres-cat", "tosca-lowres-centaur", "tosca-lowres-michael",
    "tosca-hires-horse", "tosca-hires-centaur", "tosca-hires-cat", "tosca-hires-part",
    "scape", "faust", "faust-scaled", "kids", "bcicp-faust", "bcicp-tosca-iso"};

const char *const kUsage =
    "usage: build/ravac-bench [--data DIR] [--suite NAME]... [--all] [--limit N]\n"
    "                         [--report FILE.md] [--tsv FILE] [--threads N] [--scale H]\n"
    "                         [--tolerance T] [--renumber SEED] [--crop SEED]\n"
    "                         [--crop-radius R] [--crop-scale S] [--quiet]\n"
    "  --data DIR       evaluation corpus (default ../shared/data; suites in DIR/pairs)\n"
    "  --suite NAME     run this suite (repeatable; default: a fixed list of 14 suites)\n"
    "  --all            run every suite file\n"
    "  --limit N        at most N pairs per suite (the first N)\n"
    "  --report FILE    write a Markdown report\n"
    "  --tsv FILE       write per-pair figures to FILE, per-shape figures to FILE.shapes.tsv\n"
    "  --threads N      threads for ravac_shape_create (default 1)\n"
    "  --scale H        ravac_shape_options.sampling_scale (default 0 = library default)\n"
    "  --no-match       sampling figures only (no ravac_match)\n"
    "  --ablate WHAT    voting (Table 4 v.1), pruning (v.2), v3 (both) or ranking (v.4);\n"
    "                   repeatable\n"
    "  --vote-scale S   ravac_match_options.vote_scale (0 = default)\n"
    "  --max-maps N     ravac_match_options.max_maps_per_triplet (0 = default)\n"
    "  --flip-tolerance F  ravac_match_options.flip_tolerance (0 = default)\n"
    "  --flags N        extra ravac_match_options.flags bits (e.g. 32 = RAVAC_VOTE_SUM)\n"
    "  --minima N       ravac_shape_options.minima (1 all, 2 central, 3 none; 0 = default)\n"
    "  --extremum-radius R  ravac_shape_options.extremum_radius (0 = default, <0 = 1-ring)\n"
    "  --base-vertices N    ravac_shape_options.base_vertex_count (0 = default)\n"
    "  --renumber SEED  shuffle every mesh's vertices and triangles (and rotate each\n"
    "                   triangle's corners) before ravac sees it, the truth carried over;\n"
    "                   the order comes from SEED and the mesh path (0 = no shuffle)\n"
    "  --crop SEED      cut every target: without the vertices within 0.08-0.22 of its\n"
    "                   diameter (edge-graph geodesics) of one of its 8 farthest-point\n"
    "                   samples, the largest piece left, scaled by 0.3, 1, 2.5 or 10; the\n"
    "                   truth carried over (cut vertices: no counterpart); the cut comes\n"
    "                   from SEED and the mesh path (0 = no cut)\n"
    "  --crop-radius R  with --crop: every cut has radius R (fraction of the diameter;\n"
    "                   0 = drawn, the default)\n"
    "  --crop-scale S   with --crop: every cut target is scaled by S (0 = drawn, the\n"
    "                   default); the rest of the cut is drawn as without these two\n"
    "  --tolerance T    repeatability and landmark-truth radius, fraction of the diameter\n"
    "                   (default 0.05)\n"
    "  --quiet          no progress line\n";

double seconds_since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 1, 2)))
#endif
std::string strf(const char *format, ...)
{
    char buffer[1024];
    va_list ap;
    va_start(ap, format);
    vsnprintf(buffer, sizeof buffer, format, ap);
    va_end(ap);
    return buffer;
}

// One table/TSV cell: NaN becomes "-" (table) or "NaN" (TSV).
std::string cell(const char *format, double value, const char *missing = "-")
{
    if (std::isnan(value)) return missing;
    char buffer[64];
    snprintf(buffer, sizeof buffer, format, value);
    return buffer;
}

// ---- figures and their column descriptors ------------------------------------------------

// The figures of one pair; NaN = not available (no truth, failed pair).
struct PairFigures {
    double n_src = NAN, n_tgt = NAN;
    double cover = NAN;
    double evaluated = NAN, repeat = NAN;
    double eval_max = NAN, repeat_max = NAN;
    double oracle_dgrd = NAN, oracle_gap = NAN;
    double eval_s = NAN;
    // matching (ravac_match)
    double m_pairs = NAN, m_evaluated = NAN, m_dgrd = NAN, m_within = NAN, m_top5 = NAN;
    double m_generators3 = NAN, m_maps = NAN;
    double rank_s = NAN, vote_s = NAN, combine_s = NAN, match_s = NAN;
    // dense map and full vertex map
    double d_pairs = NAN, d_dgrd = NAN, d_within = NAN;
    double f_dgrd = NAN, f_within = NAN, f_coverage = NAN, f_false = NAN;
    double dense_s = NAN, vmap_s = NAN;
};

// The figures of one shape.
struct ShapeFigures {
    double vertices = NAN, extremities = NAN, maxima = NAN, diameter = NAN, create_s = NAN;
};

enum class Agg { Mean, Min, Max, Median, Sum };

template <class T> struct Column {
    const char *name;       // TSV header; table header, with ".min" etc. for other than Mean
    double T::*field;
    const char *format;     // printf format of a table cell
    std::vector<Agg> table; // aggregates over a suite shown in the table; {} = TSV only
    const char *help;       // legend in the report
};

const std::vector<Column<PairFigures>> kPairColumns = {
    {"n_src", &PairFigures::n_src, "%.1f", {Agg::Mean}, "extremities of the source shape"},
    {"n_tgt", &PairFigures::n_tgt, "%.1f", {Agg::Mean}, "extremities of the target shape"},
    {"cover", &PairFigures::cover, "%.3f", {Agg::Mean},
     "fraction of source vertices with a defined truth image"},
    {"evaluated", &PairFigures::evaluated, "%.1f", {Agg::Mean},
     "source extremities with a defined truth image (the repeat denominator)"},
    {"repeat", &PairFigures::repeat, "%.3f", {Agg::Mean, Agg::Min},
     "repeatability: fraction of evaluated source extremities whose truth image lies within "
     "tolerance * diameter(target) of some target extremity (geodesic on the target)"},
    {"eval_max", &PairFigures::eval_max, "%.1f", {},
     "source maxima (tips) with a defined truth image"},
    {"repeat_max", &PairFigures::repeat_max, "%.3f", {Agg::Mean},
     "repeat with source and target extremities restricted to maxima (tips)"},
    {"oracle_dgrd", &PairFigures::oracle_dgrd, "%.4f", {Agg::Mean},
     "ravac_geodesic_error (D_grd) of pairing every evaluated source extremity with the "
     "target extremity nearest its truth image: what an ideal extremity matcher reaches"},
    {"oracle_gap", &PairFigures::oracle_gap, "%.2g", {},
     "|oracle_dgrd - the same mean computed here from full geodesic fields| (sanity check "
     "of ravac_geodesic_error, should be ~0)"},
    {"eval_s", &PairFigures::eval_s, "%.3f", {},
     "seconds to compute the pair's figures (shapes and truth excluded)"},
    {"pairs", &PairFigures::m_pairs, "%.1f", {Agg::Mean},
     "extremity pairs returned by ravac_match"},
    {"m_evaluated", &PairFigures::m_evaluated, "%.1f", {},
     "matched pairs whose source has a truth image"},
    {"dgrd", &PairFigures::m_dgrd, "%.4f", {Agg::Mean, Agg::Max},
     "D_grd (eq. 6) of all extremity pairs of ravac_match"},
    {"top5", &PairFigures::m_top5, "%.4f", {Agg::Mean},
     "D_grd of the 5 most confident pairs (the paper's Table 1 protocol)"},
    {"within", &PairFigures::m_within, "%.3f", {Agg::Mean},
     "fraction of the evaluated pairs within the tolerance of their truth"},
    {"G3", &PairFigures::m_generators3, "%.0f", {},
     "safe triplet generators |G(3)|"},
    {"maps", &PairFigures::m_maps, "%.0f", {Agg::Mean}, "triplet maps that voted"},
    {"rank_s", &PairFigures::rank_s, "%.3f", {Agg::Median}, "seconds of the ranking stage"},
    {"vote_s", &PairFigures::vote_s, "%.3f", {Agg::Median}, "seconds of the voting stage"},
    {"comb_s", &PairFigures::combine_s, "%.4f", {Agg::Median}, "seconds of the combining stage"},
    {"dense_n", &PairFigures::d_pairs, "%.0f", {Agg::Mean}, "pairs of the dense map"},
    {"dense", &PairFigures::d_dgrd, "%.4f", {Agg::Mean, Agg::Max}, "D_grd of the dense map"},
    {"dense_in", &PairFigures::d_within, "%.3f", {},
     "fraction of the dense pairs within the tolerance of their truth"},
    {"full", &PairFigures::f_dgrd, "%.4f", {Agg::Mean, Agg::Max},
     "D_grd of the full vertex map (every mapped source vertex with a truth image; at most "
     "2000, evenly spread over the vertex numbers)"},
    {"full_in", &PairFigures::f_within, "%.3f", {Agg::Mean},
     "fraction of those within the tolerance of their truth"},
    {"coverage", &PairFigures::f_coverage, "%.3f", {Agg::Mean},
     "share of the source vertices with a truth image that the vertex map maps (dense truth only)"},
    {"false", &PairFigures::f_false, "%.3f", {Agg::Mean},
     "share of the source vertices without a counterpart (truth -1) that the vertex map maps "
     "(dense truth only; '-' when every vertex has one)"},
    {"dense_s", &PairFigures::dense_s, "%.3f", {Agg::Median}, "seconds of the dense stage"},
    {"vmap_s", &PairFigures::vmap_s, "%.3f", {Agg::Median}, "seconds of the vertex map stage"},
    {"match_s", &PairFigures::match_s, "%.3f", {Agg::Median}, "seconds of ravac_match"},
};

const std::vector<Column<ShapeFigures>> kShapeColumns = {
    {"vertices", &ShapeFigures::vertices, "%.0f", {Agg::Max}, "vertex count of the mesh"},
    {"extremities", &ShapeFigures::extremities, "%.0f", {}, "ravac_shape_extremity_count"},
    {"maxima", &ShapeFigures::maxima, "%.0f", {}, "extremities with is_maximum (tips)"},
    {"diameter", &ShapeFigures::diameter, "%.4g", {}, "ravac_shape_diameter (g_max)"},
    {"create_s", &ShapeFigures::create_s, "%.3f", {Agg::Median},
     "seconds in ravac_shape_create (weld, geodesic graph, sampling)"},
};

const char *agg_suffix(Agg agg)
{
    switch (agg) {
    case Agg::Mean: return "";
    case Agg::Min: return ".min";
    case Agg::Max: return ".max";
    case Agg::Median: return ".med";
    case Agg::Sum: return ".sum";
    }
    return "";
}

const char *agg_name(Agg agg)
{
    switch (agg) {
    case Agg::Mean: return "mean";
    case Agg::Min: return "min";
    case Agg::Max: return "max";
    case Agg::Median: return "median";
    case Agg::Sum: return "sum";
    }
    return "";
}

// Aggregate of the non-NaN values; NaN if there are none.
double aggregate(std::vector<double> values, Agg agg)
{
    auto missing = [](double v) { return std::isnan(v); };
    values.erase(std::remove_if(values.begin(), values.end(), missing), values.end());
    if (values.empty()) return NAN;
    double sum = 0;
    for (double v : values) sum += v;
    switch (agg) {
    case Agg::Mean: return sum / (double)values.size();
    case Agg::Sum: return sum;
    case Agg::Min: return *std::min_element(values.begin(), values.end());
    case Agg::Max: return *std::max_element(values.begin(), values.end());
    case Agg::Median: break;
    }
    std::sort(values.begin(), values.end());
    size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// ---- options -------------------------------------------------------------------------------

struct Options {
    std::string data = "../shared/data";
    std::vector<std::string> suites;
    bool all = false, quiet = false, help = false;
    size_t limit = (size_t)-1;
    std::string report, tsv;
    unsigned threads = 1;
    float scale = 0;
    int minima = 0;            // ravac_shape_options.minima
    bool match = true;         // run ravac_match
    unsigned match_flags = 0;  // ravac_match_options.flags (--ablate, --vote-sum)
    float vote_scale = 0;      // ravac_match_options.vote_scale
    int max_maps = 0;          // ravac_match_options.max_maps_per_triplet
    float flip_tolerance = 0;  // ravac_match_options.flip_tolerance
    float extremum_radius = 0; // ravac_shape_options.extremum_radius
    int base_vertices = 0;     // ravac_shape_options.base_vertex_count
    unsigned long renumber = 0; // --renumber: the seed of the shuffles (0 = none)
    unsigned long crop = 0;     // --crop: the seed of the targets' cuts (0 = none)
    double crop_radius = 0;     // --crop-radius: every cut's radius (0 = drawn from 0.08-0.22)
    float crop_scale = 0;       // --crop-scale: every cut's scale (0 = drawn from 0.3, 1, 2.5, 10)
    double tolerance = 0.05;
    std::string command_line;
};

bool parse_count(const char *text, size_t max, size_t &out)
{
    char *end = nullptr;
    errno = 0;
    unsigned long long v = std::strtoull(text, &end, 10);
    if (errno || end == text || *end || text[0] == '-' || v < 1 || v > max) return false;
    out = (size_t)v;
    return true;
}

bool parse_real(const char *text, double lo, double hi, double &out)
{
    char *end = nullptr;
    errno = 0;
    double v = std::strtod(text, &end);
    if (errno || end == text || *end || !(v >= lo && v <= hi)) return false;
    out = v;
    return true;
}

std::string quote_arg(const std::string &arg)
{
    if (!arg.empty() && arg.find_first_of(" \t\"'\\$`") == std::string::npos) return arg;
    std::string q = "'";
    for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// One option with a value at argv[i + 1]; false (and error set) if it is bad.
bool parse_value(const std::string &flag, const char *value, Options &o, std::string &error)
{
    size_t n = 0;
    double x = 0;
    bool ok = true;
    if (flag == "--data") o.data = value;
    else if (flag == "--suite") o.suites.push_back(value);
    else if (flag == "--report") o.report = value;
    else if (flag == "--tsv") o.tsv = value;
    else if (flag == "--limit") ok = parse_count(value, (size_t)-1, o.limit);
    else if (flag == "--threads") {
        ok = parse_count(value, 1024, n);
        o.threads = (unsigned)n;
    } else if (flag == "--scale") {
        ok = parse_real(value, 0, 1e6, x);
        o.scale = (float)x;
    } else if (flag == "--ablate") {
        std::string v = value;
        if (v == "voting" || v == "v1") o.match_flags |= RAVAC_ABLATE_VOTING;
        else if (v == "v3") o.match_flags |= RAVAC_ABLATE_VOTING | RAVAC_ABLATE_PRUNING;
        else if (v == "pruning" || v == "v2") o.match_flags |= RAVAC_ABLATE_PRUNING;
        else if (v == "ranking" || v == "v4") o.match_flags |= RAVAC_ABLATE_RANKING;
        else ok = false;
    } else if (flag == "--flags") {
        ok = parse_real(value, 0, 1 << 30, x);
        o.match_flags |= (unsigned)x;
    } else if (flag == "--vote-scale") {
        ok = parse_real(value, 1e-6, 100, x);
        o.vote_scale = (float)x;
    } else if (flag == "--flip-tolerance") {
        ok = parse_real(value, 1e-6, 0.99, x);
        o.flip_tolerance = (float)x;
    } else if (flag == "--minima") {
        ok = parse_real(value, 0, 3, x);
        o.minima = (int)x;
    } else if (flag == "--extremum-radius") {
        ok = parse_real(value, -1, 0.5, x);
        o.extremum_radius = (float)x;
    } else if (flag == "--max-maps") {
        ok = parse_real(value, 0, 1e9, x);
        o.max_maps = (int)x;
    } else if (flag == "--base-vertices") {
        ok = parse_real(value, 0, 100000, x);
        o.base_vertices = (int)x;
    } else if (flag == "--renumber") {
        ok = parse_real(value, 0, 4294967295.0, x) && x == std::floor(x);
        o.renumber = (unsigned long)x;
    } else if (flag == "--crop") {
        ok = parse_real(value, 0, 4294967295.0, x) && x == std::floor(x);
        o.crop = (unsigned long)x;
    } else if (flag == "--crop-radius") {
        ok = parse_real(value, 0, 1, x);
        o.crop_radius = x;
    } else if (flag == "--crop-scale") {
        ok = parse_real(value, 0, 1e6, x);
        o.crop_scale = (float)x;
    } else if (flag == "--tolerance") {
        ok = parse_real(value, 1e-6, 1, x);
        o.tolerance = x;
    } else {
        error = "unknown option " + flag;
        return false;
    }
    if (!ok) error = "bad value for " + flag + ": '" + value + "'";
    return ok;
}

bool is_value_flag(const std::string &a)
{
    for (const char *f : {"--data", "--suite", "--report", "--tsv", "--limit", "--threads",
                          "--scale", "--ablate", "--flags", "--vote-scale", "--flip-tolerance", "--minima", "--extremum-radius", "--base-vertices", "--max-maps", "--renumber", "--crop", "--crop-radius", "--crop-scale", "--tolerance"})
        if (a == f) return true;
    return false;
}

bool parse_args(int argc, char **argv, Options &o, std::string &error)
{
    o.command_line = "build/ravac-bench";
    for (int i = 1; i < argc; ++i) o.command_line += " " + quote_arg(argv[i]);
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--all") o.all = true;
        else if (a == "--quiet") o.quiet = true;
        else if (a == "--no-match") o.match = false;
        else if (a == "--help" || a == "-h") o.help = true;
        else if (!is_value_flag(a)) {
            error = (a.rfind("-", 0) == 0 ? "unknown option " : "unexpected argument ") + a;
            return false;
        } else if (i + 1 >= argc) {
            error = "missing value for " + a;
            return false;
        } else if (!parse_value(a, argv[++i], o, error)) return false;
    }
    return true;
}

// ---- progress line and parallel_for hook -----------------------------------------------

class Progress {
public:
    Progress(bool enabled) : enabled_(enabled), start_(Clock::now()) {}
    void pair(const std::string &suite, size_t index, size_t count)
    {
        suite_ = suite, index_ = index, count_ = count;
        draw("", true);
    }
    void stage(const char *stage) { draw(stage, false); }
    void clear()
    {
        if (enabled_ && drawn_) fputs("\r\033[K", stderr), fflush(stderr);
        drawn_ = false;
    }

private:
    void draw(const char *stage, bool force)
    {
        if (!enabled_ || (!force && seconds_since(last_) < 0.1)) return;
        last_ = Clock::now();
        const int width = 20;
        int done = count_ ? (int)(width * index_ / count_) : 0;
        std::string bar = std::string((size_t)done, '#') + std::string((size_t)(width - done), '.');
        fprintf(stderr, "\r\033[K%s [%s] pair %zu/%zu %-10s %6.1fs", suite_.c_str(), bar.c_str(),
                index_ + 1, count_, stage, seconds_since(start_));
        fflush(stderr);
        drawn_ = true;
    }
    bool enabled_, drawn_ = false;
    Clock::time_point start_, last_;
    std::string suite_;
    size_t index_ = 0, count_ = 0;
};

struct HookContext {
    unsigned threads;
    Progress *progress;
};

void thread_parallel_for(size_t count, void (*body)(size_t, void *), void *context, void *user)
{
    const HookContext *hooks = static_cast<const HookContext *>(user);
    size_t n = std::min<size_t>(hooks->threads, count);
    std::atomic<size_t> next{0};
    auto work = [&] {
        for (size_t i; (i = next.fetch_add(1)) < count;) body(i, context);
    };
    std::vector<std::thread> pool;
    for (size_t k = 1; k < n; ++k) {
        try {
            pool.emplace_back(work);
        } catch (const std::system_error &) {
            break; // fewer threads; the calling thread does the rest
        }
    }
    work();
    for (std::thread &t : pool) t.join();
}

// A parallel_for on 2 threads for ravac_match (its user pointer is the stage clock).
void thread_parallel_for_plain(size_t count, void (*body)(size_t, void *), void *context, void *)
{
    std::atomic<size_t> next{0};
    auto work = [&] {
        for (size_t i; (i = next.fetch_add(1)) < count;) body(i, context);
    };
    std::thread helper(work);
    work();
    helper.join();
}

int on_progress(float, const char *stage, void *user)
{
    static_cast<HookContext *>(user)->progress->stage(stage ? stage : "");
    return 0;
}

// ---- shapes ----------------------------------------------------------------------------

struct ShapeDeleter {
    void operator()(ravac_shape *shape) const { ravac_shape_destroy(shape); }
};

struct ShapeEntry {
    std::string path; // relative to the data directory
    std::unique_ptr<ravac_shape, ShapeDeleter> shape;
    std::vector<uint32_t> renumbered; // --renumber, --crop: new index of file vertex i (crop:
                                      // RAVAC_NO_MATCH when cut away); else empty
    ShapeFigures fig;
    std::string error; // empty when the shape exists
};

struct ShapeRecord {
    std::string suite, path;
    ShapeFigures fig;
    std::string error;
};

void fill_shape_figures(const ravac_shape *shape, double seconds, ShapeFigures &fig)
{
    size_t count = ravac_shape_extremity_count(shape), maxima = 0;
    const ravac_extremity *e = ravac_shape_extremities(shape);
    for (size_t i = 0; i < count; ++i) maxima += e[i].is_maximum ? 1 : 0;
    fig.vertices = (double)ravac_shape_vertex_count(shape);
    fig.extremities = (double)count;
    fig.maxima = (double)maxima;
    fig.diameter = ravac_shape_diameter(shape);
    fig.create_s = seconds;
}

// --renumber: a uniform index below n (n > 0) from the generator; the same on every
// platform (std::uniform_int_distribution and std::shuffle are not).
uint32_t below(std::mt19937 &rng, uint32_t n)
{
    uint64_t limit = (uint64_t)0x100000000ull - (uint64_t)0x100000000ull % n, x;
    do x = rng();
    while (x >= limit);
    return (uint32_t)(x % n);
}

// --renumber, --crop: the FNV-1a hash of a mesh path, so that each mesh gets its own generator.
uint32_t path_hash(const std::string &rel)
{
    uint32_t hash = 2166136261u;
    for (unsigned char c : rel) hash = (hash ^ c) * 16777619u;
    return hash;
}

// --renumber: shuffles the vertices (new index of vertex i: order[i]) and the triangles, and
// rotates each triangle's corners (the winding kept), with a generator seeded by seed and
// the mesh path, so that each mesh gets its own order.
std::vector<uint32_t> renumber_mesh(mesh_io_mesh &mesh, unsigned long seed, const std::string &rel)
{
    std::mt19937 rng((uint32_t)seed ^ path_hash(rel));
    uint32_t n = (uint32_t)mesh.vertex_count, m = (uint32_t)mesh.triangle_count;
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i) order[i] = i;
    for (uint32_t i = n; i > 1; --i) std::swap(order[i - 1], order[below(rng, i)]);
    std::vector<float> positions(mesh.positions, mesh.positions + 3 * (size_t)n);
    for (uint32_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) mesh.positions[3 * (size_t)order[i] + k] = positions[3 * (size_t)i + k];
    for (uint32_t t = m; t > 1; --t) {
        uint32_t u = below(rng, t);
        for (int k = 0; k < 3; ++k) std::swap(mesh.indices[3 * (size_t)(t - 1) + k], mesh.indices[3 * (size_t)u + k]);
    }
    for (uint32_t t = 0; t < m; ++t) {
        uint32_t *c = mesh.indices + 3 * (size_t)t, r = below(rng, 3), x[3];
        for (int k = 0; k < 3; ++k) x[k] = order[c[(k + r) % 3]]; /* mesh_io checked the indices */
        for (int k = 0; k < 3; ++k) c[k] = x[k];
    }
    return order;
}

// --crop: Dijkstra on the mesh edges (Euclidean lengths) from one vertex.
std::vector<double> edge_geodesics(const std::vector<std::vector<std::pair<uint32_t, double>>> &graph,
                                   uint32_t from)
{
    std::vector<double> d(graph.size(), INFINITY);
    std::vector<std::pair<double, uint32_t>> heap{{0.0, from}};
    d[from] = 0.0;
    auto later = [](const std::pair<double, uint32_t> &a, const std::pair<double, uint32_t> &b) {
        return a.first > b.first;
    };
    while (!heap.empty()) {
        std::pop_heap(heap.begin(), heap.end(), later);
        std::pair<double, uint32_t> top = heap.back();
        heap.pop_back();
        if (top.first > d[top.second]) continue;
        for (const auto &e : graph[top.second])
            if (top.first + e.second < d[e.first]) {
                d[e.first] = top.first + e.second;
                heap.push_back({d[e.first], e.first});
                std::push_heap(heap.begin(), heap.end(), later);
            }
    }
    return d;
}

// --crop, --crop-radius, --crop-scale: the cut of a target (seed 0: none).
struct CropSpec {
    unsigned long seed = 0;
    double radius = 0; // fraction of the diameter; 0: drawn
    float scale = 0;   // 0: drawn
};

// --crop: cuts the mesh in place (see the usage text); returns the new index of each file
// vertex, RAVAC_NO_MATCH for the vertices cut away or left in smaller pieces. The generator is
// seeded by spec.seed and the mesh path; spec.radius and spec.scale, when set, replace the
// radius and the scale drawn (which are drawn all the same, so that the sample stays).
std::vector<uint32_t> crop_mesh(mesh_io_mesh &mesh, const CropSpec &spec, const std::string &rel)
{
    std::mt19937 rng((uint32_t)spec.seed ^ path_hash(rel) ^ 0x9e3779b9u);
    uint32_t n = (uint32_t)mesh.vertex_count, m = (uint32_t)mesh.triangle_count;
    std::vector<std::vector<std::pair<uint32_t, double>>> graph(n);
    for (uint32_t t = 0; t < m; ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = mesh.indices[3 * (size_t)t + k], b = mesh.indices[3 * (size_t)t + (k + 1) % 3];
            const float *p = mesh.positions + 3 * (size_t)a, *q = mesh.positions + 3 * (size_t)b;
            double len = std::sqrt((double)(p[0] - q[0]) * (p[0] - q[0]) + (double)(p[1] - q[1]) * (p[1] - q[1]) +
                                   (double)(p[2] - q[2]) * (p[2] - q[2]));
            graph[a].push_back({b, len});
            graph[b].push_back({a, len});
        }
    auto farthest = [n](const std::vector<double> &d) {
        uint32_t best = 0;
        for (uint32_t v = 1; v < n; ++v)
            if (d[v] != INFINITY && (d[best] == INFINITY || d[v] > d[best])) best = v;
        return best;
    };
    std::vector<double> from_first = edge_geodesics(graph, below(rng, n));
    uint32_t first = farthest(from_first);
    std::vector<std::vector<double>> fields{edge_geodesics(graph, first)}; // of the tips
    std::vector<double> nearest = fields[0];
    double diameter = nearest[farthest(nearest)];
    while (fields.size() < 8) { // farthest-point samples
        fields.push_back(edge_geodesics(graph, farthest(nearest)));
        for (uint32_t v = 0; v < n; ++v) nearest[v] = std::min(nearest[v], fields.back()[v]);
    }
    const std::vector<double> &d = fields[below(rng, 8)]; // from the tip of the cut
    double radius = (0.08 + 0.14 * below(rng, 1001) / 1000.0) * diameter; // drawn even when fixed
    if (spec.radius > 0) radius = spec.radius * diameter;
    static const float scales[4] = {0.3f, 1.0f, 2.5f, 10.0f};
    float scale = scales[below(rng, 4)];
    if (spec.scale > 0) scale = spec.scale;
    std::vector<uint32_t> kept, order(n, RAVAC_NO_MATCH);
    std::vector<char> in_piece(n, 0);
    std::vector<std::vector<uint32_t>> around(n);
    for (uint32_t t = 0; t < m; ++t) {
        const uint32_t *c = mesh.indices + 3 * (size_t)t;
        if (d[c[0]] <= radius || d[c[1]] <= radius || d[c[2]] <= radius) continue;
        kept.push_back(t);
        for (int k = 0; k < 3; ++k) around[c[k]].push_back(t);
    }
    // the largest piece left (by triangles)
    std::vector<uint32_t> tri_piece(m, RAVAC_NO_MATCH), size;
    for (uint32_t t : kept) {
        if (tri_piece[t] != RAVAC_NO_MATCH) continue;
        uint32_t id = (uint32_t)size.size(), count = 0;
        std::vector<uint32_t> stack{t};
        tri_piece[t] = id;
        while (!stack.empty()) {
            uint32_t u = stack.back();
            stack.pop_back();
            ++count;
            for (int k = 0; k < 3; ++k)
                for (uint32_t w : around[mesh.indices[3 * (size_t)u + k]])
                    if (tri_piece[w] == RAVAC_NO_MATCH) tri_piece[w] = id, stack.push_back(w);
        }
        size.push_back(count);
    }
    uint32_t largest = (uint32_t)(std::max_element(size.begin(), size.end()) - size.begin());
    uint32_t vertices = 0, triangles = 0;
    for (uint32_t t : kept)
        if (tri_piece[t] == largest)
            for (int k = 0; k < 3; ++k) in_piece[mesh.indices[3 * (size_t)t + k]] = 1;
    for (uint32_t v = 0; v < n; ++v) // compact in file order
        if (in_piece[v]) {
            order[v] = vertices;
            for (int k = 0; k < 3; ++k) mesh.positions[3 * (size_t)vertices + k] = scale * mesh.positions[3 * (size_t)v + k];
            ++vertices;
        }
    for (uint32_t t : kept) {
        if (tri_piece[t] != largest) continue;
        for (int k = 0; k < 3; ++k)
            mesh.indices[3 * (size_t)triangles + k] = order[mesh.indices[3 * (size_t)t + k]];
        ++triangles;
    }
    mesh.vertex_count = vertices;
    mesh.triangle_count = triangles;
    return order;
}

ShapeEntry make_shape(const std::string &full, const std::string &rel,
                      const ravac_shape_options &options, unsigned long renumber,
                      const CropSpec &crop)
{
    ShapeEntry e;
    e.path = rel;
    mesh_io_mesh mesh;
    char error[1024];
    if (mesh_io_read(full.c_str(), &mesh, error, sizeof error)) {
        e.error = error;
        return e;
    }
    std::vector<uint32_t> cut;
    if (crop.seed) cut = crop_mesh(mesh, crop, rel);
    if (crop.seed && mesh.triangle_count == 0) {
        e.error = full + ": --crop left nothing";
        mesh_io_free(&mesh);
        return e;
    }
    if (renumber) e.renumbered = renumber_mesh(mesh, renumber, rel);
    if (crop.seed) { // the file index -> the cut index -> the shuffled one
        for (uint32_t &x : cut)
            if (x != RAVAC_NO_MATCH && !e.renumbered.empty()) x = e.renumbered[x];
        e.renumbered = cut;
    }
    ravac_mesh_desc desc = {};
    desc.positions = mesh.positions;
    desc.vertex_count = mesh.vertex_count;
    desc.indices = mesh.indices;
    desc.triangle_count = mesh.triangle_count;
    ravac_shape *shape = nullptr;
    Clock::time_point t0 = Clock::now();
    ravac_status status = ravac_shape_create(&desc, &options, &shape);
    double seconds = seconds_since(t0);
    mesh_io_free(&mesh);
    if (status != RAVAC_OK) {
        e.error = full + ": ravac_shape_create: " + ravac_status_string(status);
        return e;
    }
    e.shape.reset(shape);
    fill_shape_figures(shape, seconds, e.fig);
    return e;
}

// The shapes of one suite, each mesh loaded once; all freed with the cache.
class ShapeCache {
public:
    ShapeCache(const Options &o, HookContext *hooks)
        : data_(o.data), renumber_(o.renumber)
    {
        crop_.seed = o.crop;
        crop_.radius = o.crop_radius;
        crop_.scale = o.crop_scale;
        options_ = ravac_shape_options{};
        options_.sampling_scale = o.scale;
        options_.minima = o.minima;
        options_.extremum_radius = o.extremum_radius;
        options_.base_vertex_count = o.base_vertices;
        if (o.threads > 1) options_.hooks.parallel_for = thread_parallel_for;
        options_.hooks.progress = on_progress;
        options_.hooks.user = hooks;
    }
    // as_target: with --crop, the cut copy
    const ShapeEntry &get(const std::string &rel, bool as_target = false)
    {
        bool cut = as_target && crop_.seed;
        std::string key = cut ? rel + " (cut)" : rel;
        auto it = map_.find(key);
        if (it != map_.end()) return it->second;
        std::string full = (fs::path(data_) / rel).string();
        it = map_.emplace(key, make_shape(full, rel, options_, renumber_, cut ? crop_ : CropSpec())).first;
        if (cut) it->second.path = key;
        order_.push_back(&it->second);
        return it->second;
    }
    std::vector<ShapeRecord> records(const std::string &suite) const
    {
        std::vector<ShapeRecord> out;
        for (const ShapeEntry *e : order_) out.push_back({suite, e->path, e->fig, e->error});
        return out;
    }

private:
    std::string data_;
    unsigned long renumber_;
    CropSpec crop_;
    ravac_shape_options options_;
    std::map<std::string, ShapeEntry> map_;
    std::vector<const ShapeEntry *> order_;
};

// ---- truth -------------------------------------------------------------------------------

const char *truth_kind(const std::string &spec)
{
    auto ends = [&](const char *s) {
        size_t n = strlen(s);
        return spec.size() >= n && spec.compare(spec.size() - n, n, s) == 0;
    };
    if (spec == "identity" || spec == "none") return spec == "none" ? "none" : "identity";
    if (ends(".map")) return "map";
    if (ends(".pairs")) return "pairs";
    return "unknown";
}

bool read_text(const std::string &path, std::string &text)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
    return !in.bad();
}

// Integers from the start of a line; returns how many were read (at most max).
size_t line_integers(const std::string &line, long *values, size_t max)
{
    const char *p = line.c_str();
    size_t n = 0;
    while (n < max) {
        char *end = nullptr;
        long v = std::strtol(p, &end, 10);
        if (end == p) break;
        values[n++] = v, p = end;
    }
    return n;
}

std::string read_map(const std::string &path, size_t ns, size_t nt, std::vector<uint32_t> &truth)
{
    std::string text, line;
    if (!read_text(path, text)) return path + ": cannot read";
    std::istringstream in(text);
    for (size_t number = 1; std::getline(in, line); ++number) {
        long v = 0;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        if (line_integers(line, &v, 1) != 1 || v < -1 || v >= (long)nt)
            return strf("%s: line %zu: bad target vertex", path.c_str(), number);
        truth.push_back(v < 0 ? RAVAC_NO_MATCH : (uint32_t)v);
    }
    if (truth.size() != ns)
        return strf("%s: %zu entries, the source has %zu vertices", path.c_str(), truth.size(), ns);
    return "";
}

using Landmarks = std::vector<std::pair<uint32_t, uint32_t>>;

std::string read_landmarks(const std::string &path, size_t ns, size_t nt, Landmarks &marks)
{
    std::string text, line;
    if (!read_text(path, text)) return path + ": cannot read";
    std::istringstream in(text);
    std::vector<char> seen(ns, 0);
    for (size_t number = 1; std::getline(in, line); ++number) {
        long v[2] = {0, 0};
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        if (line_integers(line, v, 2) != 2 || v[0] < 0 || v[0] >= (long)ns || v[1] < 0 ||
            v[1] >= (long)nt)
            return strf("%s: line %zu: bad landmark pair", path.c_str(), number);
        if (!seen[(size_t)v[0]]) marks.push_back({(uint32_t)v[0], (uint32_t)v[1]});
        seen[(size_t)v[0]] = 1;
    }
    return "";
}

// Every source vertex takes the image of its nearest landmark within radius.
ravac_status spread_landmarks(const ravac_shape *source, const Landmarks &marks, float radius,
                              std::vector<uint32_t> &truth)
{
    size_t n = ravac_shape_vertex_count(source);
    std::vector<float> best(n, INFINITY), field(n);
    truth.assign(n, RAVAC_NO_MATCH);
    for (const auto &m : marks) {
        ravac_status status =
            ravac_shape_geodesics_bounded(source, &m.first, 1, radius, field.data());
        if (status != RAVAC_OK) return status;
        for (size_t v = 0; v < n; ++v)
            if (field[v] <= radius && field[v] < best[v]) best[v] = field[v], truth[v] = m.second;
    }
    return RAVAC_OK;
}

// --renumber, --crop: a truth in file indices into the new ones (rs, rt: the new index of each
// file vertex of the source and the target).
std::vector<uint32_t> renumber_truth(const std::vector<uint32_t> &truth,
                                     const std::vector<uint32_t> &rs, const std::vector<uint32_t> &rt)
{
    std::vector<uint32_t> out(truth.size(), RAVAC_NO_MATCH);
    for (size_t i = 0; i < truth.size(); ++i)
        out[rs[i]] = truth[i] == RAVAC_NO_MATCH ? RAVAC_NO_MATCH : rt[truth[i]];
    return out;
}

// truth[source vertex] for a spec that is not "none"; the error message, empty on success.
// rs, rt: the shapes' --renumber orders (empty: the file order).
std::string load_truth(const std::string &data, const std::string &spec, const ravac_shape *source,
                       const ravac_shape *target, const std::vector<uint32_t> &rs,
                       const std::vector<uint32_t> &rt, double tolerance, std::vector<uint32_t> &truth)
{
    // the file's vertex counts: a --renumber or --crop order has one entry per file vertex
    size_t ns = rs.empty() ? ravac_shape_vertex_count(source) : rs.size();
    size_t nt = rt.empty() ? ravac_shape_vertex_count(target) : rt.size();
    std::string kind = truth_kind(spec), path = (fs::path(data) / spec).string(), error;
    std::vector<uint32_t> is(rs.empty() && !rt.empty() ? ns : 0), it(rt.empty() && !rs.empty() ? nt : 0);
    for (size_t i = 0; i < is.size(); ++i) is[i] = (uint32_t)i;
    for (size_t i = 0; i < it.size(); ++i) it[i] = (uint32_t)i;
    const std::vector<uint32_t> &ors = rs.empty() ? is : rs, &ort = rt.empty() ? it : rt;
    bool renumbered = !ors.empty() && !ort.empty();
    if (kind == "identity" || kind == "map") {
        if (kind == "map") error = read_map(path, ns, nt, truth);
        else if (ns != nt) error = strf("identity truth, but %zu and %zu vertices", ns, nt);
        else
            for (size_t i = 0; i < ns; ++i) truth.push_back((uint32_t)i);
        if (error.empty() && renumbered) truth = renumber_truth(truth, ors, ort);
        return error;
    }
    if (kind != "pairs") return "unknown truth kind '" + spec + "'";
    Landmarks marks, kept;
    error = read_landmarks(path, ns, nt, marks);
    if (!error.empty()) return error;
    if (renumbered) {
        for (auto &mark : marks) // a landmark cut away has no counterpart
            if (ort[mark.second] != RAVAC_NO_MATCH) kept.push_back({ors[mark.first], ort[mark.second]});
        marks = kept;
    }
    float radius = (float)(tolerance * ravac_shape_diameter(source));
    ravac_status status = spread_landmarks(source, marks, radius, truth);
    return status == RAVAC_OK ? "" : path + ": landmark geodesics: " + ravac_status_string(status);
}

// ---- per-pair figures ----------------------------------------------------------------

struct PairInput {
    const ravac_shape *source, *target;
    const std::vector<uint32_t> *truth; // nullptr: no ground truth
    bool dense_truth;                   // every source vertex has its truth (-1: none)
    double tolerance;
    const Options *options;
};

std::vector<uint32_t> extremity_vertices(const ravac_shape *shape, bool maxima_only)
{
    std::vector<uint32_t> out;
    const ravac_extremity *e = ravac_shape_extremities(shape);
    for (size_t i = 0; i < ravac_shape_extremity_count(shape); ++i)
        if (!maxima_only || e[i].is_maximum) out.push_back(e[i].vertex);
    return out;
}

// Fraction of source extremities (with a truth image) whose image is within tolerance *
// diameter of some target extremity; evaluated = how many had an image.
ravac_status repeatability(const PairInput &in, bool maxima_only, double &fraction,
                           double &evaluated)
{
    std::vector<uint32_t> targets = extremity_vertices(in.target, maxima_only);
    std::vector<float> field(ravac_shape_vertex_count(in.target), INFINITY);
    if (!targets.empty()) {
        ravac_status status =
            ravac_shape_geodesics(in.target, targets.data(), targets.size(), field.data());
        if (status != RAVAC_OK) return status;
    }
    float radius = (float)(in.tolerance * ravac_shape_diameter(in.target));
    size_t hits = 0, count = 0;
    for (uint32_t v : extremity_vertices(in.source, maxima_only)) {
        uint32_t image = (*in.truth)[v];
        if (image == RAVAC_NO_MATCH) continue;
        ++count;
        hits += field[image] <= radius ? 1 : 0;
    }
    evaluated = (double)count;
    fraction = count ? (double)hits / (double)count : NAN;
    return RAVAC_OK;
}

// D_grd of the ideal extremity matcher, via ravac_geodesic_error, and its gap to the same
// mean computed from the geodesic fields here.
ravac_status oracle_dgrd(const PairInput &in, double &dgrd, double &gap)
{
    std::vector<uint32_t> targets = extremity_vertices(in.target, false);
    std::vector<float> field(ravac_shape_vertex_count(in.target));
    std::vector<ravac_pair> pairs;
    double diameter = ravac_shape_diameter(in.target), own = 0;
    for (uint32_t v : extremity_vertices(in.source, false)) {
        uint32_t image = (*in.truth)[v];
        if (image == RAVAC_NO_MATCH || targets.empty()) continue;
        ravac_status status = ravac_shape_geodesics(in.target, &image, 1, field.data());
        if (status != RAVAC_OK) return status;
        size_t best = 0;
        for (size_t k = 1; k < targets.size(); ++k)
            if (field[targets[k]] < field[targets[best]]) best = k;
        float d = field[targets[best]];
        own += !std::isfinite(d) ? 1.0 : diameter > 0 ? d / diameter : 0.0; // as eq. 6
        pairs.push_back({v, targets[best], 1.0f});
    }
    dgrd = gap = NAN;
    if (pairs.empty()) return RAVAC_OK;
    size_t evaluated = 0;
    ravac_status status = ravac_geodesic_error(in.target, pairs.data(), pairs.size(),
                                               in.truth->data(), &dgrd, &evaluated);
    if (status == RAVAC_OK) gap = std::fabs(dgrd - own / (double)pairs.size());
    return status;
}

double truth_cover(const std::vector<uint32_t> &truth)
{
    size_t defined = 0;
    for (uint32_t t : truth) defined += t != RAVAC_NO_MATCH ? 1 : 0;
    return truth.empty() ? NAN : (double)defined / (double)truth.size();
}

// Every figure of one pair. On failure *status is set and the figures are all NaN.

// Stage seconds of one ravac_match, from the progress callback's stage transitions.
struct StageClock {
    std::string stage;
    Clock::time_point since = Clock::now();
    std::map<std::string, double> seconds;
};

int on_match_progress(float, const char *stage, void *user)
{
    StageClock *c = static_cast<StageClock *>(user);
    std::string now = stage ? stage : "";
    if (now != c->stage) {
        if (!c->stage.empty()) c->seconds[c->stage] += seconds_since(c->since);
        c->stage = now;
        c->since = Clock::now();
    }
    return 0;
}

// Mean error and share within tolerance of pairs; returns the count evaluated.
size_t pair_error(const PairInput &in, const std::vector<ravac_pair> &pairs, double &mean,
                  double &within)
{
    std::vector<float> errors(pairs.size());
    size_t used = 0, close = 0;
    mean = within = NAN;
    if (pairs.empty() ||
        ravac_geodesic_errors(in.target, pairs.data(), pairs.size(), in.truth->data(),
                              errors.data(), &mean, &used) != RAVAC_OK || used == 0) {
        mean = NAN;
        return 0;
    }
    for (float e : errors) close += !std::isnan(e) && e <= in.tolerance;
    within = (double)close / (double)used;
    return used;
}

// The dense map and the vertex map against the truth.
ravac_status dense_figures(const PairInput &in, const ravac_correspondence *c, StageClock &clock,
                           PairFigures &f)
{
    f.dense_s = clock.seconds.count("dense") ? clock.seconds["dense"] : NAN;
    f.vmap_s = clock.seconds.count("vertex map") ? clock.seconds["vertex map"] : NAN;
    if (!ravac_correspondence_dense(c)) return RAVAC_OK;
    const ravac_pair *d = ravac_correspondence_dense(c);
    std::vector<ravac_pair> dense(d, d + ravac_correspondence_dense_count(c));
    f.d_pairs = (double)dense.size();
    if (!in.truth) return RAVAC_OK;
    pair_error(in, dense, f.d_dgrd, f.d_within);
    const uint32_t *map = ravac_correspondence_vertex_map(c);
    if (!map) return RAVAC_OK;
    size_t n = in.truth->size(), step = (n + 1999) / 2000;
    std::vector<ravac_pair> sample;
    size_t with = 0, with_mapped = 0, without = 0, without_mapped = 0;
    for (size_t i = 0; i < n; ++i) {
        bool has = (*in.truth)[i] != RAVAC_NO_MATCH, mapped = map[i] != RAVAC_NO_MATCH;
        with += has;
        with_mapped += has && mapped;
        without += !has;
        without_mapped += !has && mapped;
        if (has && mapped && i % step == 0) sample.push_back({(uint32_t)i, map[i], 1.0f});
    }
    pair_error(in, sample, f.f_dgrd, f.f_within);
    if (in.dense_truth) {
        f.f_coverage = with ? (double)with_mapped / (double)with : NAN;
        f.f_false = without ? (double)without_mapped / (double)without : NAN;
    }
    return RAVAC_OK;
}

// Runs ravac_match and measures its extremity pairs against the truth.
ravac_status match_figures(const PairInput &in, PairFigures &f)
{
    ravac_match_options mo{};
    StageClock clock;
    mo.flags = in.options->match_flags;
    mo.vote_scale = in.options->vote_scale;
    mo.max_maps_per_triplet = (size_t)in.options->max_maps;
    mo.flip_tolerance = in.options->flip_tolerance;
    mo.hooks.progress = on_match_progress;
    mo.hooks.user = &clock;
    if (in.options->threads > 1) mo.hooks.parallel_for = thread_parallel_for_plain;
    ravac_correspondence *c = nullptr;
    Clock::time_point t0 = Clock::now();
    ravac_status st = ravac_match(in.source, in.target, &mo, &c);
    f.match_s = seconds_since(t0);
    on_match_progress(1.0f, "", &clock);
    if (st != RAVAC_OK) return st;
    std::unique_ptr<ravac_correspondence, void (*)(ravac_correspondence *)> owner(c, ravac_correspondence_destroy);
    size_t n = ravac_correspondence_extremity_count(c);
    const ravac_pair *pairs = ravac_correspondence_extremities(c);
    ravac_match_stats ms;
    ravac_correspondence_stats(c, &ms);
    f.m_pairs = (double)n;
    f.m_generators3 = (double)ms.generators[3];
    f.m_maps = (double)ms.maps_voted;
    f.rank_s = clock.seconds["ranking"];
    f.vote_s = clock.seconds["voting"];
    f.combine_s = clock.seconds["combining"];
    if (!in.truth) return RAVAC_OK;
    std::vector<float> errors(n);
    double mean = 0;
    size_t used = 0, within = 0;
    st = ravac_geodesic_errors(in.target, pairs, n, in.truth->data(), errors.data(), &mean, &used);
    if (st != RAVAC_OK) return st;
    f.m_evaluated = (double)used;
    f.m_dgrd = used ? mean : NAN;
    double top = 0;
    size_t top_n = 0;
    for (size_t i = 0; i < n; ++i) {
        if (std::isnan(errors[i])) continue;
        within += errors[i] <= in.tolerance;
        if (top_n < 5) top += errors[i], ++top_n;
    }
    f.m_within = used ? (double)within / (double)used : NAN;
    f.m_top5 = top_n ? top / (double)top_n : NAN;
    return dense_figures(in, c, clock, f);
}

PairFigures evaluate_pair(const PairInput &in, ravac_status *status)
{
    Clock::time_point t0 = Clock::now();
    PairFigures f;
    *status = RAVAC_OK;
    f.n_src = (double)ravac_shape_extremity_count(in.source);
    f.n_tgt = (double)ravac_shape_extremity_count(in.target);
    if (in.truth) {
        f.cover = truth_cover(*in.truth);
        if ((*status = repeatability(in, false, f.repeat, f.evaluated)) != RAVAC_OK ||
            (*status = repeatability(in, true, f.repeat_max, f.eval_max)) != RAVAC_OK ||
            (*status = oracle_dgrd(in, f.oracle_dgrd, f.oracle_gap)) != RAVAC_OK)
            return PairFigures{};
    }
    f.eval_s = seconds_since(t0);
    if (in.options->match && (*status = match_figures(in, f)) != RAVAC_OK) return PairFigures{};
    return f;
}

// ---- suites --------------------------------------------------------------------------------

struct PairSpec {
    std::string source, target, truth;
};

struct PairRecord {
    PairSpec spec;
    PairFigures fig;
    std::string error; // empty when the pair succeeded
};

struct SuiteResult {
    std::string name, kinds;
    std::vector<PairRecord> pairs;
    std::vector<ShapeRecord> shapes;
    std::vector<std::string> errors; // suite-level problems (unreadable suite file)
    double seconds = 0;
    size_t failed() const
    {
        size_t n = errors.size();
        for (const PairRecord &p : pairs) n += p.error.empty() ? 0 : 1;
        return n;
    }
};

std::vector<std::string> split_tabs(const std::string &line)
{
    std::vector<std::string> out;
    std::string field;
    std::istringstream s(line);
    while (std::getline(s, field, '\t')) out.push_back(field);
    return out;
}

// The first `limit` pairs of a suite file; the error message, empty on success.
std::string read_suite(const std::string &path, size_t limit, std::vector<PairSpec> &pairs)
{
    std::ifstream in(path);
    if (!in) return path + ": cannot read";
    std::string line;
    bool header = false;
    for (size_t number = 1; std::getline(in, line) && pairs.size() < limit; ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> f = split_tabs(line);
        if (!header) {
            if (f != std::vector<std::string>{"source", "target", "truth"})
                return strf("%s: line %zu: expected the header source<TAB>target<TAB>truth",
                            path.c_str(), number);
            header = true;
        } else if (f.size() != 3) {
            return strf("%s: line %zu: expected 3 tab-separated fields", path.c_str(), number);
        } else {
            pairs.push_back({f[0], f[1], f[2]});
        }
    }
    return "";
}

std::string one_line(std::string s)
{
    for (char &c : s)
        if (c == '\t' || c == '\n' || c == '\r') c = ' ';
    return s;
}

PairRecord run_pair(const Options &o, const PairSpec &spec, ShapeCache &cache)
{
    PairRecord r{spec, PairFigures{}, ""};
    const ShapeEntry &source = cache.get(spec.source);
    const ShapeEntry &target = cache.get(spec.target, true);
    if (!source.error.empty() || !target.error.empty()) {
        r.error = !source.error.empty() ? source.error : target.error;
        return r;
    }
    std::vector<uint32_t> truth;
    bool has_truth = spec.truth != "none";
    if (has_truth) {
        r.error = load_truth(o.data, spec.truth, source.shape.get(), target.shape.get(),
                             source.renumbered, target.renumbered,
                             o.tolerance, truth);
        if (!r.error.empty()) return r;
    }
    std::string kind = has_truth ? truth_kind(spec.truth) : "none";
    bool dense_truth = kind != std::string("none") && kind != std::string("pairs");
    PairInput in{source.shape.get(), target.shape.get(), has_truth ? &truth : nullptr,
                 dense_truth, o.tolerance, &o};
    ravac_status status = RAVAC_OK;
    r.fig = evaluate_pair(in, &status);
    if (status != RAVAC_OK)
        r.error = spec.source + " -> " + spec.target + ": " + ravac_status_string(status);
    if (r.fig.oracle_gap > 1e-4)
        fprintf(stderr, "ravac-bench: warning: %s -> %s: ravac_geodesic_error differs from the "
                "own computation by %.3g\n", spec.source.c_str(), spec.target.c_str(),
                r.fig.oracle_gap);
    return r;
}

std::string join_kinds(const std::vector<PairSpec> &pairs)
{
    std::vector<std::string> kinds;
    for (const PairSpec &p : pairs)
        if (std::find(kinds.begin(), kinds.end(), truth_kind(p.truth)) == kinds.end())
            kinds.push_back(truth_kind(p.truth));
    std::string out;
    for (const std::string &k : kinds) out += (out.empty() ? "" : "+") + k;
    if (out.size() > 9) out = "mixed"; // keeps the table column narrow
    return out.empty() ? "-" : out;
}

SuiteResult run_suite(const Options &o, const std::string &name, HookContext &hooks)
{
    Clock::time_point t0 = Clock::now();
    SuiteResult r;
    r.name = name;
    std::vector<PairSpec> specs;
    std::string path = (fs::path(o.data) / "pairs" / (name + ".tsv")).string();
    std::string error = read_suite(path, o.limit, specs);
    if (!error.empty()) r.errors.push_back(error);
    r.kinds = join_kinds(specs);
    ShapeCache cache(o, &hooks);
    for (size_t i = 0; i < specs.size(); ++i) {
        hooks.progress->pair(name, i, specs.size());
        r.pairs.push_back(run_pair(o, specs[i], cache));
    }
    r.shapes = cache.records(name);
    r.seconds = seconds_since(t0);
    return r;
}

// ---- tables --------------------------------------------------------------------------------

template <class T, class R>
void add_aggregates(const std::vector<Column<T>> &columns, const std::vector<R> &records,
                    std::vector<std::string> &cells)
{
    for (const Column<T> &c : columns) {
        std::vector<double> values;
        for (const R &r : records) values.push_back(r.error.empty() ? r.fig.*(c.field) : NAN);
        for (Agg agg : c.table) cells.push_back(cell(c.format, aggregate(values, agg)));
    }
}

template <class T>
void add_headers(const std::vector<Column<T>> &columns, std::vector<std::string> &cells)
{
    for (const Column<T> &c : columns)
        for (Agg agg : c.table) cells.push_back(std::string(c.name) + agg_suffix(agg));
}

std::vector<std::string> table_header()
{
    std::vector<std::string> h = {"suite", "pairs", "failed", "truth"};
    add_headers(kPairColumns, h);
    add_headers(kShapeColumns, h);
    h.push_back("suite_s");
    return h;
}

std::vector<std::string> table_row(const SuiteResult &r)
{
    std::vector<std::string> c = {r.name, std::to_string(r.pairs.size()),
                                  std::to_string(r.failed()), r.kinds};
    add_aggregates(kPairColumns, r.pairs, c);
    add_aggregates(kShapeColumns, r.shapes, c);
    c.push_back(strf("%.1f", r.seconds));
    return c;
}

bool left_aligned(size_t column) { return column == 0 || column == 3; }

std::vector<size_t> column_widths(const std::vector<std::string> &suites)
{
    std::vector<size_t> w;
    for (const std::string &h : table_header()) w.push_back(std::max<size_t>(h.size(), 6));
    for (const std::string &s : suites) w[0] = std::max(w[0], s.size());
    w[3] = std::max<size_t>(w[3], 9);
    return w;
}

void print_row(FILE *out, const std::vector<std::string> &cells, const std::vector<size_t> &widths)
{
    for (size_t i = 0; i < cells.size(); ++i) {
        int w = (int)(i < widths.size() ? widths[i] : 0);
        if (i) fputs("  ", out);
        fprintf(out, left_aligned(i) ? "%-*s" : "%*s", w, cells[i].c_str());
    }
    fputc('\n', out);
}

void print_markdown_row(FILE *out, const std::vector<std::string> &cells)
{
    for (const std::string &c : cells) fprintf(out, "| %s ", c.c_str());
    fputs("|\n", out);
}

std::vector<std::string> failure_lines(const SuiteResult &r)
{
    std::vector<std::string> out = r.errors;
    for (size_t i = 0; i < r.pairs.size(); ++i)
        if (!r.pairs[i].error.empty())
            out.push_back(strf("pair %zu (%s -> %s): ", i + 1, r.pairs[i].spec.source.c_str(),
                               r.pairs[i].spec.target.c_str()) + r.pairs[i].error);
    return out;
}

// Successfully created shapes over all suites, slowest first, each mesh once.
std::vector<ShapeRecord> slowest_shapes(const std::vector<SuiteResult> &results, size_t count)
{
    std::vector<ShapeRecord> all;
    for (const SuiteResult &r : results)
        for (const ShapeRecord &s : r.shapes)
            if (s.error.empty()) all.push_back(s);
    std::stable_sort(all.begin(), all.end(), [](const ShapeRecord &a, const ShapeRecord &b) {
        return a.fig.create_s > b.fig.create_s;
    });
    std::vector<ShapeRecord> out;
    for (const ShapeRecord &s : all) {
        auto same = [&](const ShapeRecord &o) { return o.path == s.path; };
        if (out.size() < count && std::none_of(out.begin(), out.end(), same)) out.push_back(s);
    }
    return out;
}

std::string shape_line(const ShapeRecord &s)
{
    return strf("%8.3f s  %8.0f vertices  %3.0f extremities (%2.0f maxima)  %s", s.fig.create_s,
                s.fig.vertices, s.fig.extremities, s.fig.maxima, s.path.c_str());
}

void print_summary(const std::vector<SuiteResult> &results, const std::vector<size_t> &widths,
                   double total_s)
{
    printf("\nSummary (%zu suites, %.1f s)\n", results.size(), total_s);
    print_row(stdout, table_header(), widths);
    for (const SuiteResult &r : results) print_row(stdout, table_row(r), widths);
    for (const SuiteResult &r : results)
        for (const std::string &f : failure_lines(r))
            printf("FAILED %s: %s\n", r.name.c_str(), f.c_str());
    printf("Slowest shapes (ravac_shape_create):\n");
    for (const ShapeRecord &s : slowest_shapes(results, 5)) printf("  %s\n", shape_line(s).c_str());
}

// ---- TSV and report ------------------------------------------------------------------------

template <class T>
void tsv_header(FILE *out, const char *lead, const std::vector<Column<T>> &columns)
{
    fputs(lead, out);
    for (const Column<T> &c : columns) fprintf(out, "\t%s", c.name);
    fputs("\terror\n", out);
}

template <class T> void tsv_figures(FILE *out, const T &fig, const std::vector<Column<T>> &columns)
{
    for (const Column<T> &c : columns)
        fprintf(out, "\t%s", cell("%.10g", fig.*(c.field), "NaN").c_str());
}

struct TsvFiles {
    FILE *pairs = nullptr, *shapes = nullptr;
    bool open(const std::string &path)
    {
        if (path.empty()) return true;
        pairs = fopen(path.c_str(), "w");
        shapes = fopen((path + ".shapes.tsv").c_str(), "w");
        if (!pairs || !shapes) return false;
        tsv_header(pairs, "suite\tsource\ttarget\ttruth", kPairColumns);
        tsv_header(shapes, "suite\tmesh", kShapeColumns);
        return true;
    }
    void write(const SuiteResult &r)
    {
        if (!pairs) return;
        for (const PairRecord &p : r.pairs) {
            fprintf(pairs, "%s\t%s\t%s\t%s", r.name.c_str(), p.spec.source.c_str(),
                    p.spec.target.c_str(), p.spec.truth.c_str());
            tsv_figures(pairs, p.fig, kPairColumns);
            fprintf(pairs, "\t%s\n", one_line(p.error).c_str());
        }
        for (const ShapeRecord &s : r.shapes) {
            fprintf(shapes, "%s\t%s", r.name.c_str(), s.path.c_str());
            tsv_figures(shapes, s.fig, kShapeColumns);
            fprintf(shapes, "\t%s\n", one_line(s.error).c_str());
        }
        fflush(pairs), fflush(shapes);
    }
    bool close()
    {
        bool ok = !pairs || fclose(pairs) == 0;
        ok = (!shapes || fclose(shapes) == 0) && ok;
        pairs = shapes = nullptr;
        return ok;
    }
};

template <class T>
void report_legend(FILE *out, const std::vector<Column<T>> &columns, const char *over)
{
    for (const Column<T> &c : columns) {
        std::string where = "TSV only.";
        for (size_t i = 0; i < c.table.size(); ++i)
            where = (i ? where + ", " : "Table: ") + agg_name(c.table[i]);
        if (!c.table.empty()) where += std::string(" over the ") + over + ".";
        fprintf(out, "* `%s`: %s. %s\n", c.name, c.help, where.c_str());
    }
}

const char *const kTruthNotes =
    "* `identity`: source and target share vertex ids (same template), truth[i] = i.\n"
    "* `map`: a dense map file, one target vertex per source vertex (-1 = no counterpart). "
    "The tosca-lowres maps are approximate (nearest-vertex composition through the hi-res "
    "poses, error up to ~0.03 of the bounding-box diagonal).\n"
    "* `pairs`: sparse landmarks `a b`. A source vertex takes the image b of its "
    "geodesically nearest landmark a if it lies within tolerance * diameter(source), "
    "otherwise it has no truth; so an image can be off by up to that radius, and only "
    "extremities near a landmark are evaluated (`cover`, `evaluated`).\n"
    "* `none`: no truth; truth figures are `-`.\n"
    "* Figures aggregate over the successful pairs (and created shapes) that have a value; "
    "`-` means none had one.\n";

void report_table(FILE *out, const std::vector<SuiteResult> &results)
{
    std::vector<std::string> header = table_header();
    print_markdown_row(out, header);
    for (size_t i = 0; i < header.size(); ++i) fputs(left_aligned(i) ? "|---" : "|---:", out);
    fputs("|\n", out);
    for (const SuiteResult &r : results) print_markdown_row(out, table_row(r));
}

bool write_report(const Options &o, const std::vector<SuiteResult> &results,
                  const std::string &date, double total_s)
{
    FILE *out = fopen(o.report.c_str(), "w");
    if (!out) return false;
    fprintf(out, "# ravac-bench report\n\n* Command: `%s`\n* Date: %s\n", o.command_line.c_str(),
            date.c_str());
    uint32_t v = ravac_version();
    fprintf(out, "* ravac %u.%u.%u, data `%s`, tolerance %g, sampling scale %g%s, threads %u\n",
            v / 10000, v / 100 % 100, v % 100, o.data.c_str(), o.tolerance, (double)o.scale,
            o.scale == 0 ? " (library default)" : "", o.threads);
    fprintf(out, "* Run time: %.1f s\n\n## Suites\n\n", total_s);
    report_table(out, results);
    fputs("\nColumns: `pairs` pairs run, `failed` failed pairs, `truth` truth kinds, `suite_s` "
          "wall seconds of the suite; column suffixes `.min`, `.max`, `.med` name the aggregate "
          "(none = mean).\n\n", out);
    report_legend(out, kPairColumns, "pairs");
    report_legend(out, kShapeColumns, "shapes of the suite");
    fprintf(out, "\n## Truth kinds\n\n%s\n## Failures\n\n", kTruthNotes);
    size_t failures = 0;
    for (const SuiteResult &r : results)
        for (const std::string &f : failure_lines(r)) {
            fprintf(out, "* %s: %s\n", r.name.c_str(), f.c_str());
            ++failures;
        }
    if (!failures) fputs("None.\n", out);
    fputs("\n## Slowest shapes\n\n", out);
    for (const ShapeRecord &s : slowest_shapes(results, 10))
        fprintf(out, "    %s\n", shape_line(s).c_str());
    return fclose(out) == 0;
}

// ---- main ------------------------------------------------------------------------------

std::vector<std::string> suite_files(const fs::path &dir)
{
    std::vector<std::string> out;
    std::error_code ec;
    for (const fs::directory_entry &e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".tsv") out.push_back(e.path().stem().string());
    std::sort(out.begin(), out.end());
    return out;
}

// The suites to run; false (error set) if a requested one does not exist.
bool select_suites(const Options &o, const fs::path &dir, std::vector<std::string> &out,
                   std::string &error)
{
    std::vector<std::string> files = suite_files(dir);
    if (o.all) out = files;
    else if (o.suites.empty()) out.assign(std::begin(kDefaultSuites), std::end(kDefaultSuites));
    else out = o.suites;
    for (const std::string &s : o.all ? std::vector<std::string>{} : o.suites) {
        if (std::find(files.begin(), files.end(), s) == files.end()) {
            error = "no suite '" + s + "' in " + dir.string() + " (see the *.tsv files there)";
            return false;
        }
    }
    return true;
}

std::string utc_date()
{
    std::time_t now = std::time(nullptr);
    char buffer[64];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    return buffer;
}

int run(const Options &o, const std::vector<std::string> &suites)
{
    Clock::time_point t0 = Clock::now();
    std::string date = utc_date();
    TsvFiles tsv;
    if (!tsv.open(o.tsv)) {
        fprintf(stderr, "ravac-bench: cannot write %s or %s.shapes.tsv\n", o.tsv.c_str(),
                o.tsv.c_str());
        return 2;
    }
    Progress progress(!o.quiet && isatty(fileno(stderr)));
    HookContext hooks{o.threads, &progress};
    std::vector<size_t> widths = column_widths(suites);
    std::vector<SuiteResult> results;
    print_row(stdout, table_header(), widths);
    fflush(stdout);
    for (const std::string &name : suites) {
        results.push_back(run_suite(o, name, hooks));
        progress.clear();
        print_row(stdout, table_row(results.back()), widths);
        for (const std::string &f : failure_lines(results.back()))
            printf("    FAILED %s\n", f.c_str());
        fflush(stdout);
        tsv.write(results.back());
    }
    double total_s = seconds_since(t0);
    print_summary(results, widths, total_s);
    bool failed = !tsv.close();
    if (!o.report.empty() && !write_report(o, results, date, total_s)) {
        fprintf(stderr, "ravac-bench: cannot write %s\n", o.report.c_str());
        failed = true;
    }
    for (const SuiteResult &r : results) failed = failed || r.failed() > 0;
    return failed ? 1 : 0;
}

} // namespace

int main(int argc, char **argv)
{
    Options o;
    std::string error;
    if (!parse_args(argc, argv, o, error)) {
        fprintf(stderr, "ravac-bench: %s\n%s", error.c_str(), kUsage);
        return 2;
    }
    if (o.help) return fputs(kUsage, stdout), 0;
    fs::path dir = fs::path(o.data) / "pairs";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        printf("ravac-bench: no evaluation data: %s is not a directory (the corpus is optional; "
               "use --data DIR to point at it). Nothing to do.\n", dir.string().c_str());
        return 0;
    }
    std::vector<std::string> suites;
    if (!select_suites(o, dir, suites, error)) {
        fprintf(stderr, "ravac-bench: %s\n%s", error.c_str(), kUsage);
        return 2;
    }
    return run(o, suites);
}
