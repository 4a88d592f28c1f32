// ravac.hpp - a thin RAII C++17 layer over the C API of ravac.h (no algorithm code).
//
//     #include "ravac.hpp"        // the implementation still lives in one C or C++ file:
//                                 // #define RAVAC_IMPLEMENTATION before including ravac.h
//     ravac::Shape a = ravac::Shape::create(mesh);           // throws ravac::Error
//     ravac::Shape b = ravac::Shape::create(other);
//     ravac::Correspondence c = ravac::match(a, b);
//     for (const ravac_pair &p : c.extremities()) ...
//
// Every throwing function has a non-throwing twin that returns a ravac_status and fills an
// output argument (Shape::try_create, try_match). Options are plain C++ structs whose fields
// default to the library's zero ("the default") and map one to one onto the C structs;
// progress and parallel_for take any callable. MIT licence, as ravac.h.
#ifndef RAVAC_HPP
#define RAVAC_HPP

#include "ravac.h"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ravac {

// A failed call: the status, and its sentence as what().
class Error : public std::runtime_error {
public:
    explicit Error(ravac_status status)
        : std::runtime_error(ravac_status_string(status)), status_(status) {}
    ravac_status status() const noexcept { return status_; }

private:
    ravac_status status_;
};

inline void check(ravac_status status)
{
    if (status != RAVAC_OK) throw Error(status);
}

// A light view over an array the library owns (valid while its owner lives).
template <class T> class View {
public:
    View(const T *data, std::size_t size) : data_(data), size_(size) {}
    const T *begin() const { return data_; }
    const T *end() const { return data_ + size_; }
    const T &operator[](std::size_t i) const { return data_[i]; }
    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    const T *data() const { return data_; }

private:
    const T *data_;
    std::size_t size_;
};

// Progress (fraction, stage) -> true to cancel; parallel_for (count, body(index)).
using ProgressFn = std::function<bool(float, const char *)>;
using ParallelForFn = std::function<void(std::size_t, const std::function<void(std::size_t)> &)>;

// The hooks of an options struct, with callables instead of C function pointers.
struct Hooks {
    ravac_allocator allocator{};
    ProgressFn progress;
    ParallelForFn parallel_for;
};

namespace detail {

inline int progress_trampoline(float fraction, const char *stage, void *user)
{
    const Hooks *h = static_cast<const Hooks *>(user);
    return h->progress && h->progress(fraction, stage) ? 1 : 0;
}

inline void parallel_for_trampoline(std::size_t count, void (*body)(std::size_t, void *),
                                    void *context, void *user)
{
    const Hooks *h = static_cast<const Hooks *>(user);
    h->parallel_for(count, [body, context](std::size_t i) { body(i, context); });
}

// The C hooks for h (h must outlive the call they are used in).
inline ravac_hooks to_c(const Hooks &h)
{
    ravac_hooks c{};
    c.allocator = h.allocator;
    c.user = const_cast<Hooks *>(&h);
    if (h.progress) c.progress = progress_trampoline;
    if (h.parallel_for) c.parallel_for = parallel_for_trampoline;
    return c;
}

} // namespace detail

// A parallel_for on std::thread workers (threads = 0: the hardware's count).
inline ParallelForFn thread_parallel_for(unsigned threads = 0)
{
    return [threads](std::size_t count, const std::function<void(std::size_t)> &body) {
        unsigned n = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
        std::vector<std::thread> workers;
        std::atomic<std::size_t> next{0};
        auto work = [&] {
            for (std::size_t i; (i = next.fetch_add(1)) < count;) body(i);
        };
        for (unsigned t = 1; t < n && t < count; ++t) workers.emplace_back(work);
        work();
        for (std::thread &w : workers) w.join();
    };
}

// ravac_shape_options, field for field.
struct ShapeOptions {
    float sampling_scale = 0.0f;
    int smoothing_iterations = 0;
    int base_vertex_count = 0;
    int geodesic_graph = 0;
    float extremum_radius = 0.0f;
    int minima = 0;
    Hooks hooks;

    ravac_shape_options to_c() const
    {
        ravac_shape_options o{};
        o.sampling_scale = sampling_scale;
        o.smoothing_iterations = smoothing_iterations;
        o.base_vertex_count = base_vertex_count;
        o.geodesic_graph = geodesic_graph;
        o.extremum_radius = extremum_radius;
        o.minima = minima;
        o.hooks = detail::to_c(hooks);
        return o;
    }
};

