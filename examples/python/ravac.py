"""ravac.py - a ctypes binding of the ravac C API (libravac.so), standard library only.

    import ravac
    src = ravac.Shape(positions, indices)     # flat lists: x0 y0 z0 x1 ..., a0 b0 c0 a1 ...
    tgt = ravac.Shape(positions2, indices2, sampling_scale=15)
    c = ravac.match(src, tgt)
    for p in c.extremities(): print(p.source, p.target, p.confidence)
    vmap = c.vertex_map()                     # list: target vertex or None per source vertex

The library is found through the RAVAC_LIBRARY environment variable (a path), else
build/libravac.so of this repository, else the system's libravac (ctypes.util.find_library).
Build it with `make shared`. Errors raise ravac.Error, whose .status is the C status.
Only the C API is called: no algorithm lives here.
"""
import ctypes
import ctypes.util
import os

__all__ = ["Error", "Shape", "Correspondence", "match", "load_obj", "NO_MATCH",
           "NO_DENSE", "NO_FULL_MAP", "ABLATE_VOTING", "ABLATE_PRUNING", "ABLATE_RANKING",
           "library_version"]

NO_MATCH = 0xFFFFFFFF
# ravac_match_options.flags
NO_DENSE, NO_FULL_MAP, ABLATE_VOTING = 0x01, 0x02, 0x04
ABLATE_PRUNING, ABLATE_RANKING, VOTE_SUM, INTRINSIC_ONLY, DENSE_MEAN = 0x08, 0x10, 0x20, 0x40, 0x80
HANDEDNESS, NUMBERING_FREE, KEEP_CUT_TIPS, SAMPLE_VOTES = 0x100, 0x200, 0x400, 0x800


def _find_library():
    path = os.environ.get("RAVAC_LIBRARY")
    if path:
        return path
    here = os.path.dirname(os.path.abspath(__file__))
    local = os.path.join(here, "..", "..", "build", "libravac.so")
    if os.path.exists(local):
        return local
    found = ctypes.util.find_library("ravac")
    if found:
        return found
    raise OSError("libravac not found: set RAVAC_LIBRARY or run `make shared`")


_lib = ctypes.CDLL(_find_library())

# ---- the C structs, field for field as in ravac.h ------------------------------------------
_c_size = ctypes.c_size_t
_allocate_fn = ctypes.CFUNCTYPE(ctypes.c_void_p, _c_size, ctypes.c_void_p)
_deallocate_fn = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
_progress_fn = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_float, ctypes.c_char_p, ctypes.c_void_p)
_body_fn = ctypes.CFUNCTYPE(None, _c_size, ctypes.c_void_p)
_parallel_for_fn = ctypes.CFUNCTYPE(None, _c_size, _body_fn, ctypes.c_void_p, ctypes.c_void_p)


class _Allocator(ctypes.Structure):
    _fields_ = [("allocate", _allocate_fn), ("deallocate", _deallocate_fn),
                ("user", ctypes.c_void_p)]


class _Hooks(ctypes.Structure):
    _fields_ = [("allocator", _Allocator), ("progress", _progress_fn),
                ("parallel_for", _parallel_for_fn), ("user", ctypes.c_void_p)]


class _MeshDesc(ctypes.Structure):
    _fields_ = [("positions", ctypes.POINTER(ctypes.c_float)), ("vertex_count", _c_size),
                ("position_stride", _c_size), ("indices", ctypes.POINTER(ctypes.c_uint32)),
                ("triangle_count", _c_size)]


class _ShapeOptions(ctypes.Structure):
    _fields_ = [("sampling_scale", ctypes.c_float), ("smoothing_iterations", ctypes.c_int),
                ("base_vertex_count", ctypes.c_int), ("geodesic_graph", ctypes.c_int),
                ("extremum_radius", ctypes.c_float), ("minima", ctypes.c_int),
                ("hooks", _Hooks)]


class _MatchOptions(ctypes.Structure):
    _fields_ = [("generator_threshold", ctypes.c_float), ("max_tuple", ctypes.c_int),
                ("region_area_ratio", ctypes.c_float), ("dense_radius_factor", ctypes.c_float),
                ("confidence_jump", ctypes.c_float), ("outlier_jump", ctypes.c_float),
                ("max_generators", _c_size), ("max_maps_per_triplet", _c_size),
                ("vote_scale", ctypes.c_float), ("vote_prior", ctypes.c_float),
                ("flip_tolerance", ctypes.c_float), ("flags", ctypes.c_uint),
                ("hooks", _Hooks)]


