#pragma once
// Flight-path viewpoint sets (docs/method.md §2, §9): real camera poses read from the files surveys
// arrive in, converted to the canonical camera (core/camera.h: x right, y down, z forward;
// x = K·R·(X − C); pixel origin at the top-left corner of the top-left pixel).
//
// Formats (docs/viewsets.md has every convention and pitfall):
//   csv        generic CSV with a header row: name, x/y/z in a CRS ("# crs: EPSG:n" comment) or
//              lat/lon/h (WGS84, ellipsoidal), omega/phi/kappa or yaw/pitch/roll (NED), degrees;
//              focal in pixels or millimetres with the sensor width; spreadsheet exports too
//              (UTF-8 byte-order mark, RFC 4180 quoting, ';' separator)
//   colmap     COLMAP model, text (cameras.txt + images.txt) or binary (cameras.bin +
//              images.bin); quaternion and t are world→camera
//   opensfm    OpenSfM / OpenDroneMap reconstruction.json (angle-axis, world→camera; with a
//              reference_lla the shots are topocentric ENU and come out WGS84 geocentric)
//   metashape  Agisoft Metashape cameras XML (camera→chunk transforms, chunk transform, CRS)
//   bundler    Bundler v0.3 bundle.out + list.txt (camera looks down −z, y up)
//   anchor     the reference implementation's text: name, C, UL, UR, LR, LL (16 fields)
// Every malformed-file error is an InputError "FILE:LINE: FIELD: what is wrong; expected ...".
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/core/camera.h"

namespace terrainfo {

// The frame the camera centres and rotations of a pose file are in.
enum class PoseFrameKind {
  kLocal,       // no CRS: taken to be the terrain's own world coordinates
  kProjected,   // a CRS named by `crs` ("EPSG:32617" or WKT); x east, y north, z up (metres)
  kGeocentric,  // WGS84 earth-centred earth-fixed metres (geographic input is converted here)
};

struct PoseFrame {
  PoseFrameKind kind = PoseFrameKind::kLocal;
  std::string crs;               // kProjected: "EPSG:n" or WKT; otherwise ""
  std::string Describe() const;  // one line, e.g. "EPSG:32617" or "WGS84 geocentric (ECEF)"
};

struct PoseSet {
  std::string source;  // the file read (the main file of a two-file format)
  std::string format;  // csv, colmap, opensfm, metashape, bundler or anchor
  PoseFrame frame;
  std::vector<Camera> cameras;     // file order; centres absolute in `frame` (no origin shift)
  std::vector<std::string> notes;  // what was skipped or ignored, one line each (for warnings)
};

struct PoseReadOptions {
  // Bundler files carry no image size: it is read from the JPEG/PNG headers of the listed images,
  // or taken from here (both > 0) when the images are not at hand.
  int image_width_px = 0, image_height_px = 0;
  // The anchor format has no pixel size: its views get this long side (pixels), the short side
  // from the corner rays' aspect ratio.
  int anchor_long_side_px = 1024;
};

// True when `spec` names a pose file: "FORMAT:FILE" with a known format, or anything that is not
// a generated-set spec (sphere:, hemisphere:, cap:).
bool IsPoseSpec(const std::string& spec);

// Reads "FILE" (format from the extension and content) or "FORMAT:FILE". A COLMAP model is given
// as its folder (text or binary; or a COLMAP project whose sparse/0 holds one), its cameras.* or
// images.*; an OpenSfM reconstruction as its reconstruction.json, the folder holding it, or an
// OpenDroneMap project (opensfm/reconstruction.json). A folder holding none of these is refused.
// Throws InputError for an unreadable or malformed file, an unknown format, duplicate or empty
// view names, or a file without cameras.
PoseSet ReadPoses(const std::string& spec, const PoseReadOptions& options = {});

// The parsers on text already read (tests, fuzzing); the source names appear in errors.
PoseSet ParseCsvPoses(std::string_view text, const std::string& source);
PoseSet ParseColmapPoses(std::string_view cameras_txt, const std::string& cameras_source,
                         std::string_view images_txt, const std::string& images_source);
// The binary model (cameras.bin, images.bin; little-endian, COLMAP's layout): the same cameras as
// the text model, the same models accepted and the same messages for the others.
PoseSet ParseColmapBinaryPoses(std::string_view cameras_bin, const std::string& cameras_source,
                               std::string_view images_bin, const std::string& images_source);
// reference_lla_json: the content of OpenDroneMap's reference_lla.json, used when the
// reconstruction has no reference_lla of its own ("" = none).
PoseSet ParseOpenSfmPoses(std::string_view reconstruction_json, const std::string& source,
                          std::string_view reference_lla_json = {},
                          const std::string& reference_source = {});
PoseSet ParseMetashapePoses(std::string_view xml, const std::string& source);
// image_size(list entry) → (width, height) of that photo, or nullopt when unknown.
using ImageSizeLookup = std::function<std::optional<std::array<int, 2>>(const std::string&)>;
PoseSet ParseBundlerPoses(std::string_view bundle_out, const std::string& source,
                          std::string_view list_txt, const std::string& list_source,
                          const ImageSizeLookup& image_size);
PoseSet ParseAnchorPoses(std::string_view text, const std::string& source, int long_side_px = 1024);

// Width and height of a JPEG or PNG file from its header, or nullopt.
std::optional<std::array<int, 2>> ImageSizeFromHeader(const std::string& path);

// Throws InputError "SOURCE: view name 'X' appears twice (...)" for duplicates and rejects empty
// names; every reader calls it.
void CheckViewNames(const std::vector<Camera>& cameras, const std::string& source);

}  // namespace terrainfo