// ravac_match_options, field for field.
struct MatchOptions {
    float generator_threshold = 0.0f;
    int max_tuple = 0;
    float region_area_ratio = 0.0f;
    float dense_radius_factor = 0.0f;
    float confidence_jump = 0.0f;
    float outlier_jump = 0.0f;
    std::size_t max_generators = 0;
    std::size_t max_maps_per_triplet = 0;
    float vote_scale = 0.0f;
    float vote_prior = 0.0f;
    float flip_tolerance = 0.0f;
    unsigned flags = 0;
    Hooks hooks;

    ravac_match_options to_c() const
    {
        ravac_match_options o{};
        o.generator_threshold = generator_threshold;
        o.max_tuple = max_tuple;
        o.region_area_ratio = region_area_ratio;
        o.dense_radius_factor = dense_radius_factor;
        o.confidence_jump = confidence_jump;
        o.outlier_jump = outlier_jump;
        o.max_generators = max_generators;
        o.max_maps_per_triplet = max_maps_per_triplet;
        o.vote_scale = vote_scale;
        o.vote_prior = vote_prior;
        o.flip_tolerance = flip_tolerance;
        o.flags = flags;
        o.hooks = detail::to_c(hooks);
        return o;
    }
};

// A move-only shape.
class Shape {
public:
    Shape() = default;
    static ravac_status try_create(const ravac_mesh_desc &mesh, const ShapeOptions &options,
                                   Shape &out)
    {
        ravac_shape_options o = options.to_c();
        ravac_shape *s = nullptr;
        ravac_status status = ravac_shape_create(&mesh, &o, &s);
        if (status == RAVAC_OK) out.handle_.reset(s);
        return status;
    }
    static Shape create(const ravac_mesh_desc &mesh, const ShapeOptions &options = ShapeOptions())
    {
        Shape s;
        check(try_create(mesh, options, s));
        return s;
    }
    const ravac_shape *get() const { return handle_.get(); }
    explicit operator bool() const { return handle_ != nullptr; }
    std::size_t vertex_count() const { return ravac_shape_vertex_count(get()); }
    float diameter() const { return ravac_shape_diameter(get()); }
    View<ravac_extremity> extremities() const
    {
        return View<ravac_extremity>(ravac_shape_extremities(get()), ravac_shape_extremity_count(get()));
    }
    std::vector<float> geodesics(const std::vector<uint32_t> &sources) const
    {
        std::vector<float> d(vertex_count());
        check(ravac_shape_geodesics(get(), sources.data(), sources.size(), d.data()));
        return d;
    }

private:
    struct Deleter {
        void operator()(ravac_shape *s) const { ravac_shape_destroy(s); }
    };
    std::unique_ptr<ravac_shape, Deleter> handle_;
};

// A move-only match result.
class Correspondence {
public:
    Correspondence() = default;
    const ravac_correspondence *get() const { return handle_.get(); }
    explicit operator bool() const { return handle_ != nullptr; }
    View<ravac_pair> extremities() const
    {
        return View<ravac_pair>(ravac_correspondence_extremities(get()),
                                ravac_correspondence_extremity_count(get()));
    }
    /* The dense map of section 7 (empty with RAVAC_NO_DENSE). */
    View<ravac_pair> dense() const
    {
        return View<ravac_pair>(ravac_correspondence_dense(get()), ravac_correspondence_dense_count(get()));
    }
    /* Target vertex of every source vertex or RAVAC_NO_MATCH (one entry per source vertex);
       empty with RAVAC_NO_FULL_MAP. */
    View<uint32_t> vertex_map() const
    {
        const uint32_t *m = ravac_correspondence_vertex_map(get());
        return View<uint32_t>(m, m ? source_vertices_ : 0);
    }
    ravac_match_stats stats() const
    {
        ravac_match_stats s{};
        check(ravac_correspondence_stats(get(), &s));
        return s;
    }

private:
    friend ravac_status try_match(const Shape &, const Shape &, const MatchOptions &, Correspondence &);
    struct Deleter {
        void operator()(ravac_correspondence *c) const { ravac_correspondence_destroy(c); }
    };
    std::unique_ptr<ravac_correspondence, Deleter> handle_;
    std::size_t source_vertices_ = 0;
};

inline ravac_status try_match(const Shape &source, const Shape &target, const MatchOptions &options,
                              Correspondence &out)
{
    ravac_match_options o = options.to_c();
    ravac_correspondence *c = nullptr;
    ravac_status status = ravac_match(source.get(), target.get(), &o, &c);
    if (status == RAVAC_OK) {
        out.handle_.reset(c);
        out.source_vertices_ = ravac_shape_vertex_count(source.get());
    }
    return status;
}

inline Correspondence match(const Shape &source, const Shape &target,
                            const MatchOptions &options = MatchOptions())
{
    Correspondence c;
    check(try_match(source, target, options, c));
    return c;
}

} // namespace ravac

#endif // RAVAC_HPP
