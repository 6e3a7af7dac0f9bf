"""Terrainfo from Python (docs/python.md).

The visibility channel between viewpoints and the triangles of a terrain (a DEM or a mesh), and
its information measures, computed by the same application-layer functions as the command line
``terrainfo``: the same inputs and options give the same numbers, bit for bit.

    import terrainfo
    dem = terrainfo.load_dem("samples/jacksboro_fault_dem.tif")
    result = terrainfo.channel(dem, views="hemisphere:162", keep_channel=True)
    i2 = result.polygonal["i2"]                  # NumPy, one value per triangle
    a = result.channel.to_csr()                  # scipy.sparse.csr_matrix, views x triangles
    best = terrainfo.best_views(result.channel, max_views=10)

Errors in the input raise InputError (a ValueError; FieldError for one option, naming the
keyword) or IoError (an OSError), with the command line's one-line message. Long calls release
the GIL; Ctrl-C (KeyboardInterrupt) stops them cleanly, leaving no output folder behind.
"""

from ._terrainfo import (  # noqa: F401  (the extension: src/app through pybind11)
    Channel,
    ChannelResult,
    Error,
    FieldError,
    InputError,
    IoError,
    Terrain,
    ViewSet,
    __version__,
    equalize_image,
    grey,
    load_dem,
    load_mesh,
    load_views,
    read_channel,
    write_frame_json,
    write_geotiff,
    write_grey_png,
    write_ply,
    write_views,
    write_vtp,
)
from . import _terrainfo

__all__ = [
    "Channel", "ChannelResult", "Error", "FieldError", "InputError", "IoError", "Terrain",
    "ViewSet", "best_views", "bestviews", "blend", "channel", "enhance", "equalize_image", "grey",
    "load", "load_dem", "load_mesh", "load_views", "read_channel", "write_frame_json",
    "write_geotiff", "write_grey_png", "write_ply", "write_views", "write_vtp",
]

_MESH_SUFFIXES = (".obj", ".ply", ".vtp")


def load(path, **options):
    """A DEM or a mesh by its file name: .obj, .ply and .vtp are meshes (load_mesh), anything
    else a DEM raster (load_dem). Keywords go to that function."""
    if str(path).lower().endswith(_MESH_SUFFIXES):
        return load_mesh(str(path), **options)
    return load_dem(str(path), **options)


def _terrain(terrain):
    if isinstance(terrain, Terrain):
        return terrain
    if isinstance(terrain, (str, bytes)) or hasattr(terrain, "__fspath__"):
        import os
        return load(os.fsdecode(terrain))
    raise TypeError("terrain: expected a terrainfo.Terrain (load_dem, load_mesh) or a file name, "
                    "got %s" % type(terrain).__name__)


def _path(value, name):
    if value is None:
        return ""
    import os
    if isinstance(value, (str, bytes)) or hasattr(value, "__fspath__"):
        return os.fsdecode(value)
    raise TypeError("%s: expected a path, got %s" % (name, type(value).__name__))


def _channel_args(views, resolution_px, image_size, cull, area, engine, alpha, distance_factor,
                  near_m, threads, store_mb, keep_channel=False, polygonal_from=None,
                  texture=None, out=None, quiet=True):
    a = _terrainfo._ChannelArgs()
    a.views = _path(views, "views")
    a.resolution_px = resolution_px
    a.image_size = image_size
    a.cull = cull
    a.area = area
    a.engine = engine
    a.alpha = alpha
    a.distance_factor = distance_factor
    a.near_m = near_m
    a.threads = threads
    a.store_mb = store_mb
    a.keep_channel = keep_channel
    a.polygonal_from = _path(polygonal_from, "polygonal_from")
    a.texture = _path(texture, "texture")
    a.out = _path(out, "out")
    a.quiet = quiet
    return a


