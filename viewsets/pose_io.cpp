// Pose files: format detection, reading, view-name checks (viewsets/poses.h).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "src/core/error.h"
#include "viewsets/pose_text.h"
#include "viewsets/poses.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;

constexpr uintmax_t kMaxFileBytes = uintmax_t{1} << 30;
const char* kFormats = "csv, colmap, opensfm, metashape, bundler or anchor";
constexpr const char* kFormatNames[] = {"csv",       "colmap",  "opensfm",
                                        "metashape", "bundler", "anchor"};

std::string ReadWhole(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    ThrowInput(path.string(), fs::exists(path, ec) ? "not a regular file"
                                                   : "no such file; expected a camera pose file");
  }
  if (fs::file_size(path, ec) > kMaxFileBytes) ThrowInput(path.string(), "larger than 1 GiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInput(path.string(), "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string LowerExt(const fs::path& p) { return poses::Lower(p.extension().string()); }

// CSV with named columns, or the anchor's 16 fields per row? The anchor's header names no CSV
// orientation column and its rows have 16 fields.
std::string SniffCsv(const std::string& text) {
  std::vector<std::string_view> rows;
  for (const poses::Line& l : poses::SplitLines(text)) {
    const std::string_view t = poses::Trim(l.text);
    if (t.empty() || t.front() == '#') continue;
    rows.push_back(t);
    if (rows.size() == 2) break;
  }
  if (rows.empty()) return "csv";
  const std::string header = poses::Lower(rows[0]);
  for (const char* key : {"omega", "kappa", "yaw", "pitch", "focal"}) {
    if (header.find(key) != std::string::npos) return "csv";
  }
  if (rows.size() == 2 && poses::SplitDelimited(rows[1], ',').size() == 16) return "anchor";
  return "csv";
}

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool IsColmapModel(const fs::path& dir) {
  return (Exists(dir / "cameras.txt") && Exists(dir / "images.txt")) ||
         (Exists(dir / "cameras.bin") && Exists(dir / "images.bin"));
}

// The OpenSfM reconstruction in folder `dir`, or "": reconstruction.topocentric.json first (after
// georeferencing, OpenDroneMap keeps the topocentric reconstruction under that name and puts a
// copy in projected coordinates in reconstruction.json), then reconstruction.json.
fs::path OpenSfmIn(const fs::path& dir) {
  for (const char* name : {"reconstruction.topocentric.json", "reconstruction.json"}) {
    if (Exists(dir / name)) return dir / name;
  }
  return {};
}

// What a project folder holds: the COLMAP model folder or the reconstruction to read, with its
// format; refused naming what was looked for.
std::pair<std::string, fs::path> ResolveFolder(const fs::path& dir) {
  if (IsColmapModel(dir)) return {"colmap", dir};
  if (IsColmapModel(dir / "sparse" / "0")) return {"colmap", dir / "sparse" / "0"};
  for (const fs::path& d : {dir, dir / "opensfm"}) {
    if (const fs::path f = OpenSfmIn(d); !f.empty()) return {"opensfm", f};
  }
  ThrowInput(dir.string(),
             "no camera poses found; expected a COLMAP model (cameras.txt and images.txt, or "
             "cameras.bin and images.bin, here or in sparse/0), an OpenSfM reconstruction.json "
             "(or reconstruction.topocentric.json) or an OpenDroneMap project "
             "(opensfm/reconstruction.json)");
}

std::string DetectFormat(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return ResolveFolder(path).first;
  if (!fs::exists(path, ec)) {
    ThrowInput(path.string(),
               "no such file or folder; expected a camera pose file or a COLMAP or OpenDroneMap "
               "project folder");
  }
  const std::string ext = LowerExt(path), file = poses::Lower(path.filename().string());
  if (file == "cameras.txt" || file == "images.txt" || file == "cameras.bin" ||
      file == "images.bin") {
    return "colmap";
  }
  if (ext == ".json" && file.rfind("reconstruction", 0) == 0) return "opensfm";
  if (ext == ".xml") return "metashape";
  if (ext == ".out") return "bundler";
  if (ext == ".csv" || ext == ".txt") return SniffCsv(ReadWhole(path));
  ThrowInput(path.string(), std::string("cannot tell the pose format from the name; expected "
                                        "FORMAT:FILE with FORMAT ") +
                                kFormats);
}

// A COLMAP model: the text form when its cameras.txt is there (or a .txt file was named), else the
// binary form.
PoseSet ReadColmap(const fs::path& path) {
  std::error_code ec;
  fs::path dir = path;
  bool binary = false;
  if (fs::is_directory(path, ec)) {
    if (!IsColmapModel(dir) && IsColmapModel(dir / "sparse" / "0")) dir = dir / "sparse" / "0";
    binary = !Exists(dir / "cameras.txt") && Exists(dir / "cameras.bin");
  } else {
    dir = path.parent_path();
    binary = LowerExt(path) == ".bin";
  }
  if (binary) {
    const fs::path cameras = dir / "cameras.bin", images = dir / "images.bin";
    return ParseColmapBinaryPoses(ReadWhole(cameras), cameras.string(), ReadWhole(images),
                                  images.string());
  }
  const fs::path cameras = dir / "cameras.txt", images = dir / "images.txt";
  return ParseColmapPoses(ReadWhole(cameras), cameras.string(), ReadWhole(images), images.string());
}

// OpenSfM's reconstruction.json (or a folder holding one, or an OpenDroneMap project); ODM's
// reference_lla.json beside it is used when the reconstruction has no reference_lla.
PoseSet ReadOpenSfm(const fs::path& path) {
  std::error_code ec;
  fs::path file = path;
  if (fs::is_directory(path, ec)) {
    file = OpenSfmIn(path);
    if (file.empty()) file = OpenSfmIn(path / "opensfm");
    if (file.empty()) file = path / "reconstruction.json";  // refused as missing
  }
  const fs::path reference = file.parent_path() / "reference_lla.json";
  const std::string reference_text = Exists(reference) ? ReadWhole(reference) : "";
  return ParseOpenSfmPoses(ReadWhole(file), file.string(), reference_text, reference.string());
}

PoseSet ReadBundler(const fs::path& path, const PoseReadOptions& o) {
  // Bundler's own layout keeps bundle/bundle.out beside list.txt in the parent folder;
  // `colmap model_converter --output_type Bundler --output_path P` writes P.bundle.out and
  // P.list.txt.
  std::error_code ec;
  fs::path list;
  const std::string file = path.filename().string();
  const std::string suffix = ".bundle.out";
  if (file.size() > suffix.size() &&
      file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0) {
    list = path.parent_path() / (file.substr(0, file.size() - suffix.size()) + ".list.txt");
  }
  if (list.empty() || !fs::exists(list, ec)) list = path.parent_path() / "list.txt";
  if (!fs::exists(list, ec)) list = path.parent_path().parent_path() / "list.txt";
  if (!fs::exists(list, ec)) {
    ThrowInput(path.string(),
               "no list.txt beside it or in its parent folder (nor PREFIX.list.txt "
               "beside PREFIX.bundle.out); expected Bundler's image list");
  }
  const fs::path base = list.parent_path();
  const ImageSizeLookup size = [&](const std::string& image) -> std::optional<std::array<int, 2>> {
    if (o.image_width_px > 0 && o.image_height_px > 0) {
      return std::array<int, 2>{o.image_width_px, o.image_height_px};
    }
    return ImageSizeFromHeader((base / image).string());
  };
  return ParseBundlerPoses(ReadWhole(path), path.string(), ReadWhole(list), list.string(), size);
}

}  // namespace

