// The extension module terrainfo._terrainfo (docs/python.md): the application layer of the command
// line (src/app) called from Python. Every long call runs on a thread of its own with the GIL
// released while the calling thread waits, waking to run Python's signal handlers (Ctrl-C) and the
// progress callback; the project's exceptions become Python exceptions carrying their one-line
// message. Arrays of the results are NumPy views of the C++ vectors (read-only, kept alive by the
// object that owns them); arrays given are checked for shape and converted once.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "src/app/bestviews.h"
#include "src/app/channel_job.h"
#include "src/app/enhance.h"
#include "src/app/input.h"
#include "src/app/job.h"
#include "src/app/outputs.h"
#include "src/app/view_loading.h"
#include "src/app/views.h"
#include "src/channel/channel_file.h"
#include "src/core/error.h"
#include "src/core/stop.h"
#include "src/core/mesh.h"
#include "src/select/best_views.h"
#include "terrain/dem.h"
#include "terrain/export.h"
#include "texture/blend.h"
#include "texture/shading.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace terrainfo::python {
namespace {

// ---------------------------------------------------------------------------------------------
// Exceptions: terrainfo.Error (RuntimeError), IoError (OSError), InputError (ValueError) and its
// FieldError (with .field, .value, .expected). A cancelled job (Ctrl-C, or the progress callback
// raising) ends with the Python exception that stopped it.

class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

PyObject* g_error = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_field_error = nullptr;

PyObject* NewException(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string full = std::string("terrainfo.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, base, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

void TranslateException(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const FieldError& e) {
    py::object exc = py::reinterpret_borrow<py::object>(g_field_error)(e.what());
    exc.attr("field") = e.field();
    exc.attr("value") = e.value();
    exc.attr("expected") = e.expected();
    PyErr_SetObject(g_field_error, exc.ptr());
  } catch (const InputError& e) {
    PyErr_SetString(g_input_error, e.what());
  } catch (const IoError& e) {
    PyErr_SetString(g_io_error, e.what());
  } catch (const Error& e) {
    PyErr_SetString(g_error, e.what());
  }
}

// ---------------------------------------------------------------------------------------------
// Long work off the Python thread.

// Runs `work` on a thread of its own with the GIL released. The calling thread wakes every 50 ms
// to run Python's signal handlers and `tick` (with the GIL); a Python exception there (Ctrl-C's
// KeyboardInterrupt, one raised by a progress callback) sets `cancel`, and is raised once the work
// has stopped. Otherwise the work's own exception, if any, is rethrown.
void RunReleased(const std::function<void()>& work, std::atomic<bool>& cancel,
                 const std::function<void()>& tick) {
  std::optional<py::error_already_set> python_error;
  std::exception_ptr error;
  {
    std::mutex mutex;
    std::condition_variable cv;
    bool done = false;
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        const StopScope stop(&cancel);  // the job's CheckStop points see Ctrl-C (core/stop.h)
        work();
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!done) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
      if (done || python_error) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        try {
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
          if (tick) tick();
        } catch (py::error_already_set& e) {
          python_error.emplace(std::move(e));
          cancel = true;
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (!python_error && tick) {
    try {
      tick();  // the final state
    } catch (py::error_already_set& e) {
      python_error.emplace(std::move(e));
    }
  }
  if (python_error) {
    python_error->restore();
    throw py::error_already_set();
  }
  if (error) std::rethrow_exception(error);
}

// Progress through a Python callable progress(done, total), called from the waiting thread when
// `done` changed; total is 0 until known.
struct ProgressState {
  std::atomic<size_t> done{0}, total{0};
  size_t reported = static_cast<size_t>(-1);
  py::object callback;

  void Tick() {
    if (callback.is_none()) return;
    const size_t d = done.load();
    if (d == reported) return;
    reported = d;
    callback(d, total.load());
  }
};

// ---------------------------------------------------------------------------------------------
// Arrays.

static_assert(sizeof(Vec3f) == 3 * sizeof(float), "vertices are viewed as (V, 3) float32");

// A read-only NumPy view of `data` with `shape`, kept alive by `owner`.
template <class T>
py::array View(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(T);
  for (size_t k = shape.size(); k-- > 0;) {
    strides[k] = stride;
    stride *= shape[k];
  }
  static const T empty{};
  py::array a(py::dtype::of<T>(), shape, strides, data ? data : &empty, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <class T>
py::array VectorView(const std::vector<T>& v, py::handle owner) {
  return View<T>(v.data(), {static_cast<py::ssize_t>(v.size())}, owner);
}

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    if (k > 0) s += ", ";
    s += std::to_string(a.shape(k));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A 1-D array of `n` numbers as doubles (any numeric dtype, any strides); InputError naming `what`
// otherwise.
std::vector<double> PerItem(const py::handle& given, size_t n, const std::string& what,
                            const std::string& unit) {
  DoubleArray a;
  try {
    a = DoubleArray::ensure(given);
  } catch (const py::error_already_set&) {
    a = DoubleArray();
  }
  if (!a) {
    PyErr_Clear();
    throw InputError(what + ": expected an array of numbers, one per " + unit);
  }
  if (a.ndim() != 1 || static_cast<size_t>(a.shape(0)) != n) {
    throw InputError(what + ": expected shape (" + std::to_string(n) + ",) (one value per " + unit +
                     "), got " + ShapeText(a));
  }
  return std::vector<double>(a.data(), a.data() + n);
}

py::object JsonToPython(const json& j) {
  return py::module_::import("json").attr("loads")(
      j.dump(-1, ' ', false, json::error_handler_t::replace));
}

// ---------------------------------------------------------------------------------------------
// Terrain.

struct Terrain {
  std::shared_ptr<const app::JobInput> input;
  app::InputOptions options;  // how the CLI would read it (channel.tfc's metadata, messages)
  double seconds = 0;
  const Mesh& mesh() const { return input->mesh(); }
};

std::shared_ptr<Terrain> LoadDem(const fs::path& path_arg, int band, std::optional<double> nodata,
                                 double z_scale) {
  auto t = std::make_shared<Terrain>();
  t->options.dem = path_arg.string();
  t->options.dem_options.band = band;
  t->options.dem_options.nodata = nodata;
  t->options.dem_options.z_scale = z_scale;
  py::gil_scoped_release release;
  t->input = std::make_shared<const app::JobInput>(app::LoadInput(t->options));
  return t;
}

std::shared_ptr<Terrain> LoadMesh(const fs::path& path_arg, bool repair,
                                  bool allow_missing_textures, bool allow_outside_textures) {
  const std::string path = path_arg.string();
  auto t = std::make_shared<Terrain>();
  t->options.mesh = path;
  t->options.repair = repair;
  t->options.allow_missing_textures = allow_missing_textures;
  t->options.allow_outside_textures = allow_outside_textures;
  py::gil_scoped_release release;
  t->input = std::make_shared<const app::JobInput>(app::LoadInput(t->options));
  return t;
}

py::dict FrameDict(const Frame& f) {
  py::dict d;
  d["origin"] = py::make_tuple(f.origin.x, f.origin.y, f.origin.z);
  d["crs_wkt"] = f.crs_wkt;
  d["crs_name"] = f.crs_name;
  d["local_enu"] = f.local_enu;
  if (f.local_enu) {
    d["enu_lat0_deg"] = f.enu_lat0_deg;
    d["enu_lon0_deg"] = f.enu_lon0_deg;
    d["enu_h0_m"] = f.enu_h0_m;
  }
  d["description"] = f.Describe();
  return d;
}

const DemGrid& GridOf(const Terrain& t, const char* what) {
  if (!t.input->dem) {
    throw InputError(std::string(what) + ": expected a DEM terrain (load_dem); " + t.input->path +
                     " is a mesh");
  }
  return t.input->dem->grid;
}

// ---------------------------------------------------------------------------------------------
// View sets.

struct Views {
  ViewSet set;
  Vec3d origin;         // the terrain frame's origin (world = centre + origin)
  bool photos = false;  // camera poses, not a generated set
};

std::shared_ptr<Views> LoadViewSet(const Terrain& terrain, const std::string& spec,
                                   int resolution_px, double distance_factor,
                                   const std::string& image_size) {
  app::ViewLoadOptions o{spec, resolution_px, distance_factor, image_size};
  o.resolution_px = app::DefaultedResolution(spec, resolution_px);
  auto v = std::make_shared<Views>();
  v->origin = terrain.mesh().frame.origin;
  v->photos = IsPoseSpec(spec);
  py::gil_scoped_release release;
  const ViewSourceOptions source = app::MakeViewSourceOptions(o);
  v->set = app::LoadJobViews(o, terrain.mesh(), source);
  return v;
}

// ---------------------------------------------------------------------------------------------
// The channel file in memory.

struct Channel {
  ChannelFileHeader header;
  SparseChannel channel;
  std::string path;  // the file it was read from ("" when computed)
};

std::string ChannelPath(const std::string& given) {
  const fs::path p(given);
  return fs::is_directory(p) ? (p / "channel.tfc").string() : p.string();
}

std::shared_ptr<Channel> ReadChannel(const fs::path& given_arg) {
  const std::string given = given_arg.string();
  auto c = std::make_shared<Channel>();
  c->path = ChannelPath(given);
  py::gil_scoped_release release;
  ChannelFile f = ReadChannelFile(c->path);
  c->header = std::move(f.header);
  c->channel = std::move(f.channel);
  return c;
}

// Writes the channel as a channel file (a temporary beside `path`, renamed when complete).
void WriteChannel(const Channel& c, const fs::path& path_arg) {
  const std::string path = path_arg.string();
  const std::string tmp = path + ".part";
  try {
    ChannelFileWriter writer(tmp, c.header);
    ViewHits row;
    for (size_t v = 0; v < c.channel.NumViews(); ++v) {
      c.channel.GetRow(v, row);
      writer.Append(row);
    }
    writer.Finish();
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError(path + ": cannot write (" + ec.message() + ")");
  }
}

std::vector<std::string> CameraNames(const Channel& c) {
  std::vector<std::string> names;
  const json meta = json::parse(c.header.metadata_json, nullptr, false);
  if (!meta.is_discarded() && meta.contains("cameras") && meta["cameras"].is_array() &&
      meta["cameras"].size() == c.channel.NumViews()) {
    for (const json& j : meta["cameras"]) names.push_back(j.value("name", ""));
  }
  return names;
}

// ---------------------------------------------------------------------------------------------
// The channel job.

struct ChannelRun {
  std::shared_ptr<app::ChannelCapture> capture;
  std::shared_ptr<Terrain> terrain;
  std::shared_ptr<Views> views;
  std::shared_ptr<Channel> channel;  // keep_channel
  std::string out;
  bool wrote = false;
  double seconds = 0;
};

struct ChannelArgs {
  std::string views = "hemisphere:642";
  int resolution_px = -1;
  std::string image_size, cull = "back", area = "analytic", engine = "auto";
  double alpha = 0.6, distance_factor = 3.0, near_m = 1e-3;
  int threads = 0;
  long long store_mb = -1;
  bool keep_channel = false;
  std::string polygonal_from, texture, out;
  bool measure_agreement = true;
  bool quiet = true;
};

std::shared_ptr<ChannelRun> RunChannel(const std::shared_ptr<Terrain>& terrain,
                                       const ChannelArgs& a, const py::object& progress) {
  app::ChannelJobOptions o;
  o.input = terrain->options;
  o.loaded_input = terrain->input;
  o.views = a.views;
  o.measure_agreement = a.measure_agreement;
  o.resolution_px = a.resolution_px;
  o.image_size = a.image_size;
  o.cull = a.cull;
  o.area = a.area;
  o.engine = a.engine;
  o.alpha = a.alpha;
  o.distance_factor = a.distance_factor;
  o.near_m = a.near_m;
  o.threads = a.threads;
  o.store_mb = a.store_mb;
  o.quiet = a.quiet;
  o.keep_channel = a.keep_channel;
  o.polygonal_from = a.polygonal_from;
  o.texture = a.texture;
  o.out = a.out;
  auto run = std::make_shared<ChannelRun>();
  run->capture = std::make_shared<app::ChannelCapture>();
  run->capture->rows = a.keep_channel;
  run->terrain = terrain;
  run->out = a.out;
  ProgressState state;
  state.callback = progress;
  std::atomic<bool> cancel{false};
  run->capture->on_views = [&state](size_t n) { state.total = n; };
  o.fault_hook = [&state, &cancel](int, size_t) {
    if (cancel) throw Cancelled();
    ++state.done;
  };
  o.capture = run->capture.get();
  app::ChannelJobResult job;
  RunReleased([&] { job = app::RunChannel(o, app::JobProgress(a.quiet)); }, cancel,
              [&state] { state.Tick(); });
  run->capture->on_views = nullptr;
  run->wrote = job.wrote;
  run->seconds = job.seconds;
  run->views = std::make_shared<Views>();
  run->views->set = std::move(run->capture->views);
  run->views->origin = terrain->mesh().frame.origin;
  run->views->photos = run->capture->photos;
  if (a.keep_channel) {
    run->channel = std::make_shared<Channel>();
    run->channel->header = std::move(run->capture->header);
    run->channel->channel = std::move(run->capture->channel);
  }
  return run;
}

// ---------------------------------------------------------------------------------------------
// Best views.

py::dict BestViews(const std::shared_ptr<Channel>& c, int max_views, const std::string& score,
                   const std::string& criterion, double coverage_target, int threads) {
  app::BestviewsOptions a;
  a.max_views = max_views;
  a.score = score;
  a.criterion = criterion;
  a.coverage_target = coverage_target;
  a.threads = threads;
  BestViewsResult r;
  std::atomic<bool> cancel{false};
  RunReleased(
      [&] {
        const BestViewsOptions o = a.Selection();
        const ChannelTriangleStats stats = ComputeTriangleStats(c->channel);
        const std::vector<double> importance = ScaledImportance(stats, o.score);
        r = SelectBestViews(c->channel, stats, importance, o);
      },
      cancel, nullptr);
  const size_t n = r.steps.size();
  py::array_t<int64_t> views(static_cast<py::ssize_t>(n));
  py::array_t<int64_t> newly(static_cast<py::ssize_t>(n));
  py::array_t<double> gain(static_cast<py::ssize_t>(n)), cumulative(static_cast<py::ssize_t>(n)),
      coverage(static_cast<py::ssize_t>(n));
  const std::vector<std::string> all_names = CameraNames(*c);
  py::list names;
  for (size_t k = 0; k < n; ++k) {
    const BestViewsStep& s = r.steps[k];
    views.mutable_at(k) = static_cast<int64_t>(s.view);
    newly.mutable_at(k) = static_cast<int64_t>(s.newly_covered);
    gain.mutable_at(k) = s.gain;
    cumulative.mutable_at(k) = s.cumulative_gain;
    coverage.mutable_at(k) = s.coverage;
    names.append(s.view < all_names.size() ? all_names[s.view] : std::string());
  }
  const size_t t = r.covered.size();
  py::array_t<bool> covered(static_cast<py::ssize_t>(t));
  py::array_t<int64_t> best_view(static_cast<py::ssize_t>(t));
  py::array_t<double> best_quality(static_cast<py::ssize_t>(t));
  for (size_t z = 0; z < t; ++z) {
    covered.mutable_at(z) = r.covered[z] != 0;
    best_view.mutable_at(z) = r.best_view[z];
    best_quality.mutable_at(z) = r.best_quality[z];
  }
  py::dict d;
  d["views"] = views;
  d["names"] = names;
  d["gain"] = gain;
  d["cumulative_gain"] = cumulative;
  d["coverage"] = coverage;
  d["newly_covered"] = newly;
  d["initial_coverage"] = r.initial_coverage;
  d["total_importance"] = r.total_importance;
  d["covered"] = covered;
  d["best_view"] = best_view;
  d["best_quality"] = best_quality;
  d["stop_reason"] = r.stop_reason;
  return d;
}

// ---------------------------------------------------------------------------------------------
// Blending colours with a grey value (texture/blend.h).

py::array Blend(const py::array& colors, const py::handle& grey_given, const std::string& mode,
                double weight, double opacity, double mean_grey) {
  const std::optional<BlendMode> parsed = ParseBlendMode(mode);
  if (!parsed || *parsed == BlendMode::kEqualize) {
    throw FieldError("mode", mode,
                     "expected grey, thermal, multiply, overlay, softlight or luminosity "
                     "(equalize: equalize_image)");
  }
  BlendOptions b;
  b.mode = *parsed;
  b.weight = weight;
  b.opacity = opacity;
  b.mean_grey = mean_grey;
  b.Check();
  if (colors.ndim() < 1 || colors.shape(colors.ndim() - 1) != 3) {
    throw InputError("colors: expected an array of RGB colours, shape (..., 3), got " +
                     ShapeText(colors));
  }
  const size_t n = static_cast<size_t>(colors.size() / 3);
  const bool bytes = colors.dtype().is(py::dtype::of<uint8_t>());
  const std::vector<double> grey = PerItem(grey_given, n, "grey", "colour");
  std::vector<py::ssize_t> shape(colors.shape(), colors.shape() + colors.ndim());
  if (bytes) {
    auto in = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(colors);
    py::array_t<uint8_t> out(shape);
    const uint8_t* src = in.data();
    uint8_t* dst = out.mutable_data();
    {
      py::gil_scoped_release release;
      static const SrgbCodec codec;
      for (size_t k = 0; k < n; ++k) {
        const Rgb t = {codec.Decode(src[3 * k]), codec.Decode(src[3 * k + 1]),
                       codec.Decode(src[3 * k + 2])};
        const Rgb c = BlendColor(t, grey[k], b);
        for (int j = 0; j < 3; ++j) dst[3 * k + j] = codec.Encode(c[j]);
      }
    }
    return out;
  }
  DoubleArray in;
  try {
    in = DoubleArray::ensure(colors);
  } catch (const py::error_already_set&) {}
  if (!in) {
    PyErr_Clear();
    throw InputError("colors: expected uint8 sRGB or floating-point linear RGB colours");
  }
  py::array_t<double> out(shape);
  const double* src = in.data();
  double* dst = out.mutable_data();
  py::gil_scoped_release release;
  for (size_t k = 0; k < n; ++k) {
    const Rgb c = BlendColor({src[3 * k], src[3 * k + 1], src[3 * k + 2]}, grey[k], b);
    for (int j = 0; j < 3; ++j) dst[3 * k + j] = c[j];
  }
  return out;
}

py::array EqualizeImageArray(const py::array& image, double opacity) {
  auto in = py::array_t<uint8_t, py::array::c_style>::ensure(image);
  if (!in || !image.dtype().is(py::dtype::of<uint8_t>()) || in.ndim() != 3 || in.shape(2) < 1 ||
      in.shape(2) > 4) {
    PyErr_Clear();
    throw InputError(
        "image: expected a uint8 image of shape (height, width, channels), 1 to 4 "
        "channels");
  }
  if (!(opacity >= 0 && opacity <= 1)) {
    throw FieldError("opacity", std::to_string(opacity), "expected a number from 0 to 1");
  }
  Image8 img;
  img.height = static_cast<int>(in.shape(0));
  img.width = static_cast<int>(in.shape(1));
  img.channels = static_cast<int>(in.shape(2));
  img.pixels.assign(in.data(), in.data() + in.size());
  Image8 eq;
  {
    py::gil_scoped_release release;
    eq = EqualizeImage(img, opacity);
  }
  py::array_t<uint8_t> out({in.shape(0), in.shape(1), in.shape(2)});
  std::memcpy(out.mutable_data(), eq.pixels.data(), eq.pixels.size());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Writers.

std::vector<FaceField> Fields(const py::dict& given, size_t n, const char* what, const char* unit) {
  std::vector<FaceField> fields;
  for (const auto& [key, value] : given) {
    const std::string name = py::str(key);
    fields.push_back({name, PerItem(value, n, std::string(what) + "[" + name + "]", unit)});
  }
  return fields;
}

MeshAxes ParseAxes(const std::string& s) {
  if (s == "z-up") return MeshAxes::kZUp;
  if (s == "y-up") return MeshAxes::kYUp;
  throw FieldError("axes", s, "expected z-up or y-up");
}

void Bind(py::module_& m) {
  g_error = NewException(m, "Error", PyExc_RuntimeError,
                         "A terrainfo error (the command line's exit code 1).");
  g_io_error = NewException(m, "IoError", PyExc_OSError,
                            "Reading or writing failed for reasons outside the input's content.");
  g_input_error = NewException(m, "InputError", PyExc_ValueError,
                               "Bad input: the message names the file or option, the line or "
                               "field, and what was expected (the command line's exit code 3).");
  g_field_error =
      NewException(m, "FieldError", g_input_error,
                   "A bad value of one option; .field names the keyword, .value is the value "
                   "given and .expected what was expected.");
  py::register_exception_translator(&TranslateException);

  m.attr("__version__") = TERRAINFO_VERSION;

  // Terrain.
  py::class_<Terrain, std::shared_ptr<Terrain>>(m, "Terrain",
                                                "A DEM or a mesh, read as the command line reads "
                                                "it (load_dem, load_mesh).")
      .def_property_readonly(
          "path", [](const Terrain& t) { return t.input->path; }, "The file it was read from.")
      .def_property_readonly(
          "kind", [](const Terrain& t) { return t.input->dem ? "dem" : "mesh"; }, "dem or mesh.")
      .def_property_readonly("num_triangles",
                             [](const Terrain& t) { return t.mesh().NumTriangles(); })
      .def_property_readonly("num_vertices",
                             [](const Terrain& t) { return t.mesh().NumVertices(); })
      .def_property_readonly(
          "vertices",
          [](py::object self) {
            const Mesh& mesh = self.cast<const Terrain&>().mesh();
            return View<float>(mesh.vertices.empty() ? nullptr : &mesh.vertices[0].x,
                               {static_cast<py::ssize_t>(mesh.NumVertices()), 3}, self);
          },
          "(V, 3) float32, metres in the mesh frame (world = vertex + frame['origin']); a "
          "read-only view, no copy.")
      .def_property_readonly(
          "triangles",
          [](py::object self) {
            const Mesh& mesh = self.cast<const Terrain&>().mesh();
            return View<uint32_t>(mesh.triangles.empty() ? nullptr : mesh.triangles[0].data(),
                                  {static_cast<py::ssize_t>(mesh.NumTriangles()), 3}, self);
          },
          "(T, 3) uint32 vertex indices, counter-clockwise seen from the front; read-only view.")
      .def_property_readonly(
          "uvs",
          [](py::object self) -> py::object {
            const Terrain& t = self.cast<const Terrain&>();
            if (!t.input->meshed) return py::none();
            const auto& uvs = t.input->meshed->uvs;
            return View<float>(uvs.empty() ? nullptr : uvs[0].data(),
                               {static_cast<py::ssize_t>(uvs.size()), 2}, self);
          },
          "Mesh input: (K, 2) float32 texture coordinates (u, v), v up; None for a DEM.")
      .def_property_readonly(
          "triangle_uvs",
          [](py::object self) -> py::object {
            const Terrain& t = self.cast<const Terrain&>();
            if (!t.input->meshed) return py::none();
            const auto& tu = t.input->meshed->triangle_uvs;
            return View<uint32_t>(tu.empty() ? nullptr : tu[0].data(),
                                  {static_cast<py::ssize_t>(tu.size()), 3}, self);
          },
          "Mesh input: (T, 3) uint32 indices into uvs per corner (0xFFFFFFFF: none); empty "
          "when the file has no UVs; None for a DEM.")
      .def_property_readonly(
          "frame", [](const Terrain& t) { return FrameDict(t.mesh().frame); },
          "The frame: origin (add to a vertex for CRS coordinates), crs_wkt, crs_name, "
          "local_enu.")
      .def_property_readonly(
          "crs", [](const Terrain& t) { return t.mesh().frame.crs_wkt; }, "The CRS as WKT.")
      .def_property_readonly(
          "grid",
          [](py::object self) -> py::object {
            const Terrain& t = self.cast<const Terrain&>();
            if (!t.input->dem) return py::none();
            const DemGrid& g = t.input->dem->grid;
            py::dict d;
            d["width"] = g.width;
            d["height"] = g.height;
            d["geotransform"] =
                py::make_tuple(g.geotransform[0], g.geotransform[1], g.geotransform[2],
                               g.geotransform[3], g.geotransform[4], g.geotransform[5]);
            d["crs_wkt"] = g.crs_wkt;
            d["first_triangle"] =
                View<uint32_t>(g.first_triangle.data(), {g.height, g.width}, self);
            d["nodata"] = t.input->dem->has_nodata ? py::cast(t.input->dem->nodata) : py::none();
            return d;
          },
          "DEM input: the raster grid (width, height, GDAL geotransform, crs_wkt, nodata) and "
          "first_triangle, (height, width) uint32: the first of each cell's two triangles "
          "(0xFFFFFFFF: nodata); None for a mesh.")
      .def_property_readonly(
          "description", [](const Terrain& t) { return t.input->Describe(); },
          "One line as the command line prints it.")
      .def_property_readonly(
          "info", [](const Terrain& t) { return JsonToPython(t.input->Json()); },
          "summary.json's input block.")
      .def_property_readonly("warnings", [](const Terrain& t) { return t.input->Warnings(); })
      .def(
          "cell_values",
          [](const Terrain& t, const py::handle& values) {
            const DemGrid& grid = GridOf(t, "cell_values");
            const std::vector<double> cells =
                CellValues(grid, PerItem(values, t.mesh().NumTriangles(), "values", "triangle"));
            py::array_t<double> out({grid.height, grid.width});
            std::memcpy(out.mutable_data(), cells.data(), cells.size() * sizeof(double));
            return out;
          },
          py::arg("values"),
          "A per-triangle field on the DEM's grid, (height, width): each cell the mean of its "
          "two triangles' finite values (NaN: none, or nodata).")
      .def(
          "vertex_values",
          [](const Terrain& t, const py::handle& values) {
            const std::vector<double> v = VertexValues(
                t.mesh(), PerItem(values, t.mesh().NumTriangles(), "values", "triangle"));
            py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
            std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(double));
            return out;
          },
          py::arg("values"),
          "Per-vertex values of a per-triangle field: the area-weighted mean over the incident "
          "triangles with a finite value.")
      .def("__repr__", [](const Terrain& t) {
        return "<terrainfo.Terrain " + t.input->path + ": " + t.input->Describe() + ">";
      });

  m.def("load_dem", &LoadDem, py::arg("path"), py::arg("band") = 1, py::arg("nodata") = py::none(),
        py::arg("z_scale") = 1.0,
        "Reads a DEM raster (any format GDAL reads) and meshes it as the command line does "
        "(docs/terrain.md; --band, --nodata, --z-scale): band counts from 1; nodata, where given, "
        "is the value of holes in place of the one the file declares; z_scale turns the "
        "elevations into metres. InputError for a missing or unreadable file, FieldError for a "
        "bad option.");
  m.def("load_mesh", &LoadMesh, py::arg("path"), py::arg("repair") = false,
        py::arg("allow_missing_textures") = false, py::arg("allow_outside_textures") = false,
        "Reads a mesh (.obj with its .mtl, .ply, .vtp) with the command line's import options.");

  // View sets.
  py::class_<Views, std::shared_ptr<Views>>(m, "ViewSet",
                                            "Cameras in the terrain's frame (load_views, or the "
                                            "views of a channel result).")
      .def_property_readonly("spec", [](const Views& v) { return v.set.spec; })
      .def("__len__", [](const Views& v) { return v.set.cameras.size(); })
      .def_property_readonly(
          "photos", [](const Views& v) { return v.photos; },
          "True for camera poses read from a file.")
      .def_property_readonly("names",
                             [](const Views& v) {
                               std::vector<std::string> n;
                               for (const Camera& c : v.set.cameras) n.push_back(c.name);
                               return n;
                             })
      .def_property_readonly(
          "centers",
          [](const Views& v) {
            py::array_t<double> a({static_cast<py::ssize_t>(v.set.cameras.size()), py::ssize_t{3}});
            for (size_t k = 0; k < v.set.cameras.size(); ++k) {
              const Vec3d& c = v.set.cameras[k].center;
              a.mutable_at(k, 0) = c.x, a.mutable_at(k, 1) = c.y, a.mutable_at(k, 2) = c.z;
            }
            return a;
          },
          "(N, 3) camera centres in the mesh frame (add the frame's origin for world "
          "coordinates: world_centers).")
      .def_property_readonly(
          "world_centers",
          [](const Views& v) {
            py::array_t<double> a({static_cast<py::ssize_t>(v.set.cameras.size()), py::ssize_t{3}});
            for (size_t k = 0; k < v.set.cameras.size(); ++k) {
              const Vec3d c = v.set.cameras[k].center + v.origin;
              a.mutable_at(k, 0) = c.x, a.mutable_at(k, 1) = c.y, a.mutable_at(k, 2) = c.z;
            }
            return a;
          },
          "(N, 3) camera centres in the CRS (the frame's origin added).")
      .def_property_readonly(
          "rotations",
          [](const Views& v) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(v.set.cameras.size()), py::ssize_t{3}, py::ssize_t{3}});
            for (size_t k = 0; k < v.set.cameras.size(); ++k) {
              for (int i = 0; i < 9; ++i)
                a.mutable_at(k, i / 3, i % 3) = v.set.cameras[k].cam_from_world[i];
            }
            return a;
          },
          "(N, 3, 3) world-to-camera rotations R: x = K R (X - C); camera x right, y down, z "
          "forward.")
      .def_property_readonly(
          "intrinsics",
          [](const Views& v) {
            py::array_t<double> a({static_cast<py::ssize_t>(v.set.cameras.size()), py::ssize_t{4}});
            for (size_t k = 0; k < v.set.cameras.size(); ++k) {
              const Camera& c = v.set.cameras[k];
              a.mutable_at(k, 0) = c.fx, a.mutable_at(k, 1) = c.fy;
              a.mutable_at(k, 2) = c.cx, a.mutable_at(k, 3) = c.cy;
            }
            return a;
          },
          "(N, 4): fx, fy, cx, cy in pixels (principal point from the top-left image corner).")
      .def_property_readonly(
          "sizes",
          [](const Views& v) {
            py::array_t<int32_t> a(
                {static_cast<py::ssize_t>(v.set.cameras.size()), py::ssize_t{2}});
            for (size_t k = 0; k < v.set.cameras.size(); ++k) {
              a.mutable_at(k, 0) = v.set.cameras[k].width;
              a.mutable_at(k, 1) = v.set.cameras[k].height;
            }
            return a;
          },
          "(N, 2) int32: width, height in pixels.")
      .def_property_readonly(
          "distortion",
          [](const Views& v) {
            py::array_t<double> a({static_cast<py::ssize_t>(v.set.cameras.size()), py::ssize_t{5}});
            for (size_t k = 0; k < v.set.cameras.size(); ++k) {
              const Distortion& d = v.set.cameras[k].distortion;
              a.mutable_at(k, 0) = d.k1, a.mutable_at(k, 1) = d.k2, a.mutable_at(k, 2) = d.k3;
              a.mutable_at(k, 3) = d.p1, a.mutable_at(k, 4) = d.p2;
            }
            return a;
          },
          "(N, 5): Brown-Conrady k1, k2, k3, p1, p2 (OpenCV's order; not used to render).")
      .def_property_readonly(
          "sphere",
          [](const Views& v) {
            const Vec3d c = v.set.sphere.center;
            return py::make_tuple(py::make_tuple(c.x, c.y, c.z), v.set.sphere.radius);
          },
          "The bounding sphere the cameras frame: (centre, radius), mesh "
          "frame.")
      .def(
          "write_cameras_json",
          [](const Views& v, const fs::path& path_arg) {
            const std::string path = path_arg.string();
            py::gil_scoped_release release;
            app::WriteCamerasJson(path, v.set.cameras, v.origin);
          },
          py::arg("path"), "Writes cameras.json as the command line does (docs/cli.md).")
      .def("__repr__", [](const Views& v) {
        return "<terrainfo.ViewSet " + v.set.spec + ": " + std::to_string(v.set.cameras.size()) +
               " views>";
      });

  m.def("load_views", &LoadViewSet, py::arg("terrain"), py::arg("views"),
        py::arg("resolution_px") = -1, py::arg("distance_factor") = 3.0, py::arg("image_size") = "",
        "A view set for a terrain: sphere:N, hemisphere:N, cap:... or [FORMAT:]FILE of camera "
        "poses (docs/viewsets.md), as channel loads it (cameras that cannot see the terrain "
        "dropped, with a warning).");

  m.def(
      "write_views",
      [](const std::string& views, const fs::path& out_arg, const std::shared_ptr<Terrain>& terrain,
         int resolution_px, double distance_factor, const std::string& image_size) {
        const std::string out = out_arg.string();
        app::ViewsOptions o;
        if (terrain) o.input = terrain->options;
        o.views = views;
        o.resolution_px = resolution_px;
        o.distance_factor = distance_factor;
        o.image_size = image_size;
        o.quiet = true;
        o.out = out;
        app::ViewsResult r;
        {
          py::gil_scoped_release release;
          o.Check();
          r = app::RunViews(o, app::JobProgress(true));
        }
        return JsonToPython(r.summary);
      },
      py::arg("views"), py::arg("out"), py::arg("terrain") = py::none(),
      py::arg("resolution_px") = -1, py::arg("distance_factor") = 3.0, py::arg("image_size") = "",
      "terrainfo views: writes cameras.json, frusta.ply and (with a terrain) footprints.geojson "
      "into the folder out; returns summary.json as a dict.");

  // The channel file.
  py::class_<Channel, std::shared_ptr<Channel>>(
      m, "Channel",
      "The visibility channel a_z(v): one row per view of the triangles it sees and their areas "
      "(compressed sparse rows), as channel.tfc holds it (docs/bestviews.md).")
      .def_property_readonly("num_views", [](const Channel& c) { return c.channel.NumViews(); })
      .def_property_readonly("num_triangles",
                             [](const Channel& c) { return c.channel.num_triangles; })
      .def_property_readonly("nonzeros", [](const Channel& c) { return c.channel.NumNonzeros(); })
      .def_property_readonly("path", [](const Channel& c) { return c.path; })
      .def_property_readonly(
          "indptr",
          [](py::object self) {
            return VectorView(self.cast<const Channel&>().channel.row_begin, self);
          },
          "(views + 1,) uint64: row v is indices[indptr[v]:indptr[v + 1]]; read-only view.")
      .def_property_readonly(
          "indices",
          [](py::object self) { return VectorView(self.cast<const Channel&>().channel.ids, self); },
          "(nonzeros,) uint32 triangle ids, in the stored order; read-only view.")
      .def_property_readonly(
          "data",
          [](py::object self) {
            return VectorView(self.cast<const Channel&>().channel.areas, self);
          },
          "(nonzeros,) float64 areas a_z(v) (pixels), exactly as stored; read-only view.")
      .def_property_readonly(
          "totals",
          [](py::object self) {
            return VectorView(self.cast<const Channel&>().channel.totals, self);
          },
          "(views,) float64 a_t(v) as stored.")
      .def_property_readonly("mesh_fingerprint",
                             [](const Channel& c) { return c.header.mesh_fingerprint; })
      .def_property_readonly(
          "metadata",
          [](const Channel& c) {
            return py::module_::import("json").attr("loads")(c.header.metadata_json);
          },
          "The file's metadata block: input, view set, raster options, every camera.")
      .def_property_readonly("names", &CameraNames, "The views' camera names (metadata).")
      .def(
          "write",
          [](const Channel& c, const fs::path& path_arg) {
            const std::string path = path_arg.string();
            py::gil_scoped_release release;
            WriteChannel(c, path);
          },
          py::arg("path"), "Writes the channel as a channel file (channel.tfc).")
      .def(
          "check_mesh",
          [](const Channel& c, const Terrain& t) {
            CheckChannelMesh(c.path.empty() ? std::string("channel") : c.path, c.header, t.mesh());
          },
          py::arg("terrain"),
          "InputError when the channel was computed on another mesh (triangle count or "
          "fingerprint).")
      .def("__repr__", [](const Channel& c) {
        return "<terrainfo.Channel " + std::to_string(c.channel.NumViews()) + " views x " +
               std::to_string(c.channel.num_triangles) + " triangles, " +
               std::to_string(c.channel.NumNonzeros()) + " nonzeros>";
      });
  m.def("read_channel", &ReadChannel, py::arg("path"),
        "Reads and verifies a channel file (or DIR/channel.tfc of a channel folder).");

  // The channel job's result.
  py::class_<ChannelRun, std::shared_ptr<ChannelRun>>(
      m, "ChannelResult",
      "What channel() computed: per-triangle and per-view measures (read-only NumPy views), "
      "summary.json's content, the views, and with keep_channel the channel itself.")
      .def_property_readonly(
          "polygonal",
          [](py::object self) {
            const PolygonalMeasures& pm = self.cast<const ChannelRun&>().capture->result.polygonal;
            py::dict d;
            d["p"] = VectorView(pm.p, self);
            d["i1"] = VectorView(pm.i1, self);
            d["i2"] = VectorView(pm.i2, self);
            d["i3"] = VectorView(pm.i3, self);
            d["i1_tsallis"] = VectorView(pm.i1_tsallis, self);
            d["i2_tsallis"] = VectorView(pm.i2_tsallis, self);
            d["seen"] = py::array(VectorView(pm.seen, self)).attr("view")("bool");
            return d;
          },
          "Per triangle: p, i1, i2, i3 (bits), i1_tsallis, i2_tsallis (nats), seen; NaN where "
          "unseen (polygonal.csv's columns).")
      .def_property_readonly(
          "viewpoints",
          [](py::object self) {
            const ViewpointMeasures& v = self.cast<const ChannelRun&>().capture->result.viewpoints;
            py::dict d;
            d["p"] = VectorView(v.p, self);
            d["vmi"] = VectorView(v.vmi, self);
            d["i2"] = VectorView(v.i2, self);
            d["i3"] = VectorView(v.i3, self);
            d["vq1"] = VectorView(v.vq1, self);
            d["vq2"] = VectorView(v.vq2, self);
            d["vq3"] = VectorView(v.vq3, self);
            return d;
          },
          "Per view: p, vmi, i2, i3 (bits), vq1, vq2, vq3; NaN for views that saw nothing "
          "(viewpoints.csv's columns).")
      .def_property_readonly(
          "view_totals",
          [](const ChannelRun& r) {
            const auto& views = r.capture->result.polygonal.views;
            py::array_t<double> a(static_cast<py::ssize_t>(views.size()));
            for (size_t k = 0; k < views.size(); ++k) a.mutable_at(k) = views[k].total;
            return a;
          },
          "Per view: a_t(v), the visible area (pixels).")
      .def_property_readonly(
          "summary", [](const ChannelRun& r) { return JsonToPython(r.capture->summary); },
          "summary.json's content as a dict (without its outputs list when nothing was written).")
      .def_property_readonly("views", [](const ChannelRun& r) { return r.views; })
      .def_property_readonly("terrain", [](const ChannelRun& r) { return r.terrain; })
      .def_property_readonly(
          "channel", [](const ChannelRun& r) { return r.channel; },
          "The channel (keep_channel=True), else None.")
      .def_property_readonly(
          "out", [](const ChannelRun& r) { return r.out; },
          "The output folder written ('' when none).")
      .def_property_readonly("seconds", [](const ChannelRun& r) { return r.seconds; })
      .def(
          "write_polygonal_csv",
          [](const ChannelRun& r, const fs::path& path_arg) {
            const std::string path = path_arg.string();
            py::gil_scoped_release release;
            app::WritePolygonalCsv(path, r.capture->result.polygonal);
          },
          py::arg("path"), "Writes polygonal.csv as the command line does.")
      .def(
          "write_viewpoints_csv",
          [](const ChannelRun& r, const fs::path& path_arg) {
            const std::string path = path_arg.string();
            py::gil_scoped_release release;
            app::WriteViewpointsCsv(path, r.views->set.cameras, r.terrain->mesh().frame,
                                    r.capture->result.viewpoints);
          },
          py::arg("path"), "Writes viewpoints.csv as the command line does.");

  py::class_<ChannelArgs>(m, "_ChannelArgs")
      .def(py::init<>())
      .def_readwrite("views", &ChannelArgs::views)
      .def_readwrite("resolution_px", &ChannelArgs::resolution_px)
      .def_readwrite("image_size", &ChannelArgs::image_size)
      .def_readwrite("cull", &ChannelArgs::cull)
      .def_readwrite("area", &ChannelArgs::area)
      .def_readwrite("engine", &ChannelArgs::engine)
      .def_readwrite("alpha", &ChannelArgs::alpha)
      .def_readwrite("distance_factor", &ChannelArgs::distance_factor)
      .def_readwrite("near_m", &ChannelArgs::near_m)
      .def_readwrite("threads", &ChannelArgs::threads)
      .def_readwrite("store_mb", &ChannelArgs::store_mb)
      .def_readwrite("keep_channel", &ChannelArgs::keep_channel)
      .def_readwrite("measure_agreement", &ChannelArgs::measure_agreement)
      .def_readwrite("polygonal_from", &ChannelArgs::polygonal_from)
      .def_readwrite("texture", &ChannelArgs::texture)
      .def_readwrite("out", &ChannelArgs::out)
      .def_readwrite("quiet", &ChannelArgs::quiet);
  m.def("_channel", &RunChannel, py::arg("terrain"), py::arg("args"), py::arg("progress"));

  m.def("best_views", &BestViews, py::arg("channel"), py::arg("max_views") = 10,
        py::arg("score") = "vq1", py::arg("criterion") = "quality:0.5",
        py::arg("coverage_target") = 0.9, py::arg("threads") = 0,
        "The N best views of a channel with coverage-quality discarding (docs/method.md §7), as "
        "bestviews computes them: a dict of views (indices), names, gain, cumulative_gain, "
        "coverage, newly_covered (per step), covered, best_view, best_quality (per triangle), "
        "initial_coverage, total_importance, stop_reason.");

  m.def(
      "_bestviews",
      [](const std::string& channel, const std::vector<std::string>& compare,
         const std::string& score, const std::string& criterion, int max_views,
         double coverage_target, const std::string& candidates, bool chapter5, double tour_stop,
         int threads, const std::shared_ptr<Terrain>& terrain, const std::string& out) {
        app::BestviewsOptions o;
        o.channel = channel;
        o.compare = compare;
        o.score = score;
        o.criterion = criterion;
        o.max_views = max_views;
        o.coverage_target = coverage_target;
        o.candidates = candidates;
        o.chapter5 = chapter5;
        o.tour_stop = tour_stop;
        o.threads = threads;
        if (terrain) o.input = terrain->options;
        o.quiet = true;
        o.out = out;
        std::atomic<bool> cancel{false};
        app::BestviewsResult r;
        RunReleased(
            [&] {
              o.Check();
              r = app::RunBestviews(o, app::JobProgress(true));
            },
            cancel, nullptr);
        return JsonToPython(r.summary);
      },
      py::arg("channel"), py::arg("compare"), py::arg("score"), py::arg("criterion"),
      py::arg("max_views"), py::arg("coverage_target"), py::arg("candidates"), py::arg("chapter5"),
      py::arg("tour_stop"), py::arg("threads"), py::arg("terrain"), py::arg("out"));

  m.def(
      "_enhance",
      [](const std::string& channel, const std::shared_ptr<Terrain>& terrain,
         const ChannelArgs& job, const std::string& texture, const std::string& measure,
         double power, double weight, double opacity, const std::string& mode,
         const std::string& interpolation, double clip, int obscurance_rays,
         double obscurance_distance, int texture_size, const std::string& obj_up,
         const std::string& out, const py::object& progress) {
        app::EnhanceOptions o;
        o.channel = channel;
        if (terrain) {
          o.channel_job.input = terrain->options;
          o.channel_job.views = job.views;
          o.channel_job.resolution_px = job.resolution_px;
          o.channel_job.image_size = job.image_size;
          o.channel_job.cull = job.cull;
          o.channel_job.area = job.area;
          o.channel_job.engine = job.engine;
          o.channel_job.alpha = job.alpha;
          o.channel_job.distance_factor = job.distance_factor;
          o.channel_job.near_m = job.near_m;
          o.channel_job.store_mb = job.store_mb;
        }
        o.channel_job.threads = job.threads;
        o.channel_job.quiet = true;
        o.texture = texture;
        o.measure = measure;
        o.power = power;
        o.weight = weight;
        o.opacity = opacity;
        o.mode = mode;
        o.interpolation = interpolation;
        o.clip = clip;
        o.obscurance_rays = obscurance_rays;
        o.obscurance_distance = obscurance_distance;
        o.texture_size = texture_size;
        o.obj_up = obj_up;
        o.out = out;
        ProgressState state;
        state.callback = progress;
        std::atomic<bool> cancel{false};
        o.channel_job.fault_hook = [&state, &cancel](int, size_t) {
          if (cancel) throw Cancelled();
          ++state.done;
        };
        app::EnhanceResult r;
        RunReleased(
            [&] {
              o.Check();
              r = app::RunEnhance(o, app::JobProgress(true));
            },
            cancel, [&state] { state.Tick(); });
        return JsonToPython(r.summary);
      },
      py::arg("channel"), py::arg("terrain"), py::arg("job"), py::arg("texture"),
      py::arg("measure"), py::arg("power"), py::arg("weight"), py::arg("opacity"), py::arg("mode"),
      py::arg("interpolation"), py::arg("clip"), py::arg("obscurance_rays"),
      py::arg("obscurance_distance"), py::arg("texture_size"), py::arg("obj_up"), py::arg("out"),
      py::arg("progress"));

  // Display and blending.
  m.def(
      "grey",
      [](const py::handle& values, double power, double clip) {
        DoubleArray a = DoubleArray::ensure(values);
        if (!a || a.ndim() != 1) {
          PyErr_Clear();
          throw InputError("values: expected a 1-D array of numbers");
        }
        if (!(power > 0)) throw FieldError("power", std::to_string(power), "expected > 0");
        if (!(clip >= 0 && clip < 1)) {
          throw FieldError("clip", std::to_string(clip), "expected 0 <= clip < 1");
        }
        const std::vector<double> g =
            GreyShading(std::vector<double>(a.data(), a.data() + a.size()), power, clip);
        py::array_t<double> out(static_cast<py::ssize_t>(g.size()));
        std::memcpy(out.mutable_data(), g.data(), g.size() * sizeof(double));
        return out;
      },
      py::arg("values"), py::arg("power") = 4.0, py::arg("clip") = 0.001,
      "The display grey g = (1 - s)^power of a field (docs/method.md §6): s scaled between the "
      "quantiles clip/2 and 1 - clip/2 of the finite values; NaN (unseen) gives 0.");
  m.def("_blend", &Blend, py::arg("colors"), py::arg("grey"), py::arg("mode"), py::arg("weight"),
        py::arg("opacity"), py::arg("mean_grey"));
  m.def("equalize_image", &EqualizeImageArray, py::arg("image"), py::arg("opacity") = 1.0,
        "Histogram equalisation of a uint8 image (enhance's equalize mode, the image-space "
        "baseline).");

  // Writers of the command line's formats from Python objects.
  m.def(
      "write_ply",
      [](const fs::path& path_arg, const Terrain& t, const py::dict& fields,
         const py::dict& vertex_fields, const std::string& quality) {
        const std::string path = path_arg.string();
        const std::vector<FaceField> f =
            Fields(fields, t.mesh().NumTriangles(), "fields", "triangle");
        const std::vector<FaceField> vf =
            Fields(vertex_fields, t.mesh().NumVertices(), "vertex_fields", "vertex");
        py::gil_scoped_release release;
        WritePly(path, t.mesh(), f, vf, quality);
      },
      py::arg("path"), py::arg("terrain"), py::arg("fields") = py::dict(),
      py::arg("vertex_fields") = py::dict(), py::arg("quality") = "",
      "Binary PLY of the terrain with per-face (and per-vertex) float fields, as polygonal.ply.");
  m.def(
      "write_vtp",
      [](const fs::path& path_arg, const Terrain& t, const py::dict& fields,
         const py::dict& vertex_fields) {
        const std::string path = path_arg.string();
        const std::vector<FaceField> f =
            Fields(fields, t.mesh().NumTriangles(), "fields", "triangle");
        const std::vector<FaceField> vf =
            Fields(vertex_fields, t.mesh().NumVertices(), "vertex_fields", "vertex");
        py::gil_scoped_release release;
        WriteVtp(path, t.mesh(), f, vf);
      },
      py::arg("path"), py::arg("terrain"), py::arg("fields") = py::dict(),
      py::arg("vertex_fields") = py::dict(), "VTK XML PolyData, as polygonal.vtp.");
  m.def(
      "write_geotiff",
      [](const fs::path& path_arg, const Terrain& t, const py::handle& values, double nodata,
         const std::string& description) {
        const std::string path = path_arg.string();
        const DemGrid& grid = GridOf(t, "write_geotiff");
        const std::vector<double> v =
            PerItem(values, t.mesh().NumTriangles(), "values", "triangle");
        py::gil_scoped_release release;
        WriteGeoTiff(path, grid, CellValues(grid, v), nodata, description);
      },
      py::arg("path"), py::arg("terrain"), py::arg("values"), py::arg("nodata") = -9999.0,
      py::arg("description") = "",
      "A per-triangle field as a Float32 Cloud-Optimized GeoTIFF on the DEM's grid (as i2.tif).");
  m.def(
      "write_grey_png",
      [](const fs::path& path_arg, const Terrain& t, const py::handle& values, double power) {
        const std::string path = path_arg.string();
        const DemGrid& grid = GridOf(t, "write_grey_png");
        const std::vector<double> v =
            PerItem(values, t.mesh().NumTriangles(), "values", "triangle");
        py::gil_scoped_release release;
        const std::vector<double> grey = CellValues(grid, GreyShading(v, power));
        std::vector<uint8_t> valid(grey.size());
        for (size_t k = 0; k < grey.size(); ++k)
          valid[k] = grid.first_triangle[k] != DemGrid::kNoCell;
        WriteGreyPng(path, grid.width, grid.height, grey, valid);
      },
      py::arg("path"), py::arg("terrain"), py::arg("values"), py::arg("power") = 4.0,
      "The grey shading of a per-triangle field on the DEM's grid as a PNG (as i2_grey.png).");
  m.def(
      "write_frame_json",
      [](const fs::path& path_arg, const Terrain& t,
         const std::map<std::string, std::string>& files) {
        const std::string path = path_arg.string();
        std::vector<std::pair<std::string, MeshAxes>> f;
        for (const auto& [name, axes] : files) f.emplace_back(name, ParseAxes(axes));
        WriteFrameJson(path, t.mesh().frame, f);
      },
      py::arg("path"), py::arg("terrain"), py::arg("files") = std::map<std::string, std::string>(),
      "frame.json: the georeference of mesh files ({file name: 'z-up' or 'y-up'}).");
}

}  // namespace
}  // namespace terrainfo::python

PYBIND11_MODULE(_terrainfo, m) {
  m.doc() = "Terrainfo's application layer (docs/python.md); use the package terrainfo.";
  terrainfo::python::Bind(m);
}