def channel(terrain, views="hemisphere:642", *, resolution_px=-1, image_size="", cull="back",
            area="analytic", engine="auto", alpha=0.6, distance_factor=3.0, near_m=1e-3,
            threads=0, store_mb=-1, keep_channel=False, polygonal_from=None, texture=None,
            measure_agreement=True, out=None, progress=None, quiet=True):
    """The visibility channel of a terrain and its measures: ``terrainfo channel`` in-process.

    terrain: a Terrain (load_dem, load_mesh) or a file name (load).
    views: sphere:N, hemisphere:N, cap:..., or [FORMAT:]FILE of camera poses (docs/viewsets.md).
    resolution_px (-1: 640 for generated sets, 1024 for photos; 0: each photo's size),
    image_size (Bundler: WIDTHxHEIGHT), cull (back, none), area (analytic, pixels,
    supersample:K), engine (auto, raster, embree, osmesa), alpha (Tsallis index),
    distance_factor, near_m, threads (0: every core), store_mb (-1: a quarter of the RAM),
    polygonal_from, texture: the options of the command line (docs/cli.md), same meaning and
    defaults. measure_agreement=False: --no-measure-agreement (no summary["measured_agreement"]).
    keep_channel: also keep the channel itself (result.channel, a Channel; with out,
    out/channel.tfc too). out: a folder to write the command line's outputs into (None: nothing
    is written). progress: a callable progress(views_done, views_total) called from this thread
    during pass 1. quiet=False prints the command line's notes and progress on stderr.

    Returns a ChannelResult: .polygonal and .viewpoints (dicts of NumPy arrays), .summary (dict),
    .views (ViewSet), .channel (Channel or None).
    """
    t = _terrain(terrain)
    args = _channel_args(views, resolution_px, image_size, cull, area, engine, alpha,
                         distance_factor, near_m, threads, store_mb, keep_channel,
                         polygonal_from, texture, out, quiet)
    args.measure_agreement = measure_agreement
    if progress is not None and not callable(progress):
        raise TypeError("progress: expected a callable progress(done, total)")
    return _terrainfo._channel(t, args, progress)


def best_views(channel, max_views=10, *, score="vq1", criterion="quality:0.5",
               coverage_target=0.9, threads=0):
    """The N best views of a channel (docs/method.md §7), as ``terrainfo bestviews`` selects them.

    channel: a Channel (ChannelResult.channel, read_channel), a ChannelResult computed with
    keep_channel=True, or the path of a channel.tfc (or of its folder).
    score: vq1, vq2 or vq3; criterion: any or quality:T; coverage_target in (0, 1].
    Returns a dict: views, names, gain, cumulative_gain, coverage, newly_covered (one entry per
    selected view, in order), covered, best_view, best_quality (per triangle), initial_coverage,
    total_importance, stop_reason.
    """
    return _terrainfo.best_views(_as_channel(channel), max_views, score, criterion,
                                 coverage_target, threads)


def _as_channel(channel):
    if isinstance(channel, Channel):
        return channel
    if isinstance(channel, ChannelResult):
        if channel.channel is None:
            raise InputError("channel: the result holds no channel; compute it with "
                             "keep_channel=True")
        return channel.channel
    return read_channel(_path(channel, "channel"))


def bestviews(channel=None, out=None, *, compare=(), score="vq1", criterion="quality:0.5",
              max_views=10, coverage_target=0.9, candidates=None, chapter5=False, tour_stop=-1.0,
              threads=0, terrain=None):
    """``terrainfo bestviews`` as a whole job: writes the folder out (bestviews.csv, plots,
    assignment.ply, uncovered.ply, coverage.tif, footprints, renders, summary.json) and returns
    summary.json as a dict. channel: a channel folder, its channel.tfc, or a ChannelResult
    written to a folder with keep_channel=True; or compare=(A, B) two such folders. candidates:
    candidate viewpoints to plan with; chapter5, tour_stop: the chapter-5 selections;
    terrain: the terrain when it is no longer where the channel file says."""
    if isinstance(channel, ChannelResult):
        if not channel.out:
            raise InputError("channel: the result was not written to a folder; compute it with "
                             "out=DIR and keep_channel=True")
        channel = channel.out
    return _terrainfo._bestviews(_path(channel, "channel"),
                                 [_path(c, "compare") for c in compare], score, criterion,
                                 max_views, coverage_target, _path(candidates, "candidates"),
                                 chapter5, tour_stop, threads,
                                 None if terrain is None else _terrain(terrain),
                                 _path(out, "out"))