std::string PoseFrame::Describe() const {
  switch (kind) {
    case PoseFrameKind::kProjected: return crs.size() > 60 ? crs.substr(0, 60) + "..." : crs;
    case PoseFrameKind::kGeocentric: return "WGS84 geocentric (ECEF)";
    case PoseFrameKind::kLocal: break;
  }
  return "local (the terrain's own coordinates)";
}

bool IsPoseSpec(const std::string& spec) {
  const size_t colon = spec.find(':');
  if (colon != std::string::npos) {
    const std::string prefix = spec.substr(0, colon);
    for (const char* f : kFormatNames) {
      if (prefix == f) return true;
    }
    if (prefix == "sphere" || prefix == "hemisphere" || prefix == "cap") return false;
  }
  std::error_code ec;
  if (fs::exists(spec, ec)) return true;
  return colon == std::string::npos &&
         (spec.find('/') != std::string::npos || spec.find('.') != std::string::npos);
}

PoseSet ReadPoses(const std::string& spec, const PoseReadOptions& options) {
  std::string format, file = spec;
  const size_t colon = spec.find(':');
  if (colon != std::string::npos) {
    const std::string prefix = spec.substr(0, colon);
    for (const char* f : kFormatNames) {
      if (prefix == f) format = f, file = spec.substr(colon + 1);
    }
  }
  if (file.empty()) throw FieldError("view_spec", spec, "missing file name after the format");
  if (format.empty()) format = DetectFormat(file);
  if (format == "colmap") return ReadColmap(file);
  if (format == "bundler") return ReadBundler(file, options);
  if (format == "opensfm") return ReadOpenSfm(file);
  const std::string text = ReadWhole(file);
  if (format == "metashape") return ParseMetashapePoses(text, file);
  if (format == "anchor") return ParseAnchorPoses(text, file, options.anchor_long_side_px);
  return ParseCsvPoses(text, file);
}