class Pair(ctypes.Structure):
    """A pair of corresponding vertices (ravac_pair)."""
    _fields_ = [("source", ctypes.c_uint32), ("target", ctypes.c_uint32),
                ("confidence", ctypes.c_float)]

    def __repr__(self):
        return "Pair(%d, %d, %.3f)" % (self.source, self.target, self.confidence)


class Extremity(ctypes.Structure):
    """A shape extremity (ravac_extremity)."""
    _fields_ = [("vertex", ctypes.c_uint32), ("integral_geodesic", ctypes.c_float),
                ("is_maximum", ctypes.c_int)]


class _Stats(ctypes.Structure):
    _fields_ = [(name, _c_size) for name in (
        "source_extremities", "target_extremities")] + [("generators", _c_size * 6)] + [
        (name, _c_size) for name in (
            "qualified_pairs", "maps_voted", "maps_discarded", "maps_mirrored",
            "combining_rounds", "dense_source_samples", "dense_target_samples",
            "dense_triplets", "dense_pairs", "mapped_vertices", "peak_bytes")]
# (every field of ravac_match_stats, in order: the C call writes the whole struct)


def _declare(name, restype, *argtypes):
    f = getattr(_lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


_P = ctypes.c_void_p
_version = _declare("ravac_version", ctypes.c_uint32)
_status_string = _declare("ravac_status_string", ctypes.c_char_p, ctypes.c_int)
_shape_create = _declare("ravac_shape_create", ctypes.c_int, ctypes.POINTER(_MeshDesc),
                         ctypes.POINTER(_ShapeOptions), ctypes.POINTER(_P))
_shape_destroy = _declare("ravac_shape_destroy", None, _P)
_shape_vertex_count = _declare("ravac_shape_vertex_count", _c_size, _P)
_shape_diameter = _declare("ravac_shape_diameter", ctypes.c_float, _P)
_shape_extremity_count = _declare("ravac_shape_extremity_count", _c_size, _P)
_shape_extremities = _declare("ravac_shape_extremities", ctypes.POINTER(Extremity), _P)
_shape_geodesics = _declare("ravac_shape_geodesics", ctypes.c_int, _P,
                            ctypes.POINTER(ctypes.c_uint32), _c_size,
                            ctypes.POINTER(ctypes.c_float))
_match = _declare("ravac_match", ctypes.c_int, _P, _P, ctypes.POINTER(_MatchOptions),
                  ctypes.POINTER(_P))
_corr_destroy = _declare("ravac_correspondence_destroy", None, _P)
_extremity_count = _declare("ravac_correspondence_extremity_count", _c_size, _P)
_extremities = _declare("ravac_correspondence_extremities", ctypes.POINTER(Pair), _P)
_dense_count = _declare("ravac_correspondence_dense_count", _c_size, _P)
_dense = _declare("ravac_correspondence_dense", ctypes.POINTER(Pair), _P)
_vertex_map = _declare("ravac_correspondence_vertex_map", ctypes.POINTER(ctypes.c_uint32), _P)
_stats = _declare("ravac_correspondence_stats", ctypes.c_int, _P, ctypes.POINTER(_Stats))
_geodesic_error = _declare("ravac_geodesic_error", ctypes.c_int, _P, ctypes.POINTER(Pair),
                           _c_size, ctypes.POINTER(ctypes.c_uint32),
                           ctypes.POINTER(ctypes.c_double), ctypes.POINTER(_c_size))


def library_version():
    """(major, minor, patch) of the loaded library."""
    v = _version()
    return (v // 10000, v // 100 % 100, v % 100)


class Error(RuntimeError):
    """A ravac call failed; .status is the ravac_status value."""

    def __init__(self, status, what):
        self.status = status
        RuntimeError.__init__(self, "%s: %s" % (what, _status_string(status).decode()))


def _check(status, what):
    if status != 0:
        raise Error(status, what)


def _progress_hook(progress):
    """A C progress callback calling progress(fraction, stage) -> True to cancel."""
    if progress is None:
        return _progress_fn()
    return _progress_fn(lambda f, stage, user: 1 if progress(f, stage.decode()) else 0)


def _options(struct, what, options, progress):
    """A ravac_*_options struct from keyword options, and its progress callback (to keep
    alive during the call)."""
    o = struct()
    for key, value in options.items():
        if not hasattr(o, key) or key == "hooks":
            raise TypeError("unknown %s option %r" % (what, key))
        setattr(o, key, value)
    keep = _progress_hook(progress)
    o.hooks.progress = keep
    return o, keep


class Shape:
    """ravac_shape: a mesh analysed once (extremities, geodesic graph), matched many times.

    positions: 3 floats per vertex; indices: 3 vertex indices per triangle (flat sequences).
    Keyword options are the fields of ravac_shape_options (0 = the library default);
    progress(fraction, stage) may return True to cancel."""

    def __init__(self, positions, indices, progress=None, **options):
        if len(positions) % 3 or len(indices) % 3:
            raise ValueError("positions and indices must hold 3 values per vertex / triangle")
        self._handle = None
        pos = (ctypes.c_float * len(positions))(*positions)
        idx = (ctypes.c_uint32 * len(indices))(*indices)
        desc = _MeshDesc(pos, len(positions) // 3, 0, idx, len(indices) // 3)
        o, keep = _options(_ShapeOptions, "shape", options, progress)
        handle = _P()
        _check(_shape_create(ctypes.byref(desc), ctypes.byref(o), ctypes.byref(handle)),
               "ravac_shape_create")
        self._handle = handle

    def __del__(self):
        if getattr(self, "_handle", None):
            _shape_destroy(self._handle)
            self._handle = None

    @property
    def vertex_count(self):
        return _shape_vertex_count(self._handle)

    @property
    def diameter(self):
        return _shape_diameter(self._handle)

    def extremities(self):
        n = _shape_extremity_count(self._handle)
        p = _shape_extremities(self._handle)
        return [p[i] for i in range(n)]

    def geodesics(self, sources):
        """Geodesic distances from the nearest of the source vertices to every vertex."""
        src = (ctypes.c_uint32 * len(sources))(*sources)
        out = (ctypes.c_float * self.vertex_count)()
        _check(_shape_geodesics(self._handle, src, len(sources), out), "ravac_shape_geodesics")
        return list(out)

    def geodesic_error(self, pairs, truth):
        """D_grd (eq. 6) of pairs onto this shape, truth[source] = target or NO_MATCH;
        returns (mean error, pairs evaluated)."""
        arr = (Pair * len(pairs))(*[Pair(p.source, p.target, p.confidence) for p in pairs])
        t = (ctypes.c_uint32 * len(truth))(*truth)
        mean, used = ctypes.c_double(), _c_size()
        _check(_geodesic_error(self._handle, arr, len(pairs), t, ctypes.byref(mean),
                               ctypes.byref(used)), "ravac_geodesic_error")
        return mean.value, used.value


class Correspondence:
    """ravac_correspondence: the result of match()."""

    def __init__(self, handle, source_vertices):
        self._handle = handle
        self._source_vertices = source_vertices

    def __del__(self):
        if getattr(self, "_handle", None):
            _corr_destroy(self._handle)
            self._handle = None

    def _pairs(self, count, pairs):
        n, p = count(self._handle), pairs(self._handle)
        return [Pair(p[i].source, p[i].target, p[i].confidence) for i in range(n)]

    def extremities(self):
        """The one-to-one partial map between extremities, most confident first."""
        return self._pairs(_extremity_count, _extremities)

    def dense(self):
        """The dense map of section 7 (empty with NO_DENSE)."""
        return self._pairs(_dense_count, _dense)

    def vertex_map(self):
        """Per source vertex its target vertex, or None (no counterpart); None with
        NO_FULL_MAP."""
        m = _vertex_map(self._handle)
        if not m:
            return None
        return [None if m[i] == NO_MATCH else m[i] for i in range(self._source_vertices)]

    def stats(self):
        s = _Stats()
        _check(_stats(self._handle, ctypes.byref(s)), "ravac_correspondence_stats")
        return {name: (list(getattr(s, name)) if name == "generators" else getattr(s, name))
                for name, _ in _Stats._fields_}


def match(source, target, progress=None, **options):
    """Matches two Shapes (ravac_match). Keyword options are the fields of
    ravac_match_options (flags: NO_DENSE, NO_FULL_MAP, ABLATE_* ...)."""
    o, keep = _options(_MatchOptions, "match", options, progress)
    handle = _P()
    _check(_match(source._handle, target._handle, ctypes.byref(o), ctypes.byref(handle)),
           "ravac_match")
    return Correspondence(handle, source.vertex_count)


def load_obj(path):
    """(positions, indices) of a Wavefront OBJ: v lines and f lines (polygons fanned;
    v/vt/vn and negative indices understood). Raises ValueError on a bad line."""
    positions, indices = [], []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            try:
                if fields[0] == "v":
                    positions.extend(float(x) for x in fields[1:4])
                elif fields[0] == "f":
                    n = len(positions) // 3
                    face = []
                    for token in fields[1:]:
                        i = int(token.split("/")[0])
                        face.append(i - 1 if i > 0 else n + i)
                    for k in range(1, len(face) - 1):
                        indices.extend((face[0], face[k], face[k + 1]))
            except ValueError:
                raise ValueError("%s: line %d: cannot read %r" % (path, number, line.strip()))
    return positions, indices