def enhance(channel, out, *, views=None, texture=None, measure="i2", power=4.0, weight=1.0,
            opacity=1.0, mode="grey", interpolation="vertex", clip=0.001, obscurance_rays=64,
            obscurance_distance=0.25, texture_size=8192, obj_up="z", resolution_px=-1,
            image_size="", cull="back", area="analytic", engine="auto", alpha=0.6,
            distance_factor=3.0, near_m=1e-3, threads=0, store_mb=-1, progress=None):
    """``terrainfo enhance``: a measure blended into the model's textures, written to the folder
    out (enhanced.obj/.mtl, .ply, .glb, textures, frame.json; for a DEM with an orthophoto
    orthophoto_enhanced.tif). Returns summary.json as a dict.

    channel: a channel output folder (or a ChannelResult written with out=DIR), or a Terrain /
    file name, for which the channel job runs first (views and the channel options then apply)
    into out/channel. texture: an orthophoto draped on a DEM. measure: i1, i2, i3, i1_tsallis,
    i2_tsallis or obscurance; mode: grey, thermal, multiply, overlay, softlight, luminosity,
    equalize; the other options as on the command line (docs/enhance.md).
    """
    terrain = None
    folder = ""
    if isinstance(channel, ChannelResult):
        if not channel.out:
            raise InputError("channel: the result was not written to a folder; compute it with "
                             "out=DIR (or pass the terrain and views)")
        folder = channel.out
    elif isinstance(channel, Terrain):
        terrain = channel
    else:
        folder = _path(channel, "channel")
    job = _channel_args(views or "", resolution_px, image_size, cull, area, engine, alpha,
                        distance_factor, near_m, threads, store_mb)
    return _terrainfo._enhance(folder, terrain, job, _path(texture, "texture"), measure, power,
                               weight, opacity, mode, interpolation, clip, obscurance_rays,
                               obscurance_distance, texture_size, obj_up, _path(out, "out"),
                               progress)


def blend(colors, grey, *, mode="grey", weight=1.0, opacity=1.0, mean_grey=None):
    """Blends display greys into colours as enhance does (texture/blend.h, docs/method.md §6).

    colors: (..., 3) uint8 sRGB (the result is uint8 sRGB; decoded, blended in linear RGB and
    encoded back) or floating-point linear RGB in [0, 1] (the result is float64). grey: g in
    [0, 1], one per colour (broadcast to colors' shape without its last axis; see grey()).
    mode: grey, thermal, multiply, overlay, softlight or luminosity (equalize: equalize_image).
    mean_grey: L of the grey mode (None: the mean of grey).
    """
    import numpy as np
    colors = np.asarray(colors)
    if colors.ndim < 1 or colors.shape[-1] != 3:
        raise InputError("colors: expected an array of RGB colours, shape (..., 3), got %s"
                         % (colors.shape,))
    g = np.asarray(grey, dtype=np.float64)
    try:
        g = np.broadcast_to(g, colors.shape[:-1])
    except ValueError:
        raise InputError("grey: shape %s does not broadcast to the colours' %s"
                         % (g.shape, colors.shape[:-1])) from None
    g = np.ascontiguousarray(g).reshape(-1)
    if mean_grey is None:
        mean_grey = float(g.mean()) if g.size else 1.0
    return _terrainfo._blend(colors, g, mode, weight, opacity, mean_grey)


def _to_csr(self):
    """The channel as a scipy.sparse.csr_matrix of shape (views, triangles) holding the areas
    a_z(v) (pixels): row sums are a_t(v), column sums S_z = p(z)·A. Built from the stored arrays
    (NumPy copies, no Python lists)."""
    import numpy as np
    from scipy.sparse import csr_matrix
    return csr_matrix((np.array(self.data, dtype=np.float64),
                       np.array(self.indices, dtype=np.int64),
                       np.array(self.indptr, dtype=np.int64)),
                      shape=(self.num_views, self.num_triangles))


Channel.to_csr = _to_csr