void CheckViewNames(const std::vector<Camera>& cameras, const std::string& source) {
  std::map<std::string, size_t> seen;
  for (size_t i = 0; i < cameras.size(); ++i) {
    if (cameras[i].name.empty()) {
      ThrowInput(source, "view " + std::to_string(i + 1) + " has an empty name");
    }
    const auto [it, fresh] = seen.emplace(cameras[i].name, i);
    if (!fresh) {
      ThrowInput(source, "view name '" + cameras[i].name + "' appears twice (views " +
                             std::to_string(it->second + 1) + " and " + std::to_string(i + 1) +
                             "); expected unique names (each view is named after its photo)");
    }
  }
}

std::optional<std::array<int, 2>> ImageSizeFromHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  if (in.gcount() >= 24 && h[0] == 0x89 && h[1] == 'P' && h[2] == 'N' && h[3] == 'G') {
    const auto be32 = [&](int o) {
      return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3];
    };
    return std::array<int, 2>{be32(16), be32(20)};
  }
  if (!(h[0] == 0xFF && h[1] == 0xD8)) return std::nullopt;
  in.clear();
  in.seekg(2);
  // JPEG: walk the marker segments to the first start-of-frame (SOF0–SOF15 but DHT, JPG, DAC).
  for (int guard = 0; guard < 10000; ++guard) {
    int c = in.get();
    while (c == 0xFF) c = in.get();
    if (c == EOF) return std::nullopt;
    const int marker = c;
    unsigned char len[2];
    if (!in.read(reinterpret_cast<char*>(len), 2)) return std::nullopt;
    const int length = (len[0] << 8) | len[1];
    if (length < 2) return std::nullopt;
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      unsigned char sof[5];
      if (!in.read(reinterpret_cast<char*>(sof), 5)) return std::nullopt;
      const int height = (sof[1] << 8) | sof[2], width = (sof[3] << 8) | sof[4];
      if (width <= 0 || height <= 0) return std::nullopt;
      return std::array<int, 2>{width, height};
    }
    in.seekg(length - 2, std::ios::cur);
  }
  return std::nullopt;
}

}  // namespace terrainfo
